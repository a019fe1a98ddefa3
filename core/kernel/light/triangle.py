"""Emissive triangles: their material's radiance on both sides. One is picked with probability
proportional to area x luminance (a CDF over the table's rows), then a point uniformly on it. Where
a material's emission varies over the surface the row's radiance is an estimate, which sets only the
probability: the integrator evaluates the material at the point (``barycentrics``)."""
from ..jit import njit
from ..math import add3, dot3, scale3, sub3
from ..sample.warp import uniform_triangle
from .area import area_pdf, area_sample
from .layout import CORNER0, CORNER1, CORNER2, TRI_AREA, TRI_CDF, TRI_LE, TRI_NORMAL, TRI_PROB
from .row import col3


@njit(inline="always")
def pick(tris, u):
    """The row whose CDF interval holds u, and u rescaled to [0, 1) inside that interval."""
    lo, hi = 0, tris.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if tris[mid, TRI_CDF] <= u:
            lo = mid + 1
        else:
            hi = mid
    i = min(lo, tris.shape[0] - 1)
    start = tris[i - 1, TRI_CDF] if i > 0 else 0.0
    width = tris[i, TRI_CDF] - start
    return i, min(max((u - start) / max(width, 1e-300), 0.0), 1.0 - 1e-12)


@njit
def sample(tris, p, u0, u1):
    """The light sample (wi, dist, point, normal, Le, pdf, delta) and the triangle's row."""
    i, u0 = pick(tris, u0)
    b1, b2 = uniform_triangle(u0, u1)
    q = add3(add3(scale3(col3(tris, i, CORNER0), 1.0 - b1 - b2), scale3(col3(tris, i, CORNER1), b1)),
             scale3(col3(tris, i, CORNER2), b2))
    wi, dist, q, n, Le, pdf, delta = area_sample(p, q, col3(tris, i, TRI_NORMAL), tris[i, TRI_AREA],
                                                 col3(tris, i, TRI_LE), True, tris[i, TRI_PROB])
    return wi, dist, q, n, Le, pdf, delta, i


@njit
def barycentrics(tris, i, q):
    """(b1, b2) of the point q on row i's triangle: q = (1 - b1 - b2) c0 + b1 c1 + b2 c2."""
    c0 = col3(tris, i, CORNER0)
    e1, e2, r = sub3(col3(tris, i, CORNER1), c0), sub3(col3(tris, i, CORNER2), c0), sub3(q, c0)
    d11, d12, d22 = dot3(e1, e1), dot3(e1, e2), dot3(e2, e2)
    r1, r2 = dot3(r, e1), dot3(r, e2)
    det = d11 * d22 - d12 * d12
    if not det > 0.0:
        return 1.0 / 3.0, 1.0 / 3.0
    b1 = min(max((d22 * r1 - d12 * r2) / det, 0.0), 1.0)
    b2 = min(max((d11 * r2 - d12 * r1) / det, 0.0), 1.0 - b1)
    return b1, b2


@njit(inline="always")
def pdf(prob, area, t, d, ng):
    """Solid-angle density of sampling the point at distance t along d on a triangle of the given area
    and unit normal ng, picked with probability ``prob`` (0 for a triangle that does not emit)."""
    cos_l = abs(dot3(d, ng))
    return prob * area_pdf(area, t, cos_l) if cos_l > 0.0 else 0.0
