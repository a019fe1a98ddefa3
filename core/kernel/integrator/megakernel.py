"""The path tracer, L = Le + T L, as one kernel: each thread traces whole paths, all the samples of
one pixel after another, through the stages

  init_from_camera -> [intersect -> lamps crossed -> shade_background | Russian roulette -> surface
                       emission -> AOVs -> (radiance cache at the end) -> shade_surface] -> film

where shade_surface scatters (the next bounce) or passes through a transparent surface (the same
bounce, transparency.py).

``render_pixels`` is the launch: a loop over a batch of pixels that releases the GIL, so the host
(core/integrators/path.py) runs one batch per thread, and honours Esc and updates the image between
batches. The scene comes as named tuples of flat arrays (core/device/tables.py).

The stages run once per path, bounce or light sample are inlined into this kernel
(``inline="always"``: trace_path, init_from_camera, the sampler's draws, shade_surface, next_event,
the lamps crossed, the background and sun discs, shadow_transmittance, the light pick, its
probability and the picked light's sample, the hit's geometry and intersect, the shader program's
shade_point, the BSDF and its lobes' weights, evaluations and samples; their rare branches stay out
of line). numba passes a named tuple as all
its arrays' fields, so an out-of-line call of a stage that takes the light or shader table pushes
100-740 words onto the stack; before inlining, those calls were about 40% of the Cornell box's time
(perf: pushes and stack loads) and the kernel ran 1.7x slower.
"""
import numpy as np

from ..closure.bsdf import material_albedo, under_layers
from ..closure.bump import glossy_normal, needs_lift
from ..closure.layout import H_WEIGHT, HOLDOUT, LAYERS
from ..jit import njit
from ..math import dot3, max3, mul3, scale3, zero_rows
from ..offset import past
from ..ray_flags import CAMERA
from ..ray_kind import camera_ray
from ..sample.dimensions import DIM_BOUNCE0, DIM_RR_CHOICE, DIMS_PER_BOUNCE
from ..sample.sampler import begin_pixel, pixel_keys, sample_2d_pixel
from ..shader.svm import ST_EMISSION, ST_TANGENT, shade_point
from .film import add_aovs, add_sample, pixel_block, write_pixel
from .init_from_camera import init_from_camera
from .intersect import intersect, surface
from .params import (
    CAM_FORWARD,
    F_PIXEL_ANGLE,
    F_PIXEL_WIDTH,
    F_WORLD_GROUP,
    I_CAMERA_LAMPS,
    I_FILM_TRANSPARENT,
    I_HAS_EMISSION,
    I_MAX_BOUNCES,
    I_MAX_TRANSPARENT,
    I_RECURSE,
    I_SAMPLER,
    I_SEED,
    I_TERMINAL,
    I_USE_BSDF_EMISSION,
    I_WIDTH,
    I_WORLD_RAYS,
    MISS_DEPTH,
    RECURSE_ALL,
    TERMINAL_NONE,
)
from .path_state import (
    N_FIELDS,
    PREV_DELTA,
    RAY_DIRECTION,
    RAY_ORIGIN,
    RAY_TMAX,
    RAY_TMIN,
    RAYS,
    SHADOW_RAYS,
    THROUGHPUT,
    THROUGHPUT_EMISSION,
    TRANSPARENT_BACKGROUND,
    TRANSPARENT_DEPTH,
    get3,
    ray_of,
    set3,
)
from .radiance import add, add_terms
from .radiance_cache import lookup
from .roulette import continuation_probability
from .shade_background import shade_background, shade_lights_crossed, shade_suns, world_le
from .shade_surface import PASSED, SCATTERED, shade_surface, surface_emission
from .transparency import transparency

# Cycles writes the camera ray's data passes at the first surface at least this opaque.
AOV_ALPHA_THRESHOLD = 0.5

INF = float("inf")
NO_TANGENT = (0.0, 0.0, 0.0)


def scratch_rows(bounce_passes, light_groups=0):
    """The path state row, the radiance rows, a radiance-cache row, the pixel's film block and its
    sampler row for one launch."""
    k = bounce_passes
    rows = 1 + (k + 2 if k >= 0 else 0) + light_groups
    return (np.zeros(N_FIELDS), np.zeros((rows, 3)), np.zeros(3 * (k + 2) if k >= 0 else 3), pixel_block(rows),
            pixel_keys())


