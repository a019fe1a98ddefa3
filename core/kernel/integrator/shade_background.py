"""Emission that a ray finds off the triangles: the lamps it crosses (spheres, disks, rectangles are
not geometry, as in Cycles) and, when it leaves the scene, the world and the sun discs. Camera rays
see the world only; the others are weighted by MIS against next-event estimation."""
from ..jit import njit
from ..light import pick
from ..math import max3, mul3, scale3
from ..shader.svm import world_radiance
from . import radiance
from .path_state import PREV_DELTA, PREV_PDF, THROUGHPUT_EMISSION, get3


@njit
def world_le(lights, shaders, world_shading, d, camera, depth):
    """Le of the world along d: its shader's where it has one, else its constant colour."""
    if lights.world_shader >= 0:
        return world_radiance(world_shading, shaders, lights.world_shader, d, camera, depth)
    w = lights.world
    return (w[0], w[1], w[2])


@njit
def shade_lights_crossed(L, lights, iopt, fopt, s, o, d, t_surface, bounce):
    beta_e = get3(s, THROUGHPUT_EMISSION)
    for j in range(lights.hit_rows.shape[0]):
        Le, pdf = pick.hit(lights, lights.hit_rows[j], o, d, t_surface)
        if Le[0] > 0.0 or Le[1] > 0.0 or Le[2] > 0.0:
            w = radiance.emission_weight(iopt, s[PREV_PDF], s[PREV_DELTA] != 0.0, pdf)
            radiance.add(L, fopt, scale3(mul3(beta_e, Le), w), bounce)


@njit
def shade_background(L, lights, shaders, world_shading, iopt, fopt, s, o, d, bounce):
    """A ray that left the scene after ``bounce`` > 0 scatterings (camera rays: the megakernel)."""
    beta_e = get3(s, THROUGHPUT_EMISSION)
    if lights.world_shader >= 0 or max3(lights.world) > 0.0:
        Le = world_le(lights, shaders, world_shading, d, False, bounce)
        w = radiance.emission_weight(iopt, s[PREV_PDF], s[PREV_DELTA] != 0.0, pick.world_pdf(lights, o, d))
        radiance.add(L, fopt, scale3(mul3(beta_e, Le), w), bounce)
    for j in range(lights.escape_rows.shape[0]):
        Le, pdf = pick.escaped(lights, lights.escape_rows[j], o, d)
        if Le[0] > 0.0 or Le[1] > 0.0 or Le[2] > 0.0:
            w = radiance.emission_weight(iopt, s[PREV_PDF], s[PREV_DELTA] != 0.0, pdf)
            radiance.add(L, fopt, scale3(mul3(beta_e, Le), w), bounce)
