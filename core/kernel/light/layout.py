"""The light table as the kernels read it: one row per light, a type tag, named float64 columns.

``tag`` (L,) int64 holds one of the type tags below; ``rows`` (L, ROW_WIDTH) float64 the light's
parameters in the columns below (unused columns are 0); ``tris`` (T, TRI_WIDTH) float64 the emissive
triangles, one row each. A light sample is the tuple (wi, dist, point, normal, Le, pdf, delta):
direction and distance to the sampled point (inf for distant lights), that point and the light's
surface normal there (zeros where the light has none; kernel/offset.shadow_segment builds the shadow
ray's far end from them), the radiance arriving (for delta lights the intensity over d^2, or the sun's
irradiance), the solid-angle density and whether the light is a delta one.

Plain constants, no numba: the host (core/device/light_table.py) imports them at start-up.
"""
# Type tags.
POINT = 0          # a delta point (radius 0), a Lambertian sphere, or with SOFT a disk facing the point
SPOT = 1           # a point light times its smoothstep cone
SUN = 2
RECT = 3
TRIANGLES = 4      # all emissive triangles: one row, the triangle picked by power from ``tris``
WORLD = 5
ELLIPSE = 6        # a disk or ellipse area light (ellipse.py)

# Columns of ``rows``; three consecutive columns for a 3-vector.
POS = 0            # point/spot centre, rectangle centre (camera-relative)
DIR = 3            # spot: cone axis (the way light travels); sun: towards the sun; rect, ellipse: emitting normal
EDGE_U = 6         # rectangle edge vectors, full length; an ellipse's diameters
EDGE_V = 9
LE = 12            # radiance (sphere, disk, rect, sun disc, world), intensity (delta point), irradiance (delta sun)
RADIUS = 15
SOFT = 16          # 1: Cycles' soft point light (disk facing the point)
SPOT_COS_HALF = 17
SPOT_SMOOTH = 18   # blend x (1 - cos_half)
SUN_ONE_MINUS_COS = 19   # 1 - cos(half angle), 0 for a delta sun
AREA = 20          # rectangle, ellipse or (soft point) disk area
ORTHOGONAL = 21    # 1 when the rectangle's edges are orthogonal (solid-angle sampling applies)
NO_SHADOW = 22     # 1: Cast Shadow off, its light samples are never occluded
NO_MIS = 23        # 1: Multiple Importance off, found by light samples only (weight 1), never by a BSDF ray
SPREAD_TAN = 24    # area lamps: tan(spread / 2) (Cycles' tan_half_spread)
SPREAD_NORM = 25   # 1 / (tan a - a), a = spread / 2; 0: a spread of 180 degrees (no attenuation)
RAYS_SEEN = 26     # ray visibility: the ray_flags kinds of BSDF ray that find the light (lamps it can meet)
LOBES_SEEN = 27    # the closure lobes its light samples reach (-1: all)
GROUP = 28         # its light group (-1: none)
SHADER = 29        # its node graph's program in the Shaders table where the graph varies (else -1)
SHADER_SCALE = 30  # 1 / that graph's estimated mean (LE holds the strength times the mean, for the pick)
LOCAL = 31         # the rows of the inverse of the lamp's 3x3 transform: world -> lamp directions
ROW_WIDTH = 40

# Columns of ``tris``.
CORNER0 = 0
CORNER1 = 3
CORNER2 = 6
TRI_NORMAL = 9
TRI_LE = 12
TRI_AREA = 15
TRI_PROB = 16      # probability of picking this triangle among the emissive ones (area x luminance)
# TRI_LE is the radiance, or for a varying emission its estimate, which only sets the probability.
TRI_CDF = 17       # running sum of TRI_PROB
TRI_PRIM = 18      # the scene triangle's index
TRI_SHADER = 19    # its material's index where the emission varies (evaluated at the sampled point), else -1
TRI_GROUP = 20     # its object's light group (-1: none)
TRI_LOBES_SEEN = 21   # the closure lobes its light samples reach (its object's ray visibility; -1: all)
TRI_WIDTH = 22

# Columns of ``prims`` (F, PRIM_WIDTH), by scene triangle: what a ray that hits an emitter reads.
PRIM_PROB = 0      # the pick probability among the emissive triangles (0: none)
PRIM_AREA = 1
PRIM_GROUP = 2     # the light group of its object (-1: none)
PRIM_WIDTH = 3

TREE_MIN_LIGHTS = 65   # from this many lights on, the tree picks them (below, one estimate per light)

INF = float("inf")
ZERO3 = (0.0, 0.0, 0.0)

# The light tree (core/device/light_tree.py builds it, kernel/light/tree.py walks it): node columns of
# ``tree_nodes`` (M, NODE_WIDTH) float64, after Conty and Kulla 2018: the bounds of the node's lights, the
# cone of their emitting normals (axis, theta_o) widened by the spread of each one's emission
# (theta_e), their total power and their number.
NODE_MIN = 0
NODE_MAX = 3
NODE_AXIS = 6
NODE_THETA_O = 9
NODE_THETA_E = 10
NODE_ENERGY = 11
NODE_COUNT = 12    # lights under the node
NODE_COS_O = 13    # cos and sin of theta_o, cos of theta_e: the walk's importance takes no inverse trigonometry
NODE_SIN_O = 14
NODE_COS_E = 15
NODE_WIDTH = 16
# Columns of ``tree_links`` (M, 4) int64: the two children (-1 at a leaf), the parent (-1 at the root)
# and, at a leaf, its light's row.
LINK_LEFT = 0
LINK_RIGHT = 1
LINK_PARENT = 2
LINK_LIGHT = 3
