"""The shader program's instruction set and the shading point's context slots. Plain constants, no
numba: the host compiler (core/shader/program.py) and the evaluator (svm.py) both read them.

A program is a run of instructions of WIDTH int64 each, [op, a, b, c, d, e, f, g]; arguments are
register indices (a value of width 1 or 3 in consecutive registers), enum values or table offsets.
A material's registers start as its constants; the instructions then fill the rest.
"""
WIDTH = 8

# Opcodes.
OP_CONTEXT = 1       # a: ctx slot, b: width, c: out              (a texture coordinate, a normal...)
OP_COPY = 2          # a: src, b: width, c: out
OP_MATH = 3          # a: MATH_*, b, c, d: inputs, e: out, f: clamp to [0, 1]
OP_VECTOR_MATH = 4   # a: VMATH_*, b, c, d: vector inputs, e: scale input, f: out (vector), g: out (value)
OP_MIX_COLOR = 5     # a: BLEND_*, b: factor, c: colour A, d: colour B, e: out, f: 1 clamp factor | 2 clamp result
OP_MIX_VECTOR = 6    # a: factor (width 1 or 3: f), b: A, c: B, d: out, e: factor width
OP_IMAGE = 7         # a: texture, b: vector, c: out colour, d: out alpha, e: INTERP_*, f: EXTEND_*, g: PROJECT_*
OP_CHECKER = 8       # a: vector, b: colour 1, c: colour 2, d: scale, e: out colour, f: out factor
OP_MAPPING = 9       # a: MAPPING_*, b: vector, c: location, d: rotation, e: scale, f: out
OP_TABLE = 10        # a: table offset, b: input, c: out colour, d: out alpha, e: TABLE_*
OP_RGB_TO_BW = 11    # a: colour, b: out
OP_INVERT = 12       # a: factor, b: colour, c: out
OP_MAP_RANGE = 13    # a: RANGE_*, b: value, c: from min, d: block (from max, to min, to max, steps), e: out,
                     # f: 1 clamp | 2 a channel of the vector node (an empty range gives to min, not 0)
OP_BUMP = 14         # a: block (strength, distance, h_center, h_x, h_y, filter width), b: normal in, c: out, d: invert
OP_NORMAL_MAP = 15   # a: NMAP_*, b: strength, c: colour, d: out
OP_OFFSET = 16       # a: 0 centre, 1 x, 2 y: where the next instructions read coordinates (bump's taps), b: scale
OP_LOBE = 17         # a: lobe bit, b: first column, c: parameter block, d: column count, e: mix weight
OP_EMIT = 18         # a: colour, b: strength, c: mix weight
OP_SET_NORMAL = 19   # a: normal, b: NORMAL_SHADING or NORMAL_COAT
NORMAL_SHADING, NORMAL_COAT = 0, 1
OP_CURVES = 20       # a: table offset, b: factor, c: input (vector or colour), d: out, e: TABLE_* (RGB or vector)
OP_SEPARATE_HSV = 21  # a: colour, b: out (h, s, v), c: 1 for (h, s, l)
OP_COMBINE_HSV = 22   # a: (h, s, v), b: out colour, c: 1 from (h, s, l)
OP_HUE_SAT = 23      # a: block (hue, saturation, value, factor), b: colour, c: out
OP_BRIGHT_CONTRAST = 24  # a: colour, b: bright, c: contrast, d: out
OP_GAMMA = 25        # a: colour, b: gamma, c: out
OP_LAYER_WEIGHT = 26  # a: blend, b: normal, c: out fresnel, d: out facing
OP_FRESNEL = 27      # a: ior, b: normal, c: out
OP_GRADIENT = 28     # a: GRADIENT_*, b: vector, c: out colour, d: out factor
OP_ENVIRONMENT = 29  # a: texture, b: direction, c: out colour, d: out alpha, e: INTERP_*, f: ENV_*
OP_NOISE = 30        # a: block (vector, w, scale, detail, roughness, lacunarity, offset, gain, distortion),
                     # b: dimensions, c: NOISE_*, d: normalize | 2 colour wanted, e: out colour, f: out factor
OP_WHITE_NOISE = 31  # a: vector, b: w, c: dimensions, d: out colour, e: out value
OP_VORONOI = 32      # a: block (vector, w, scale, detail, roughness, lacunarity, smoothness, exponent, randomness),
                     # b: dimensions, c: VORONOI_*, d: METRIC_* | 8 normalize,
                     # e: out block (distance, colour, position, w, radius)
OP_WAVE = 33         # a: block (vector, scale, distortion, detail, detail scale, detail roughness, phase),
                     # b: WAVE_*, c: direction, d: PROFILE_*, e: out colour, f: out factor
OP_MAGIC = 34        # a: vector, b: block (scale, distortion), c: depth, d: out colour, e: out factor
OP_BRICK = 35        # a: block (vector, colour 1, colour 2, mortar, scale, mortar size, mortar smooth, bias,
                     # brick width, row height, offset, squash), b: offset frequency, c: squash frequency,
                     # d: out colour, e: out factor
