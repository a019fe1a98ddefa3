"""What the host passes to the megakernel besides its tables: integer and float parameters and the
camera, as flat arrays with named slots. Plain constants, no numba (core/integrators/path.py fills them).
"""
# Integer parameters (an int64 array).
I_WIDTH = 0              # full frame, for pixel keys and the camera
I_HEIGHT = 1
I_SAMPLER = 2            # kernel.sample.sampler.SOBOL or RANDOM
I_SEED = 3
I_MAX_BOUNCES = 4        # the last vertex that shades (Cycles' convention)
I_RR_MIN = 5             # Russian roulette at the hits from this vertex on (roulette.py)
I_USE_NEE = 6
I_USE_BSDF_EMISSION = 7
I_RECURSE = 8            # RECURSE_ALL, or the lobe mask a path may continue through (delta lobes always)
I_BOUNCE_PASSES = 9      # K; -1 for none
I_TERMINAL = 10          # TERMINAL_*: the radiance cache read beyond the last vertex
I_HAS_EMISSION = 11      # some material emits
I_FILM_TRANSPARENT = 12  # camera rays that escape give alpha 0 and no world colour
I_WORLD_RAYS = 13        # the rays that see the world: ray_flags.CAMERA, DIFFUSE, GLOSSY, TRANSMIT bits
I_HAS_TRANSPARENT = 14   # some material may be transparent: shadow rays pass through such surfaces
I_MAX_TRANSPARENT = 15   # Cycles' Transparent max bounces: surfaces a path or a shadow ray passes through
I_CAMERA_LAMPS = 16      # some lamp is visible to camera rays (its Object > Visibility > Camera)
N_INT = 17

RECURSE_ALL = -1
TERMINAL_NONE, TERMINAL_FLAT, TERMINAL_SMOOTH = 0, 1, 2

# Float parameters.
F_CLAMP_DIRECT = 0
F_CLAMP_INDIRECT = 1
# A pixel's footprint at distance t is F_PIXEL_WIDTH + t F_PIXEL_ANGLE (where bump taps sit).
F_PIXEL_WIDTH = 2
F_PIXEL_ANGLE = 3
# Cycles' Transparent Glass: refractions through glass this rough or smoother keep a camera path's
# background transparent (-1: off).
F_TRANSPARENT_ROUGHNESS = 4
# Light groups: how many (the radiance rows' last ones, integrator/radiance.py) and the world's (-1: none).
F_LIGHT_GROUPS = 5
F_WORLD_GROUP = 6
N_FLOAT = 7

# The camera (float64): its rotation row-major, its position relative to the scene's origin shift.
CAM_ROT = 0
CAM_POS = 9
CAM_FORWARD = 12
CAM_ORTHO = 15           # 1 for an orthographic camera
CAM_TAN_HALF_FOV = 16
CAM_ORTHO_HALF = 17      # half the orthographic scale
CAM_PLANE = 18           # (ax, ay): the film plane's half-extent in units of the fitted dimension
CAM_SHIFT = 20
CAM_CLIP = 22            # (start, end), view depths
CAM_APERTURE = 24        # lens radius; 0 for a pinhole
CAM_FOCUS = 25
CAM_BLADES = 26          # 0 round, >= 3 polygonal
CAM_BLADE_ROTATION = 27
N_CAMERA = 28

# Depth written where a camera ray leaves the scene.
MISS_DEPTH = 1e10
