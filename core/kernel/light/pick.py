"""One light of the table picked for next-event estimation (importance.py: by its estimated
irradiance at the shading point), and the dispatch on its tag. Densities returned here include the
pick's probability, at the point the ray left where a ray found the light.

The pick spends the first coordinate of the light sample's 2-D point and rescales it: the pixel's
points that land on one light are then still a stratified 2-D set over it (Sobol's stratification
survives), where an independent pick number would leave each light a random subset of them."""
from ..jit import njit
from . import ellipse, importance, point, rect, spot, sun, triangle, world
from .layout import ELLIPSE, NO_MIS, POINT, RADIUS, RECT, SPOT, SUN, TRIANGLES, ZERO3
from .row import no_sample


@njit
def sample_light(lights, k, p, u0, u1):
    """The sample of light k (density without the pick)."""
    tag, rows = lights.tag, lights.rows
    kind = tag[k]
    if kind == POINT:
        return point.sample(rows, k, p, u0, u1)
    if kind == SPOT:
        return spot.sample(rows, k, p, u0, u1)
    if kind == SUN:
        return sun.sample(rows, k, p, u0, u1)
    if kind == RECT:
        return rect.sample(rows, k, p, u0, u1)
    if kind == ELLIPSE:
        return ellipse.sample(rows, k, p, u0, u1)
    if kind == TRIANGLES:
        return triangle.sample(lights.tris, p, u0, u1)
    return world.sample(rows, k, lights.env_marginal, lights.env_conditional, u0, u1)


@njit
def sample(lights, p, u0, u1):
    """Next-event sample at p: a light picked with u0, sampled with (u0 rescaled, u1). The light's
    row index comes last (-1 for none)."""
    if lights.tag.shape[0] == 0:
        wi, dist, q, n, Le, pdf, delta = no_sample()
        return wi, dist, q, n, Le, pdf, delta, -1
    k, prob, u0 = importance.choose(lights, p, u0)
    wi, dist, q, n, Le, pdf, delta = sample_light(lights, k, p, u0, u1)
    return wi, dist, q, n, Le, pdf * prob, delta, k


@njit(inline="always")
def hittable(lights, k):
    """Whether a BSDF ray can meet light k: spheres (points and spots of radius > 0), rectangles and
    ellipses, unless its Multiple Importance is off."""
    if lights.rows[k, NO_MIS] != 0.0:
        return False
    kind = lights.tag[k]
    if kind == POINT or kind == SPOT:
        return lights.rows[k, RADIUS] > 0.0
    return kind == RECT or kind == ELLIPSE


@njit
def hit(lights, k, o, d, tmax):
    """(Le, pdf) of analytic light k (sphere, disk or rectangle) met by the ray (o, d) before tmax."""
    rows = lights.rows
    kind = lights.tag[k]
    if rows[k, NO_MIS] != 0.0:
        return ZERO3, 0.0
    if kind == POINT:
        Le, pdf = point.hit(rows, k, o, d, tmax)
    elif kind == SPOT:
        Le, pdf = spot.hit(rows, k, o, d, tmax)
    elif kind == RECT:
        Le, pdf = rect.hit(rows, k, o, d, tmax)
    elif kind == ELLIPSE:
        Le, pdf = ellipse.hit(rows, k, o, d, tmax)
    else:
        Le, pdf = ZERO3, 0.0
    if not pdf > 0.0:
        return Le, 0.0
    return Le, pdf * importance.probability(lights, k, o)


@njit
def escaped(lights, k, o, d):
    """(Le, pdf) that sun k sends along d to a ray from o leaving the scene."""
    if lights.rows[k, NO_MIS] != 0.0:
        return ZERO3, 0.0
    Le, pdf = sun.escaped(lights.rows, k, d)
    if not pdf > 0.0:
        return Le, 0.0
    return Le, pdf * importance.probability(lights, k, o)


@njit
def world_pdf(lights, o, d):
    """NEE density, with the pick, of direction d for a ray from o that leaves the scene (0 where the
    world is not among the lights: black, or its Multiple Importance turned off)."""
    k = lights.world_row
    if k < 0:
        return 0.0
    return world.pdf(lights.env_marginal, lights.env_conditional, d) * importance.probability(lights, k, o)


@njit
def triangle_pdf(lights, o, prob, area, t, d, ng):
    """NEE density, for a ray from o, of the point at distance t along d on an emissive triangle
    (with the pick)."""
    for k in range(lights.tag.shape[0]):
        if lights.tag[k] == TRIANGLES:
            return triangle.pdf(prob, area, t, d, ng) * importance.probability(lights, k, o)
    return 0.0