OP_VECTOR_ROTATE = 36  # a: ROTATE_*, b: vector, c: centre, d: block (axis, angle, rotation), e: out, f: invert
OP_BLACKBODY = 37    # a: temperature, b: out colour
OP_WAVELENGTH = 38   # a: wavelength (nm), b: out colour
OP_TANGENT = 39      # a: TANGENT_*, b: out                       (Geometry's Tangent, the Tangent node)
OP_SET_TANGENT = 40  # a: tangent                                 (the anisotropic lobes' direction)
OP_TRANSFORM = 41    # a: SPACE_* from, b: SPACE_* to, c: XFORM_*, d: vector, e: the object's matrix (12: rows
                     # of [M | t], object to world), f: out           (Vector Transform, camera coordinates)
OP_IMAGE_BOX = 42    # a: texture, b: vector, c: block (object-space normal, blend), d: out colour, e: out alpha,
                     # f: INTERP_*, g: EXTEND_*
OP_SKY = 43          # a: SKY_*, b: direction, c: parameter block (core/shader/sky.py), d: table texture (the
                     # atmospheres'), e: out colour
OP_GABOR = 44        # a: block (vector, scale, frequency, anisotropy, orientation 2D, orientation 3D), b: 2 or 3
                     # dimensions, c: out value, d: out phase, e: out intensity

# The shading point's context: what OP_CONTEXT reads (world space, camera-relative).
CTX_P = 0            # position
CTX_N = 3            # shading normal (facing the viewer)
CTX_NG = 6           # geometric normal (facing the viewer)
CTX_I = 9            # towards the viewer
CTX_UV = 12          # (u, v, 0) of the active UV map
CTX_GENERATED = 15   # the object's texture space, (0..1)^3 over its bounds
CTX_OBJECT = 18      # object-space position
CTX_TANGENT = 21     # the UV map's tangent (world), for normal maps
CTX_TANGENT_SIGN = 24
CTX_BACKFACING = 25
CTX_DPDX = 26        # the bump taps' offsets of P (and what they move UV, generated, object coordinates by)
CTX_DPDY = 29
CTX_DUV_DX = 32
CTX_DUV_DY = 35
CTX_DGEN_DX = 38
CTX_DGEN_DY = 41
CTX_DOBJ_DX = 44
CTX_DOBJ_DY = 47
CTX_IS_CAMERA = 50   # the Light Path node: 1 for a camera ray
CTX_RAY_LENGTH = 51  # the ray's length to the point (Cycles' FLT_MAX for the world)
CTX_RAY_DEPTH = 52   # bounces before this ray; one more for the world seen by a light sample
CTX_IS_DIFFUSE = 53  # Light Path's other outputs (kernel/ray_flags.py: the last scattering's kind)
CTX_IS_GLOSSY = 54
CTX_IS_SINGULAR = 55
CTX_IS_REFLECTION = 56
CTX_IS_TRANSMISSION = 57
CTX_DIFFUSE_DEPTH = 58
CTX_GLOSSY_DEPTH = 59
CTX_TRANSMISSION_DEPTH = 60
CTX_IS_SHADOW = 61
CTX_TRANSPARENT_DEPTH = 62
# The radial tangents before they are made perpendicular to N: the object's normal transform of
# (0, -(z - 0.5), y - 0.5), (-(z - 0.5), 0, x - 0.5) and (-(y - 0.5), x - 0.5, 0) in generated
# coordinates (x, y, z), about its X, Y and Z axes, 3 slots each (Cycles' Tangent node, Radial).
CTX_RADIAL = 63
# Mesh attributes (Attribute and Color Attribute nodes): attribute k of the scene's ShaderLibrary
# interpolated at the hit as RGBA at CTX_ATTRIBUTES + 4 k (0 where a mesh lacks it).
CTX_ATTRIBUTES = 72
MAX_ATTRIBUTES = 8
N_CTX = CTX_ATTRIBUTES + 4 * MAX_ATTRIBUTES

# Math node operations (Blender's order of its enum is not relied on: the compiler maps names).
MATH_NAMES = ("ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT",
              "INVERSE_SQRT", "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN",
              "SIGN", "COMPARE", "SMOOTH_MIN", "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT",
              "MODULO", "FLOORED_MODULO", "WRAP", "SNAP", "PINGPONG", "SINE", "COSINE", "TANGENT",
              "ARCSINE", "ARCCOSINE", "ARCTANGENT", "ARCTAN2", "SINH", "COSH", "TANH", "RADIANS", "DEGREES")
MATH = {name: i for i, name in enumerate(MATH_NAMES)}

VMATH_NAMES = ("ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "CROSS_PRODUCT", "PROJECT", "REFLECT",
               "REFRACT", "FACEFORWARD", "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE", "NORMALIZE", "ABSOLUTE",
               "POWER", "SIGN", "MINIMUM", "MAXIMUM", "FLOOR", "CEIL", "FRACTION", "MODULO", "WRAP", "SNAP",
               "SINE", "COSINE", "TANGENT")
