"""Area sampling of a flat emitter, converted to solid angle: pdf = pick d^2 / (A cos_l)."""
import math

from ..jit import njit
from ..math import dot3, madd3, scale3, sub3
from .layout import DIR, EDGE_U, EDGE_V, POS, ZERO3
from .row import col3


@njit(inline="always")
def area_sample(p, q, n, area, Le, two_sided, pick):
    """The light sample towards point q (normal n) of an emitter of area ``area`` sampled uniformly,
    chosen with probability ``pick``. One-sided emitters emit along n only."""
    to = sub3(q, p)
    d2 = dot3(to, to)
    d = math.sqrt(d2)
    wi = scale3(to, 1.0 / max(d, 1e-300))
    cos_l = -dot3(wi, n)
    if two_sided:
        cos_l = abs(cos_l)
    denom = area * cos_l
    if cos_l > 0.0 and d > 0.0 and denom > 0.0:
        return (wi, d, q, n, Le, pick * d2 / denom, False)
    return (wi, d, q, n, ZERO3, 0.0, False)


@njit(inline="always")
def area_pdf(area, t, cos_l):
    """Solid-angle density of a uniform area sample met at distance t with cosine cos_l (> 0)."""
    denom = area * cos_l
    return t * t / denom if denom > 0.0 else 0.0


@njit(inline="always")
def lamp_front_hit(rows, k, o, d, tmin, tmax):
    """Where the ray meets the front of area lamp k's plane (centre POS, emitting normal DIR):
    (t, cos_l, a, b) with the hit at POS + a EDGE_U + b EDGE_V, edges of any angle; t = -1 where it
    does not."""
    t, cos_l, q = front_hit(o, d, col3(rows, k, POS), col3(rows, k, DIR), tmin, tmax)
    u, v = col3(rows, k, EDGE_U), col3(rows, k, EDGE_V)
    uu, uv, vv = dot3(u, u), dot3(u, v), dot3(v, v)
    det = uu * vv - uv * uv
    if t < 0.0 or not det > 0.0:
        return -1.0, 0.0, 0.0, 0.0
    qu, qv = dot3(q, u), dot3(q, v)
    return t, cos_l, (qu * vv - qv * uv) / det, (qv * uu - qu * uv) / det


@njit(inline="always")
def front_hit(o, d, c, n, tmin, tmax):
    """Where the ray (o, d) meets, between tmin and tmax, the front (the side n faces) of the plane through c:
    (t, cos_l, hit point relative to c), and t = -1 where it does not."""
    denom = dot3(d, n)
    if not denom < 0.0:
        return -1.0, 0.0, (0.0, 0.0, 0.0)
    t = dot3(sub3(c, o), n) / denom
    if not (t > tmin and t < tmax):
        return -1.0, 0.0, (0.0, 0.0, 0.0)
    return t, -denom, sub3(madd3(o, d, t), c)
