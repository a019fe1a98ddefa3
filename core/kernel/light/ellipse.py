"""Disk and ellipse (area) lights: one-sided, radiance P / (pi A) along the emitting normal, A = pi/4
times the product of the two diameters (``EDGE_U`` and ``EDGE_V`` hold the diameters as vectors).

Sampled uniformly by area (a concentric-disk point stretched onto the ellipse), density
d^2 / (A cos) in solid angle; MIS with BSDF sampling does the rest where the lamp is near and large.
"""
from ..jit import njit
from ..math import madd3
from ..sample.warp import concentric_disk
from .area import area_pdf, area_sample, lamp_front_hit
from .layout import AREA, DIR, EDGE_U, EDGE_V, INF, LE, POS, ZERO3
from .row import col3


@njit
def sample(rows, k, p, u0, u1):
    c, n = col3(rows, k, POS), col3(rows, k, DIR)
    x, y = concentric_disk(u0, u1)
    q = madd3(madd3(c, col3(rows, k, EDGE_U), 0.5 * x), col3(rows, k, EDGE_V), 0.5 * y)
    return area_sample(p, q, n, rows[k, AREA], col3(rows, k, LE), False, 1.0)


@njit
def hit(rows, k, o, d, tmin, tmax):
    """(Le, pdf, t) of the ellipse's front met by the ray (o, d) at t between tmin and tmax; pdf 0 on a
    miss."""
    t, cos_l, a, b = lamp_front_hit(rows, k, o, d, tmin, tmax)      # a, b in diameters
    if t < 0.0 or 4.0 * (a * a + b * b) > 1.0:
        return ZERO3, 0.0, INF
    return col3(rows, k, LE), area_pdf(rows[k, AREA], t, cos_l), t