@njit(inline="always")
def trace_path(L, terms, s, shading, world_shading, scene, cam, pixel_filter, iopt, fopt, block, pixel, sample, px,
               py):
    """One path of sample ``sample`` in pixel (px, py) (its sampler row ``pixel``), added to the pixel's block."""
    geo, closures, emission, lights, cache, shaders = scene
    zero_rows(L)
    init_from_camera(s, cam, pixel_filter, iopt, pixel, sample, px, py)
    max_bounces = iopt[I_MAX_BOUNCES]
    has_emission = iopt[I_HAS_EMISSION] != 0
    bsdf_emission = iopt[I_USE_BSDF_EMISSION] != 0
    alpha = 1.0
    aovs_pending = True
    bounce = 0
    passed = False
    while True:
        o, d, tmin = get3(s, RAY_ORIGIN), get3(s, RAY_DIRECTION), s[RAY_TMIN]
        prim, t, u, v = intersect(geo, o, d, tmin, s[RAY_TMAX], ray_of(s, bounce))
        s[RAYS] += 1.0
        collect = bsdf_emission or s[PREV_DELTA] != 0.0
        if lights.hit_rows.shape[0] > 0 and (collect if bounce > 0 else iopt[I_CAMERA_LAMPS] != 0):
            shade_lights_crossed(L, lights, shaders, world_shading, iopt, fopt, s, o, d, tmin, t if prim >= 0 else INF,
                                 bounce)
        if prim < 0:
            # Film > Transparent: the world the camera (or smooth glass, Transparent Glass) shows is
            # transparent, alpha less the path's mean throughput, as Cycles counts it.
            hidden = iopt[I_FILM_TRANSPARENT] != 0 and s[TRANSPARENT_BACKGROUND] != 0.0
            if hidden:
                beta_e = get3(s, THROUGHPUT_EMISSION)
                alpha -= (beta_e[0] + beta_e[1] + beta_e[2]) / 3.0
            if bounce == 0:
                w = world_le(lights, shaders, world_shading, d, camera_ray())
                if iopt[I_WORLD_RAYS] & CAMERA == 0:
                    w = (0.0, 0.0, 0.0)          # the world's camera visibility off: black behind
                if not hidden:
                    add(L, fopt, mul3(get3(s, THROUGHPUT_EMISSION), w), 0, int(fopt[F_WORLD_GROUP]))
                if iopt[I_CAMERA_LAMPS] != 0:
                    shade_suns(L, lights, shaders, world_shading, iopt, fopt, s, o, d, 0)
                if aovs_pending:
                    add_aovs(block, MISS_DEPTH, (0.0, 0.0, 0.0),
                             (min(max(w[0], 0.0), 1.0), min(max(w[1], 0.0), 1.0), min(max(w[2], 0.0), 1.0)))
            elif collect:
                shade_background(L, lights, shaders, world_shading, iopt, fopt, s, o, d, bounce, hidden)
            break
        dim = DIM_BOUNCE0 + DIMS_PER_BOUNCE * (bounce + int(s[TRANSPARENT_DEPTH]))    # each vertex its own numbers
        u_rr, u3 = sample_2d_pixel(iopt[I_SAMPLER], pixel, sample, dim + DIM_RR_CHOICE)
        survive = continuation_probability(s, iopt, bounce, passed)
        ended = not u_rr < survive
        if ended and not ((has_emission and collect) or s[TRANSPARENT_BACKGROUND] != 0.0 or bounce == 0):
            break                                # nothing this hit shows counts: no need to shade it
        p, ng, ns, p_shadow, entering = surface(geo, prim, u, v, d)
        mid = geo.material_ids[prim]
        c, m, n0, nd, nc, nc_raw, tangent = closures, mid, ns, ns, ns, ns, NO_TANGENT
        if shaders.programmed[mid]:
            ns, nd, nc, nc_raw = shade_point(shading, shaders, geo, mid, prim, u, v, p, ng, ns, d, not entering, t,
                                             fopt[F_PIXEL_WIDTH], fopt[F_PIXEL_ANGLE], ray_of(s, bounce))
            c, m = shading.closures, 0
            st = shading.state
            tangent = (st[ST_TANGENT], st[ST_TANGENT + 1], st[ST_TANGENT + 2])
        elif needs_lift(closures.lobes[mid], ns, ng):
            lifted, facing = glossy_normal(ng, d, n0)
            if facing:
                ns = nc = lifted
        if c.lobes[m] & HOLDOUT and s[TRANSPARENT_BACKGROUND] != 0.0:
            # Cycles' holdout: this share of the path's throughput shows as transparent; all of it ends the path.
            h = (c.params[m, H_WEIGHT], c.params[m, H_WEIGHT + 1], c.params[m, H_WEIGHT + 2])
            beta = get3(s, THROUGHPUT)
            alpha -= (h[0] * beta[0] + h[1] * beta[1] + h[2] * beta[2]) / 3.0
            if h[0] >= 1.0 and h[1] >= 1.0 and h[2] >= 1.0:
                break
        if has_emission and collect:
            if shaders.programmed[mid]:
                st = shading.state          # clipped at 0, as light samples and constant emission are
                Le = (max(st[ST_EMISSION], 0.0), max(st[ST_EMISSION + 1], 0.0), max(st[ST_EMISSION + 2], 0.0))
            else:
                Le = (emission[mid, 0], emission[mid, 1], emission[mid, 2])
            if c.lobes[m] & LAYERS:
                Le = under_layers(c, m, -dot3(d, nc), -dot3(d, nd), Le)
            surface_emission(L, Le, lights, iopt, fopt, s, prim, o, t, d, ng, bounce)
        if bounce == 0 and aovs_pending:
            T = transparency(c, m)
            if (T[0] + T[1] + T[2]) / 3.0 <= 1.0 - AOV_ALPHA_THRESHOLD:
                aovs_pending = False
                add_aovs(block, dot3(p, (cam[CAM_FORWARD], cam[CAM_FORWARD + 1], cam[CAM_FORWARD + 2])), ns,
                         material_albedo(c, m))
        if ended:
            break
        if survive < 1.0:
            u_rr /= survive
            set3(s, THROUGHPUT, scale3(get3(s, THROUGHPUT), 1.0 / survive))
            set3(s, THROUGHPUT_EMISSION, scale3(get3(s, THROUGHPUT_EMISSION), 1.0 / survive))
        if bounce > max_bounces:
            if iopt[I_TERMINAL] != TERMINAL_NONE:
                lookup(cache, iopt[I_TERMINAL], prim, u, v, not entering, terms)
                add_terms(L, fopt, get3(s, THROUGHPUT_EMISSION), terms, bounce, bounce + 1)
            break
        if s[TRANSPARENT_DEPTH] > 0.0 and s[TRANSPARENT_DEPTH] >= iopt[I_MAX_TRANSPARENT]:
            break                                # Cycles: the surface after the last transparent bounce ends it
        if iopt[I_RECURSE] != RECURSE_ALL:
            if not max3(get3(s, THROUGHPUT)) > 0.0:
                break
        step = shade_surface(L, geo, c, closures, lights, shaders, world_shading, iopt, fopt, s, p, ng, ns,
                             (nd, nc, nc_raw), n0, tangent, p_shadow, entering, m, pixel, sample, bounce, u_rr, u3)
        passed = step == PASSED
        if passed:
            s[RAY_TMIN] = past(t)
        elif step == SCATTERED:
            bounce += 1
        else:
            break
    add_sample(block, L, alpha, s[RAYS], s[SHADOW_RAYS])


@njit(nogil=True)
def render_pixels(scene, cam, pixel_filter, iopt, fopt, pixels, first_sample, count, film, s, L, terms,
                  block, pixel, shading, world_shading):
    """Samples first_sample .. first_sample + count - 1 of each pixel of ``pixels`` (P, 3): film
    index, x and y in the full frame. s, L, terms, block and pixel are the launch's scratch (scratch_rows),
    shading and world_shading the shader programs' at surfaces and for the world
    (core/shader/tables.scratch)."""
    width = iopt[I_WIDTH]
    for j in range(pixels.shape[0]):
        i, px, py = pixels[j, 0], pixels[j, 1], pixels[j, 2]
        begin_pixel(pixel, iopt[I_SEED], py * width + px)
        zero_rows(block)
        for n in range(count):
            trace_path(L, terms, s, shading, world_shading, scene, cam, pixel_filter, iopt, fopt, block, pixel,
                       first_sample + n, px, py)
        write_pixel(film, i, block)
