"""The state of one path, declared once: a float64 row with named fields (Cycles' state template is
the model). Integers (the bounce, flags) are stored exactly as floats. One row per thread, reused
from path to path; ``radiance`` beside it holds what the path has gathered.

Fields of three floats are 3-vectors (``get3``/``set3``).
"""
from ..jit import njit

RAY_ORIGIN = 0           # float32 values, camera-relative
RAY_DIRECTION = 3        # unit
RAY_TMAX = 6
THROUGHPUT = 7           # beta: what the walk continues with
THROUGHPUT_EMISSION = 10  # beta_e: weights emission this ray finds (differs where a lobe may not recurse)
PREV_PDF = 13            # the BSDF pdf that chose this ray, for MIS
PREV_DELTA = 14          # 1 when that choice was a delta lobe (or the camera)
RAYS = 15                # closest-hit rays this path has cast, for the stats
SHADOW_RAYS = 16
RAY_FLAGS = 17           # the last scattering's kind (ray_flags.DIFFUSE ... TRANSMIT); 0 for a camera ray
DIFFUSE_DEPTH = 18       # diffuse reflections, glossy reflections and transmissions so far
GLOSSY_DEPTH = 19
TRANSMISSION_DEPTH = 20
TRANSPARENT_BACKGROUND = 21   # 1 while the background this path finds is transparent (Film > Transparent)
TRANSPARENT_DEPTH = 22   # transparent surfaces passed through (they are no bounce)
RAY_TMIN = 23            # the ray starts here: past a transparent surface, the ray keeps its origin
PREV_NORMAL = 24         # the ray origin's orientation for the light pick (light/importance.py), 0 for none
N_FIELDS = 27


@njit(inline="always")
def get3(s, f):
    return (s[f], s[f + 1], s[f + 2])


@njit(inline="always")
def set3(s, f, v):
    s[f] = v[0]
    s[f + 1] = v[1]
    s[f + 2] = v[2]


@njit(inline="always")
def ray_of(s, bounce):
    """The current ray as kernel/ray_flags.py describes rays."""
    return (1.0 if bounce == 0 else 0.0, float(bounce), s[RAY_FLAGS], s[DIFFUSE_DEPTH], s[GLOSSY_DEPTH],
            s[TRANSMISSION_DEPTH], s[TRANSPARENT_DEPTH])
