"""Transparent surfaces (Transparent BSDF, Principled Alpha): light that passes straight through a
surface with the closure row's transparency weight T (closure/layout.py T_WEIGHT).

A path passes through with probability q = avg(T) / (avg(T) + avg(W)), W the BSDF lobes' summed
weight, and carries T / q; otherwise it scatters by the BSDF with 1 / (1 - q) and that sample's
density (1 - q) pdf is what MIS weighs it by, for both strategies. A pass-through is no bounce, as
in Cycles: the ray keeps its origin, direction, flags and MIS pdf, and resumes just past the
surface. Cycles' Transparent Max Bounces limits the surfaces a path passes through (the next
surface ends it) and those a shadow ray may cross (one more makes it opaque).

Shadow rays carry the product of the T of the surfaces they cross (Cycles' transparent shadows);
a material whose program may be transparent is evaluated there for a shadow ray (Is Shadow Ray), in
the spare scratch (the world's), since the vertex's own closures are still in use.
"""
import numpy as np

from ..closure.layout import BSDF_LOBES, BSDF_WEIGHTS, T_WEIGHT, TRANSPARENT
from ..jit import njit
from ..math import max3, mul3
from ..offset import past
from ..ray_flags import SHADOW
from ..ray_kind import shadow_ray
from ..raycast import intersect1, occluded1
from ..shader.svm import shade_point
from .intersect import surface
from .params import F_PIXEL_ANGLE, F_PIXEL_WIDTH, I_HAS_TRANSPARENT, I_MAX_TRANSPARENT

ZERO3 = (0.0, 0.0, 0.0)
ONE3 = (1.0, 1.0, 1.0)


@njit(inline="always")
def transparency(c, m):
    """T of row m of closure table c (0 where its mask has no transparency)."""
    if not c.lobes[m] & TRANSPARENT:
        return ZERO3
    p = c.params
    return (p[m, T_WEIGHT], p[m, T_WEIGHT + 1], p[m, T_WEIGHT + 2])


@njit
def pass_probability(c, m, T):
    """q: the chance a path passes through row m, whose transparency is T."""
    t = T[0] + T[1] + T[2]
    if not t > 0.0:
        return 0.0
    if not c.lobes[m] & BSDF_LOBES:
        return 1.0
    p = c.params
    w = 0.0
    for col in BSDF_WEIGHTS:
        w += p[m, col] + p[m, col + 1] + p[m, col + 2]
    return t / (t + max(w, 0.0))


@njit
def _transparency_at(geo, closures, shaders, spare, fopt, m, prim, u, v, t, d, ray):
    if not shaders.programmed[m]:
        return transparency(closures, m)
    p, ng, ns, _, entering = surface(geo, prim, u, v, d)
    shade_point(spare, shaders, geo, m, prim, u, v, p, ng, ns, d, not entering, t, fopt[F_PIXEL_WIDTH],
                fopt[F_PIXEL_ANGLE], ray)
    return transparency(spare.closures, 0)


@njit(inline="always")
def shadow_transmittance(geo, closures, shaders, spare, iopt, fopt, origin, direction, length, bounce,
                         transparent_depth):
    """What reaches ``origin`` along the shadow segment: 1 unblocked, 0 blocked, the product of the
    transparencies crossed in between (``bounce`` and ``transparent_depth``: the path's, at the vertex)."""
    if iopt[I_HAS_TRANSPARENT] == 0:
        return ZERO3 if occluded1(geo.scene, origin, direction, 0.0, length) else ONE3
    tr = ONE3
    tmin = 0.0
    crossed = int(transparent_depth)
    while True:
        prim, t32, u32, v32, _ = intersect1(geo.scene, origin, direction, tmin, length)
        if prim < 0:
            return tr
        t, u, v = np.float64(t32), np.float64(u32), np.float64(v32)
        if geo.visibility.shape[0] > 0 and not int(geo.visibility[prim]) & SHADOW:
            tmin = past(t)                       # Shadow visibility off: no occluder, no transparent bounce
            continue
        m = geo.material_ids[prim]
        if crossed >= iopt[I_MAX_TRANSPARENT] or not closures.lobes[m] & TRANSPARENT:
            return ZERO3
        crossed += 1
        tr = mul3(tr, _transparency_at(geo, closures, shaders, spare, fopt, m, prim, u, v, t, direction,
                                       shadow_ray(bounce, crossed)))
        if not max3(tr) > 0.0:
            return ZERO3
        tmin = past(t)
