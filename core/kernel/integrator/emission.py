"""Emission that varies over a surface (a texture on an Emission's Color or Strength): Le(x) of the
material's program at a point of an emissive triangle.

A light sample of such a triangle evaluates the program at the sampled point, after its shadow ray,
in the spare scratch (the world's: the vertex's own closures are still in use), as a ray that finds
the point does at the hit. Its pick probability comes from ``estimates``: the program's mean at four
points of each triangle, computed once at sync, which only steers the sampling."""
from ..closure.bsdf import under_layers
from ..closure.layout import COAT, K_ROUGHNESS, LAYER_COAT, LAYERS
from ..jit import njit
from ..math import dot3, scale3
from ..ray_kind import light_ray
from ..shader.context import fill_context
from ..shader.svm import ST_EMISSION, evaluate, layer_curve
from .intersect import surface
from .params import F_PIXEL_ANGLE, F_PIXEL_WIDTH

# Barycentrics (b1, b2) of the estimate's points: the centroid and one towards each corner.
_POINTS = ((1.0 / 3.0, 1.0 / 3.0), (1.0 / 6.0, 1.0 / 6.0), (2.0 / 3.0, 1.0 / 6.0), (1.0 / 6.0, 2.0 / 3.0))


@njit
def emission_at(shading, sh, geo, fopt, m, prim, u, v, d, t, ray):
    """Le of material m's program at barycentrics (u, v) of triangle prim, found along d at distance t."""
    p, ng, ns, _, entering = surface(geo, prim, u, v, d)
    ctx = shading.ctx
    fill_context(ctx, geo, prim, u, v, p, ng, ns, d, not entering, t, fopt[F_PIXEL_WIDTH], fopt[F_PIXEL_ANGLE],
                 sh.space, ray)
    sc = shading.closures
    mask = evaluate(sh, m, ctx, shading.reg, shading.state, sc.params)
    st = shading.state
    le = (max(st[ST_EMISSION], 0.0), max(st[ST_EMISSION + 1], 0.0), max(st[ST_EMISSION + 2], 0.0))
    if mask & LAYERS:                   # the emission under a coat or sheen is seen through it (Cycles)
        sc.lobes[0] = mask
        if mask & COAT:
            layer_curve(sh, sc, m, LAYER_COAT, sc.params[0, K_ROUGHNESS])
        mu = -dot3(d, ns)
        le = under_layers(sc, 0, mu, mu, le)
    return le


@njit(nogil=True)
def estimates(shading, sh, geo, fopt, prims, out):
    """out[i]: the mean Le of triangle prims[i]'s material over _POINTS, seen from its front."""
    for i in range(prims.shape[0]):
        prim = prims[i]
        m = geo.material_ids[prim]
        d = scale3((float(geo.ng[prim, 0]), float(geo.ng[prim, 1]), float(geo.ng[prim, 2])), -1.0)
        acc = (0.0, 0.0, 0.0)
        for j in range(len(_POINTS)):
            le = emission_at(shading, sh, geo, fopt, m, prim, _POINTS[j][0], _POINTS[j][1], d, 1.0, light_ray(1))
            acc = (acc[0] + le[0], acc[1] + le[1], acc[2] + le[2])
        out[i, 0], out[i, 1], out[i, 2] = scale3(acc, 1.0 / len(_POINTS))