VMATH = {name: i for i, name in enumerate(VMATH_NAMES)}

BLEND_NAMES = ("MIX", "DARKEN", "MULTIPLY", "BURN", "LIGHTEN", "SCREEN", "DODGE", "ADD", "OVERLAY",
               "SOFT_LIGHT", "LINEAR_LIGHT", "DIFFERENCE", "EXCLUSION", "SUBTRACT", "DIVIDE", "HUE",
               "SATURATION", "COLOR", "VALUE")
BLEND = {name: i for i, name in enumerate(BLEND_NAMES)}

INTERP = {"Closest": 0, "Linear": 1, "Cubic": 2, "Smart": 2}
EXTEND = {"REPEAT": 0, "EXTEND": 1, "CLIP": 2, "MIRROR": 3}
PROJECT = {"FLAT": 0, "SPHERE": 1, "TUBE": 2}      # the Image Texture's projection (Box: OP_IMAGE_BOX)
MAPPING = {"POINT": 0, "TEXTURE": 1, "VECTOR": 2, "NORMAL": 3}
RANGE = {"LINEAR": 0, "STEPPED": 1, "SMOOTHSTEP": 2, "SMOOTHERSTEP": 3}
ROTATE = {"AXIS_ANGLE": 0, "X_AXIS": 1, "Y_AXIS": 2, "Z_AXIS": 3, "EULER_XYZ": 4}
NMAP = {"TANGENT": 0, "WORLD": 2}       # object spaces: the host turns the colour to world space
SPACE = {"WORLD": 0, "OBJECT": 1, "CAMERA": 2}
SPACE_WINDOW = 3     # to only: the camera's normalised device coordinates, z = 0 (Texture Coordinate Window)
XFORM = {"POINT": 0, "VECTOR": 1, "NORMAL": 2}
TANGENT_UV = 3       # OP_TANGENT's kinds: 0, 1, 2 radial about X, Y, Z; the UV map's
TANGENT_RADIAL = {"X": 0, "Y": 1, "Z": 2}
ENV = {"EQUIRECTANGULAR": 0, "MIRROR_BALL": 1}
SKY_PREETHAM, SKY_HOSEK, SKY_SINGLE, SKY_MULTIPLE, SKY_NISHITA = 0, 1, 2, 3, 4   # NISHITA: Blender 4's
NOISE = {"MULTIFRACTAL": 0, "FBM": 1, "HYBRID_MULTIFRACTAL": 2, "RIDGED_MULTIFRACTAL": 3, "HETERO_TERRAIN": 4}
DIMENSIONS = {"1D": 1, "2D": 2, "3D": 3, "4D": 4}
VORONOI = {"F1": 0, "F2": 1, "SMOOTH_F1": 2, "DISTANCE_TO_EDGE": 3, "N_SPHERE_RADIUS": 4}
WAVE = {"BANDS": 0, "RINGS": 1}
WAVE_DIRECTION = {"X": 0, "Y": 1, "Z": 2, "DIAGONAL": 3, "SPHERICAL": 3}
PROFILE = {"SIN": 0, "SAW": 1, "TRI": 2}
METRIC = {"EUCLIDEAN": 0, "MANHATTAN": 1, "CHEBYCHEV": 2, "MINKOWSKI": 3}
GRADIENT = {"LINEAR": 0, "QUADRATIC": 1, "EASING": 2, "DIAGONAL": 3, "SPHERICAL": 4, "QUADRATIC_SPHERE": 5,
            "RADIAL": 6}

# Baked curves and ramps: TABLE_SIZE entries of 4 floats (colour and alpha), over [0, 1].
TABLE_SIZE = 256
TABLE_RAMP, TABLE_RAMP_CONSTANT = 0, 1
# Curves: a table per channel (R, G, B / X, Y, Z) and the combined one (C), TABLE_SIZE entries each
# over [lo, hi]: a block is (lo, hi, extrapolate) then the four tables.
CURVE_RGB, CURVE_VECTOR, CURVE_FLOAT = 0, 1, 2
CURVE_HEADER = 3

# Texture table rows: pool, offset in it, width, height, sRGB (bytes decoded on lookup), channels
# (4: RGBA; 1: grey, opaque). Half floats are little-endian pairs in the byte pool.
TEX_POOL, TEX_OFFSET, TEX_WIDTH, TEX_HEIGHT, TEX_SRGB, TEX_CHANNELS = 0, 1, 2, 3, 4, 5
N_TEX = 6
POOL_BYTES, POOL_FLOATS, POOL_HALVES = 0, 1, 2

# Each operation also as a module constant, MATH_ADD, VMATH_DOT_PRODUCT, BLEND_SCREEN...: numba
# folds module-level ints into kernels, not dict lookups.
for _prefix, _names in (("MATH", MATH_NAMES), ("VMATH", VMATH_NAMES), ("BLEND", BLEND_NAMES)):
    for _i, _name in enumerate(_names):
        globals()[f"{_prefix}_{_name}"] = _i
