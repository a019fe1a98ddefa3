"""Spot lights: a point light (any radius, soft or not) whose emission is multiplied by Blender's
cone, smoothstep((cos - cos_half) / (blend (1 - cos_half))) of the angle to the cone's axis; the
cone does not concentrate the power (the on-axis intensity is the point light's)."""
from ..jit import njit
from ..math import dot3, neg3, scale3
from . import point
from .layout import DIR, SPOT_COS_HALF, SPOT_SMOOTH
from .row import col3


@njit(inline="always")
def falloff(rows, k, direction):
    """The cone's factor towards ``direction`` (unit, from the light)."""
    c = dot3(direction, col3(rows, k, DIR))
    cos_half = rows[k, SPOT_COS_HALF]
    smooth = rows[k, SPOT_SMOOTH]
    if smooth > 0.0:
        t = min(max((c - cos_half) / smooth, 0.0), 1.0)
    else:
        t = 1.0 if c > cos_half else 0.0
    return t * t * (3.0 - 2.0 * t)


@njit
def sample(rows, k, p, u0, u1):
    wi, dist, q, n, Le, pdf, delta = point.sample(rows, k, p, u0, u1)
    return wi, dist, q, n, scale3(Le, falloff(rows, k, neg3(wi))), pdf, delta


@njit
def hit(rows, k, o, d, tmin, tmax):
    Le, pdf, t = point.hit(rows, k, o, d, tmin, tmax)
    return scale3(Le, falloff(rows, k, neg3(d))), pdf, t
