"""One light of the table picked for next-event estimation (importance.py: by its estimated
irradiance at the shading point), and the dispatch on its tag. Densities returned here include the
pick's probability, at the point the ray left where a ray found the light.

The pick spends the first coordinate of the light sample's 2-D point and rescales it: the pixel's
points that land on one light are then still a stratified 2-D set over it (Sobol's stratification
survives), where an independent pick number would leave each light a random subset of them."""
import math

from ..jit import njit
from ..math import scale3
from . import ellipse, importance, point, rect, spot, sun, triangle, world
from .layout import DIR, ELLIPSE, INF, NO_MIS, POINT, RECT, SPOT, SPREAD_NORM, SPREAD_TAN, SUN, TRIANGLES, WORLD, ZERO3
from .row import no_sample


@njit(inline="always")
def spread_attenuation(rows, k, wi):
    """Cycles' spread of area lamp k towards -wi (wi: from the lit point to the lamp): a soft box's
    grid, max((tan a - tan theta) / (tan a - a), 0) with theta from the emitting normal; 1 at 180."""
    norm = rows[k, SPREAD_NORM]
    if norm == 0.0:
        return 1.0
    cos_t = -(wi[0] * rows[k, DIR] + wi[1] * rows[k, DIR + 1] + wi[2] * rows[k, DIR + 2])
    if not cos_t > 0.0:
        return 0.0
    tan_t = math.sqrt(max(1.0 - cos_t * cos_t, 0.0)) / cos_t
    return max((rows[k, SPREAD_TAN] - tan_t) * norm, 0.0)


@njit
def _spread_sample(rows, k, s):
    wi, dist, q, n, Le, pdf, delta = s
    return wi, dist, q, n, scale3(Le, spread_attenuation(rows, k, wi)), pdf, delta


@njit
def sample_lamp(tag, rows, k, p, u0, u1):
    """The sample of lamp k, a point, spot, sun, rectangle or ellipse (density without the pick)."""
    kind = tag[k]
    if kind == POINT:
        return point.sample(rows, k, p, u0, u1)
    if kind == SPOT:
        return spot.sample(rows, k, p, u0, u1)
    if kind == SUN:
        return sun.sample(rows, k, p, u0, u1)
    if kind == RECT:
        return _spread_sample(rows, k, rect.sample(rows, k, p, u0, u1))
    return _spread_sample(rows, k, ellipse.sample(rows, k, p, u0, u1))


@njit(inline="always")
def sample_light(lights, k, p, u0, u1):
    """The sample of light k (density without the pick)."""
    kind = lights.tag[k]
    if kind == TRIANGLES:
        wi, dist, q, n, Le, pdf, delta, _ = triangle.sample(lights.tris, p, u0, u1)
        return wi, dist, q, n, Le, pdf, delta
    if kind == WORLD:
        return world.sample(lights.rows, k, lights.env_marginal, lights.env_conditional, u0, u1)
    return sample_lamp(lights.tag, lights.rows, k, p, u0, u1)


@njit(inline="always")
def sample(lights, p, n, u0, u1):
    """Next-event sample at p (oriented by n, importance.py): a light picked with u0, sampled with
    (u0 rescaled, u1). The light's row index follows (-1 for none), then the emissive triangle's row
    in ``tris`` (-1 for any other light)."""
    if lights.tag.shape[0] == 0:
        wi, dist, q, n, Le, pdf, delta = no_sample()
        return wi, dist, q, n, Le, pdf, delta, -1, -1
    k, prob, u0 = importance.choose(lights, p, n, u0)
    if lights.tag[k] == TRIANGLES:
        wi, dist, q, n, Le, pdf, delta, i = triangle.sample(lights.tris, p, u0, u1)
        return wi, dist, q, n, Le, pdf * prob, delta, k, i
    wi, dist, q, n, Le, pdf, delta = sample_light(lights, k, p, u0, u1)
    return wi, dist, q, n, Le, pdf * prob, delta, k, -1


@njit(inline="always")
def hit(lights, k, o, n_o, d, tmin, tmax, camera=False):
    """(Le, pdf, t) of analytic light k (sphere, disk or rectangle) met by the ray (o, d) at t between tmin
    and tmax (n_o: the orientation of o for the pick, importance.py); 0 for any other light, and for a
    lamp whose Multiple Importance is off unless ``camera`` (Cycles shows such a lamp to camera rays)."""
    rows = lights.rows
    kind = lights.tag[k]
    if rows[k, NO_MIS] != 0.0 and not camera:
        return ZERO3, 0.0, INF
    if kind == POINT:
        Le, pdf, t = point.hit(rows, k, o, d, tmin, tmax)
    elif kind == SPOT:
        Le, pdf, t = spot.hit(rows, k, o, d, tmin, tmax)
    elif kind == RECT:
        Le, pdf, t = rect.hit(rows, k, o, d, tmin, tmax)
        Le = scale3(Le, spread_attenuation(rows, k, d))
    elif kind == ELLIPSE:
        Le, pdf, t = ellipse.hit(rows, k, o, d, tmin, tmax)
        Le = scale3(Le, spread_attenuation(rows, k, d))
    else:
        Le, pdf, t = ZERO3, 0.0, INF
    if not pdf > 0.0:
        return Le, 0.0, t
    return Le, pdf * importance.probability(lights, k, o, n_o), t


@njit
def escaped(lights, k, o, n_o, d):
    """(Le, pdf) that sun k sends along d to a ray from o leaving the scene."""
    if lights.rows[k, NO_MIS] != 0.0:
        return ZERO3, 0.0
    Le, pdf = sun.escaped(lights.rows, k, d)
    if not pdf > 0.0:
        return Le, 0.0
    return Le, pdf * importance.probability(lights, k, o, n_o)


@njit(inline="always")
def world_pdf(lights, o, n_o, d):
    """NEE density, with the pick, of direction d for a ray from o that leaves the scene (0 where the
    world is not among the lights: black, or its Multiple Importance turned off)."""
    k = lights.world_row
    if k < 0:
        return 0.0
    return world.pdf(lights.env_marginal, lights.env_conditional, d) * importance.probability(lights, k, o, n_o)


@njit
def triangle_pdf(lights, o, n_o, prob, area, t, d, ng):
    """NEE density, for a ray from o, of the point at distance t along d on an emissive triangle
    (with the pick)."""
    for k in range(lights.tag.shape[0]):
        if lights.tag[k] == TRIANGLES:
            return triangle.pdf(prob, area, t, d, ng) * importance.probability(lights, k, o, n_o)
    return 0.0
