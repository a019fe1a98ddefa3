"""Emission that a ray finds off the triangles: the lamps it crosses (spheres, disks, rectangles are
not geometry, as in Cycles) and, when it leaves the scene, the world and the sun discs. Camera rays
see the world and the lamps visible to the camera (weight 1); the others are weighted by MIS
against next-event estimation."""
from ..jit import njit
from ..light import pick, tree
from ..light.layout import GROUP, INF, LINK_LIGHT, RAYS_SEEN, SHADER
from ..math import madd3, max3, mul3, scale3
from ..ray_kind import light_ray, visible
from ..shader.svm import world_radiance
from . import radiance
from .lamp_emission import lamp_le
from .params import F_WORLD_GROUP, I_WORLD_RAYS
from .path_state import PREV_DELTA, PREV_NORMAL, PREV_PDF, THROUGHPUT_EMISSION, get3, ray_of


@njit
def world_le(lights, shaders, world_shading, d, ray):
    """Le of the world along d for ``ray`` (kernel/ray_flags.py): its shader's where it has one, else
    its constant colour."""
    if lights.world_shader >= 0:
        return world_radiance(world_shading, shaders, lights.world_shader, d, ray)
    w = lights.world
    return (w[0], w[1], w[2])


@njit(inline="always")
def _add_found(L, lights, iopt, fopt, s, beta_e, k, Le, pdf, bounce):
    """Le of lamp k that a BSDF (or camera) ray found, weighted by MIS against its light sample."""
    if Le[0] > 0.0 or Le[1] > 0.0 or Le[2] > 0.0:
        w = radiance.emission_weight(iopt, s[PREV_PDF], s[PREV_DELTA] != 0.0, pdf)
        radiance.add(L, fopt, scale3(mul3(beta_e, Le), w), bounce, int(lights.rows[k, GROUP]))


@njit(inline="always")
def _graph_le(lights, shaders, world_shading, k, Le, q, d, t, bounce):
    """Le of lamp k found at q, its varying node graph's factor applied (lamp_emission.py)."""
    if lights.rows[k, SHADER] < 0.0 or not max3(Le) > 0.0:
        return Le
    return mul3(Le, lamp_le(world_shading, shaders, lights.tag, lights.rows, k, q, d, t, light_ray(bounce)))


@njit(inline="always")
def _add_crossed(L, lights, shaders, world_shading, iopt, fopt, s, beta_e, ray, k, o, d, t_min, t_surface, bounce):
    if visible(ray, int(lights.rows[k, RAYS_SEEN])):
        Le, pdf, t = pick.hit(lights, k, o, get3(s, PREV_NORMAL), d, t_min, t_surface, bounce == 0)
        Le = _graph_le(lights, shaders, world_shading, k, Le, madd3(o, d, t), d, t, bounce)
        _add_found(L, lights, iopt, fopt, s, beta_e, k, Le, pdf, bounce)


@njit(inline="always")
def shade_lights_crossed(L, lights, shaders, world_shading, iopt, fopt, s, o, d, t_min, t_surface, bounce):
    """The lamps crossed between t_min (past a transparent surface: integrator/transparency.py) and
    t_surface: each one a ray can meet, or with many lamps those whose
    light-tree boxes the ray crosses (pick.hit tells which of them it meets). Camera rays (bounce
    0) see the lamps visible to the camera, with weight 1."""
    beta_e = get3(s, THROUGHPUT_EMISSION)
    ray = ray_of(s, bounce)
    nodes = lights.tree_nodes
    if nodes.shape[0] == 0:
        for j in range(lights.hit_rows.shape[0]):
            _add_crossed(L, lights, shaders, world_shading, iopt, fopt, s, beta_e, ray, lights.hit_rows[j], o, d,
                         t_min, t_surface, bounce)
        return
    inv = (1.0 / d[0] if d[0] != 0.0 else INF, 1.0 / d[1] if d[1] != 0.0 else INF, 1.0 / d[2] if d[2] != 0.0 else INF)
    i = tree.next_crossed(nodes, lights.tree_links, 0, o, inv, t_min, t_surface)
    while i >= 0:
        _add_crossed(L, lights, shaders, world_shading, iopt, fopt, s, beta_e, ray, lights.tree_links[i, LINK_LIGHT],
                     o, d, t_min, t_surface, bounce)
        i = tree.next_crossed(nodes, lights.tree_links, i + 1, o, inv, t_min, t_surface)


@njit(inline="always")
def shade_background(L, lights, shaders, world_shading, iopt, fopt, s, o, d, bounce, world_hidden):
    """A ray that left the scene after ``bounce`` > 0 scatterings (camera rays: the megakernel);
    ``world_hidden``: the world shows as transparent there (Film > Transparent), the sun discs do not."""
    beta_e = get3(s, THROUGHPUT_EMISSION)
    ray = ray_of(s, bounce)
    if not world_hidden and (lights.world_shader >= 0 or max3(lights.world) > 0.0) and \
            visible(ray, iopt[I_WORLD_RAYS]):
        Le = world_le(lights, shaders, world_shading, d, ray)
        pdf = pick.world_pdf(lights, o, get3(s, PREV_NORMAL), d)
        w = radiance.emission_weight(iopt, s[PREV_PDF], s[PREV_DELTA] != 0.0, pdf)
        radiance.add(L, fopt, scale3(mul3(beta_e, Le), w), bounce, int(fopt[F_WORLD_GROUP]))
    shade_suns(L, lights, shaders, world_shading, iopt, fopt, s, o, d, bounce)


@njit(inline="always")
def shade_suns(L, lights, shaders, world_shading, iopt, fopt, s, o, d, bounce):
    """The sun discs a ray leaving the scene meets (a camera ray: those visible to the camera)."""
    beta_e = get3(s, THROUGHPUT_EMISSION)
    ray = ray_of(s, bounce)
    for j in range(lights.escape_rows.shape[0]):
        k = lights.escape_rows[j]
        if visible(ray, int(lights.rows[k, RAYS_SEEN])):
            Le, pdf = pick.escaped(lights, k, o, get3(s, PREV_NORMAL), d)
            Le = _graph_le(lights, shaders, world_shading, k, Le, o, d, INF, bounce)
            _add_found(L, lights, iopt, fopt, s, beta_e, k, Le, pdf, bounce)
