"""Point lights of position c and radius r, in Blender's units as Cycles reads them:

* r = 0: a delta light of intensity I = P / (4 pi) (the LE column), arriving as I / d^2;
* r > 0: a Lambertian sphere of radiance P / (4 pi^2 r^2), sampled uniformly in the cone it subtends
  (uniformly over the sphere's inner surface from inside);
* r > 0 with SOFT (Blender's default): Cycles' soft point light, a one-sided disk of radius r facing
  the shading point, same radiance, sampled by area.
"""
import math

from ..jit import njit
from ..math import dot3, madd3, normalize3, orthonormal_basis, scale3, sub3, to_world
from ..sample.warp import UNIFORM_SPHERE_PDF, concentric_disk, uniform_cone, uniform_cone_pdf, uniform_sphere
from .area import area_pdf, area_sample, front_hit
from .layout import AREA, INF, LE, POS, RADIUS, SOFT, ZERO3
from .row import col3, no_sample


@njit(inline="always")
def sphere_one_minus_cos(r2, d2):
    """1 - cos of the half-angle of a sphere of squared radius r2 seen from squared distance d2, in
    the form that keeps its precision for tiny spheres: sin^2 / (1 + cos)."""
    sin2 = min(r2 / max(d2, 1e-300), 1.0)
    return sin2 / (1.0 + math.sqrt(1.0 - sin2))


@njit(inline="always")
def _facing_disk(rows, k, p):
    """Centre, radius and normal (towards p) of the soft point light's disk."""
    c = col3(rows, k, POS)
    n = sub3(p, c)
    return c, rows[k, RADIUS], normalize3(n)


@njit
def sample(rows, k, p, u0, u1):
    c = col3(rows, k, POS)
    r = rows[k, RADIUS]
    Le = col3(rows, k, LE)
    if r > 0.0 and rows[k, SOFT] != 0.0:
        c, r, n = _facing_disk(rows, k, p)
        t, b = orthonormal_basis(n)
        x, y = concentric_disk(u0, u1)
        q = madd3(madd3(c, t, x * r), b, y * r)
        return area_sample(p, q, n, rows[k, AREA], Le, False, 1.0)
    to = sub3(c, p)
    d2 = dot3(to, to)
    if d2 == 0.0:
        return no_sample()                     # at the light's centre
    d = math.sqrt(d2)
    axis = scale3(to, 1.0 / d)
    if r <= 0.0:
        return (axis, d, c, ZERO3, scale3(Le, 1.0 / d2), 1.0, True)
    if d > r:
        rd = r / d
        omc = sphere_one_minus_cos(rd * rd, 1.0)
        t, b = orthonormal_basis(axis)
        wi = to_world(uniform_cone(u0, u1, omc), t, b, axis)
        proj = dot3(wi, to)
        perp2 = max(d2 - proj * proj, 0.0)
        dist = proj - math.sqrt(max(r * r - perp2, 0.0))
        pdf = uniform_cone_pdf(omc)
    else:
        # A shading point inside the sphere sees its inner surface everywhere.
        wi = uniform_sphere(u0, u1)
        proj = dot3(wi, to)
        dist = proj + math.sqrt(max(proj * proj - (d2 - r * r), 0.0))
        pdf = UNIFORM_SPHERE_PDF
    q = madd3(p, wi, dist)
    return (wi, dist, q, scale3(sub3(q, c), 1.0 / r), Le, pdf, False)


@njit
def hit(rows, k, o, d, tmin, tmax):
    """(Le, pdf, t) of the sphere or disk met by the ray (o, d) at t between tmin and tmax; pdf 0 on a miss
    (and for the delta point, which no ray meets). A ray from inside the sphere collects nothing."""
    r = rows[k, RADIUS]
    if r <= 0.0:
        return ZERO3, 0.0, INF
    Le = col3(rows, k, LE)
    if rows[k, SOFT] != 0.0:
        c, r, n = _facing_disk(rows, k, o)
        t, cos_l, q = front_hit(o, d, c, n, tmin, tmax)
        if t < 0.0 or dot3(q, q) > r * r:
            return ZERO3, 0.0, INF
        return Le, area_pdf(rows[k, AREA], t, cos_l), t
    c = sub3(col3(rows, k, POS), o)
    proj = dot3(d, c)
    c2 = dot3(c, c)
    perp2 = max(c2 - proj * proj, 0.0)
    if perp2 > r * r or c2 <= r * r:
        return ZERO3, 0.0, INF
    t = proj - math.sqrt(max(r * r - perp2, 0.0))
    if not (t > tmin and t < tmax):
        return ZERO3, 0.0, INF
    return Le, uniform_cone_pdf(max(sphere_one_minus_cos(r * r, c2), 1e-300)), t
