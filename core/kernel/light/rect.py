"""Rectangle (area) lights: one-sided, radiance P / (pi A) along the emitting normal.

Sampled uniformly in the solid angle the rectangle subtends (Urena, Fajardo & King 2013, "An
area-preserving parametrization for spherical rectangles"), density 1 / S; by area where S is tiny
or the point lies almost in the rectangle's plane (relative to its size), where those formulas lose
precision and area sampling is as good, and for sheared rectangles (edges not orthogonal).

Inlined into the lamp pick (light/pick.py): out of line, the spherical rectangle (18 floats) and
each sample (15) went back through the stack, a sixth to two fifths of these functions' samples.
"""
import math

from ..jit import njit
from ..math import TWO_PI, add3, cross3, dot3, length3, madd3, neg3, normalize3, scale3, sub3
from .area import area_pdf, area_sample, lamp_front_hit
from .layout import AREA, DIR, EDGE_U, EDGE_V, INF, LE, ORTHOGONAL, POS, ZERO3
from .row import col3, no_sample

MIN_SOLID_ANGLE = 1e-3
MIN_PLANE_DISTANCE = 1e-3


@njit(inline="always")
def _angle(a, b):
    """Interior angle between the great-circle edges with unit normals a and b."""
    return math.acos(min(max(-dot3(a, b), -1.0), 1.0))


@njit(inline="always")
def spherical_rectangle(o, corner, ex, ey):
    """The rectangle (corner, orthogonal edges ex, ey) seen from o, in its own frame (x, y, z) with
    o at the origin and the rectangle at z = z0 <= 0 spanning [x0, x1] x [y0, y1]; with the
    quantities its sampling needs (b0, b1, k) and its solid angle S."""
    exl, eyl = length3(ex), length3(ey)
    x = scale3(ex, 1.0 / max(exl, 1e-300))
    y = scale3(ey, 1.0 / max(eyl, 1e-300))
    z = cross3(x, y)
    d = sub3(corner, o)
    z0 = dot3(d, z)
    if z0 > 0.0:
        z, z0 = neg3(z), -z0
    x0, y0 = dot3(d, x), dot3(d, y)
    x1, y1 = x0 + exl, y0 + eyl
    v00, v01, v10, v11 = (x0, y0, z0), (x0, y1, z0), (x1, y0, z0), (x1, y1, z0)
    n0 = normalize3(cross3(v00, v10))
    n1 = normalize3(cross3(v10, v11))
    n2 = normalize3(cross3(v11, v01))
    n3 = normalize3(cross3(v01, v00))
    g0, g1, g2, g3 = _angle(n0, n1), _angle(n1, n2), _angle(n2, n3), _angle(n3, n0)
    k = TWO_PI - g2 - g3
    S = max(g0 + g1 - k, 0.0)
    return (x, y, z, z0, x0, y0, x1, y1, n0[2], n2[2], k, S)


@njit(inline="always")
def sample_spherical_rectangle(o, sph, u0, u1):
    """A point on the rectangle, uniform in the solid angle it subtends from o."""
    x, y, z, z0, x0, y0, x1, y1, b0, b1, k, S = sph
    au = u0 * S + k
    s = math.sin(au)
    fu = (math.cos(au) * b0 - b1) / (s if abs(s) > 1e-12 else 1e-12)
    sign = 1.0 if fu > 0.0 else (-1.0 if fu < 0.0 else 0.0)
    norm = math.sqrt(fu * fu + b0 * b0)
    cu = min(max(sign / norm, -1.0), 1.0) if norm > 0.0 else 0.0
    xu = -(cu * z0) / max(math.sqrt(1.0 - cu * cu), 1e-12)
    xu = min(max(xu, x0), x1)
    d = math.sqrt(xu * xu + z0 * z0)
    h0 = y0 / math.sqrt(d * d + y0 * y0)
    h1 = y1 / math.sqrt(d * d + y1 * y1)
    hv = h0 + u1 * (h1 - h0)
    hv2 = hv * hv
    yv = hv * d / math.sqrt(max(1.0 - hv2, 1e-300)) if hv2 < 1.0 - 1e-9 else y1
    yv = min(max(yv, y0), y1)
    return add3(madd3(madd3(o, x, xu), y, yv), scale3(z, z0))


@njit(inline="always")
def _seen_from(rows, k, p):
    """The spherical rectangle of light k seen from p, its solid angle S, and whether solid-angle
    sampling is used."""
    u, v = col3(rows, k, EDGE_U), col3(rows, k, EDGE_V)
    corner = sub3(sub3(col3(rows, k, POS), scale3(u, 0.5)), scale3(v, 0.5))
    sph = spherical_rectangle(p, corner, u, v)
    z0, S = sph[3], sph[11]
    use = (S > MIN_SOLID_ANGLE and abs(z0) > MIN_PLANE_DISTANCE * math.sqrt(rows[k, AREA])
           and rows[k, ORTHOGONAL] != 0.0)
    return sph, S, use


@njit(inline="always")
def sample(rows, k, p, u0, u1):
    c, n = col3(rows, k, POS), col3(rows, k, DIR)
    if not dot3(sub3(p, c), n) > 0.0:
        return no_sample()                     # behind the one-sided light
    Le = col3(rows, k, LE)
    sph, S, use = _seen_from(rows, k, p)
    if not use:
        q = madd3(madd3(c, col3(rows, k, EDGE_U), u0 - 0.5), col3(rows, k, EDGE_V), u1 - 0.5)
        return area_sample(p, q, n, rows[k, AREA], Le, False, 1.0)
    q = sample_spherical_rectangle(p, sph, u0, u1)
    to = sub3(q, p)
    d = length3(to)
    return (scale3(to, 1.0 / max(d, 1e-300)), d, q, n, Le, 1.0 / S, False)


@njit(inline="always")
def hit(rows, k, o, d, tmin, tmax):
    """(Le, pdf, t) of the rectangle's front met by the ray (o, d) at t between tmin and tmax; pdf 0 on a
    miss."""
    t, cos_l, a, b = lamp_front_hit(rows, k, o, d, tmin, tmax)
    if t < 0.0 or abs(a) > 0.5 or abs(b) > 0.5:
        return ZERO3, 0.0, INF
    _, S, use = _seen_from(rows, k, o)
    pdf = 1.0 / max(S, 1e-300) if use else area_pdf(rows[k, AREA], t, cos_l)
    return col3(rows, k, LE), pdf, t
