"""The surface stage at a path vertex x: the emission Le(x) that the ray found, then
next-event estimation (a light sample, its BSDF value and a shadow ray), then a BSDF sample that
continues the path, or a pass through the surface's transparency (transparency.py). Russian
roulette has been played before, at the hit (roulette.py).

Cycles' convention for depth: max_bounces = N does NEE at vertices 0..N and only collects emission
at vertex N+1. The solution methods restrict which lobes a path continues through (I_RECURSE); the
others give direct light only, through NEE and the BSDF ray that finds an emitter and stops there.
"""

from ..closure import bump
from ..closure.bsdf import UP, bsdf_at, bsdf_eval, bsdf_eval_lobes, bsdf_sample, sheen_normal, under_layers
from ..closure.layout import COAT, DIFFUSE, DIFFUSE_KINDS, G_ROUGHNESS, GLASS, LAYERS, SHEEN, TRANSLUCENT
from ..jit import njit
from ..light import pick, triangle
from ..light.layout import (
    GROUP,
    LOBES_SEEN,
    NO_MIS,
    NO_SHADOW,
    PRIM_AREA,
    PRIM_GROUP,
    PRIM_PROB,
    SHADER,
    TRI_GROUP,
    TRI_LOBES_SEEN,
    TRI_PRIM,
    TRI_SHADER,
)
from ..math import cross3, dot3, madd3, max3, mul3, normalize3, orthonormal_basis, scale3, to_local, to_world
from ..offset import shadow_segment, spawn
from ..ray_kind import light_ray, scattered_flags
from ..sample.dimensions import (
    DIM_BOUNCE0,
    DIM_BSDF,
    DIM_LIGHT,
    DIMS_PER_BOUNCE,
)
from ..sample.sampler import sample_2d_pixel
from ..shader.svm import world_radiance
from . import radiance
from .emission import emission_at
from .lamp_emission import lamp_le
from .params import F_TRANSPARENT_ROUGHNESS, I_RECURSE, I_SAMPLER, I_USE_BSDF_EMISSION, I_USE_NEE, RECURSE_ALL
from .path_state import (
    DIFFUSE_DEPTH,
    GLOSSY_DEPTH,
    PREV_DELTA,
    PREV_NORMAL,
    PREV_PDF,
    RAY_DIRECTION,
    RAY_FLAGS,
    RAY_ORIGIN,
    RAY_TMAX,
    RAY_TMIN,
    SHADOW_RAYS,
    THROUGHPUT,
    THROUGHPUT_EMISSION,
    TRANSMISSION_DEPTH,
    TRANSPARENT_BACKGROUND,
    TRANSPARENT_DEPTH,
    get3,
    set3,
)
from .transparency import pass_probability, shadow_transmittance, transparency

FAR = 1e30
ENDED, SCATTERED, PASSED = 0, 1, 2         # what shade_surface did with the path


@njit
def surface_emission(L, Le, lights, iopt, fopt, s, prim, o, t, d, ng, bounce):
    """Le of the emissive triangle hit (both sides), weighted by MIS against the light sample that
    could have chosen it."""
    if not max3(Le) > 0.0:
        return
    w = 1.0
    if bounce > 0:
        count = lights.tag.shape[0]
        pdf = pick.triangle_pdf(lights, o, get3(s, PREV_NORMAL), lights.prims[prim, PRIM_PROB],
                                lights.prims[prim, PRIM_AREA], t, d, ng) if count else 0.0
        w = radiance.emission_weight(iopt, s[PREV_PDF], s[PREV_DELTA] != 0.0, pdf)
    group = int(lights.prims[prim, PRIM_GROUP])
    radiance.add(L, fopt, scale3(mul3(get3(s, THROUGHPUT_EMISSION), Le), w), bounce, group)


@njit(inline="always")
def _differs(a, b):
    return a[0] != b[0] or a[1] != b[1] or a[2] != b[2]


@njit(inline="always")
def _in_frame(n, t, b, ns):
    """A lobe's own normal n in the frame (t, b, ns): exactly UP where it is ns."""
    return to_local(n, t, b, ns) if _differs(n, ns) else UP


@njit
def _bump_corrected(f, closures, mid, at, wo_l, wi_l, entering, lobes, bump_normals, frame, wi, sampled):
    """f (all lobes in ``lobes``) with the bump correction (closure/bump.py); ``at``: bsdf_at's."""
    n0, nd, nc, nl = bump_normals
    t, b, ns = frame
    zero = (0.0, 0.0, 0.0)
    f_d = bsdf_eval_lobes(closures, mid, at, wo_l, wi_l, entering, DIFFUSE & lobes, nl)
    has = closures.lobes[mid] & lobes
    f_s = bsdf_eval_lobes(closures, mid, at, wo_l, wi_l, entering, SHEEN, nl) if has & SHEEN else zero
    n_s = to_world(sheen_normal(closures, mid, nl), t, b, ns) if has & SHEEN else nd
    coat = has & COAT and _differs(nc, ns)
    f_c = bsdf_eval_lobes(closures, mid, at, wo_l, wi_l, entering, COAT, nl) if coat else zero
    return bump.corrected(f, f_d, f_s, f_c, n0, nd, n_s, ns, nc, wi, sampled)


@njit(inline="always")
def next_event(L, geo, closures, scene_closures, lights, shaders, world_shading, iopt, fopt, beta, p, n_pick, ng,
               p_shadow, frame, bump_normals, bumped, at, wo_l, entering, mid, u0, u1, bounce, bsdf_share,
               transparent_depth):
    """A light sample in the area form with its shadow ray: light that scatters once more at x.
    ``closures`` row ``mid`` is the vertex's BSDF; the shadow ray looks up the surfaces it crosses in
    the scene's own table ``scene_closures`` (the vertex's may be its program's one-row scratch).
    Returns whether a shadow ray was cast. ``n_pick``: the point's orientation for the light pick
    (pick_normal). ``bump_normals``: (the shading normal before a bump, the
    diffuse lobe's normal and the coat's (world), the lobes' normals in the frame), read where ``bumped``;
    ``at``: the BSDF at the point (bsdf_at).
    ``bsdf_share``: the chance the path scatters by the BSDF here rather than pass through (transparency.py), which
    scales the BSDF strategy's density in the MIS weight."""
    wi, dist, q, nq, Le, pdf, delta, k, tri = pick.sample(lights, p, n_pick, u0, u1)
    if not pdf > 0.0:
        return False
    t, b, n = frame
    wi_l = to_local(wi, t, b, n)
    nl = bump_normals[3]
    # A light's ray visibility (an emissive triangle's: its object's) leaves out the closures it is
    # invisible to (as Cycles does).
    seen = int(lights.tris[tri, TRI_LOBES_SEEN]) if tri >= 0 else int(lights.rows[k, LOBES_SEEN])
    f, pdf_bsdf = bsdf_eval(closures, mid, at, wo_l, wi_l, entering, nl, seen)
    if bumped:
        f = _bump_corrected(f, closures, mid, at, wo_l, wi_l, entering, seen, bump_normals, frame, wi, False)
    w = 1.0
    if iopt[I_USE_BSDF_EMISSION] != 0 and not delta and lights.rows[k, NO_MIS] == 0.0:
        w = radiance.power_heuristic(pdf, pdf_bsdf * bsdf_share)
    beta_f = mul3(beta, f)
    # A world shader's radiance, and a varying emission's, is evaluated only where the shadow ray
    # finds the light unblocked; a lamp's varying graph scales its Le there.
    world = k == lights.world_row and lights.world_shader >= 0
    shaded = tri >= 0 and lights.tris[tri, TRI_SHADER] >= 0.0
    lamp_graph = tri < 0 and lights.rows[k, SHADER] >= 0.0
    c = scale3(beta_f if world or shaded else mul3(beta_f, Le), w / pdf)
    if not max3(c) > 0.0:
        return False
    # Light below the facet but above the smooth shading surface is accepted: the shadow ray from
    # the lifted point decides (no black facets at the terminator).
    origin = spawn(p, p_shadow, ng, wi_l[2] >= 0.0)
    direction, length = shadow_segment(origin, wi, dist, q, nq)
    if length > 0.0 and lights.rows[k, NO_SHADOW] == 0.0:
        tr = shadow_transmittance(geo, scene_closures, shaders, world_shading, iopt, fopt, origin, direction, length,
                                  bounce, transparent_depth)
        if not max3(tr) > 0.0:
            return True
        beta_f = mul3(beta_f, tr)
        c = mul3(c, tr)
    if world:
        c = scale3(mul3(beta_f, world_radiance(world_shading, shaders, lights.world_shader, wi, light_ray(bounce + 1))),
                   w / pdf)
    elif lamp_graph:
        c = mul3(c, lamp_le(world_shading, shaders, lights.tag, lights.rows, k, q, wi, dist, light_ray(bounce + 1)))
    elif shaded:
        b1, b2 = triangle.barycentrics(lights.tris, tri, q)
        c = mul3(c, emission_at(world_shading, shaders, geo, fopt, int(lights.tris[tri, TRI_SHADER]),
                                int(lights.tris[tri, TRI_PRIM]), b1, b2, wi, dist, light_ray(bounce + 1)))
    elif tri >= 0:
        emitter = geo.material_ids[int(lights.tris[tri, TRI_PRIM])]
        if scene_closures.lobes[emitter] & LAYERS:    # a coated emitter is seen through its coat (Cycles)
            mu = abs(dot3(wi, nq))
            c = under_layers(scene_closures, emitter, mu, mu, c)
    if not max3(c) > 0.0:
        return True
    group = lights.tris[tri, TRI_GROUP] if tri >= 0 else lights.rows[k, GROUP]
    radiance.add(L, fopt, c, bounce + 1, int(group))
    return True


@njit(inline="always")
def pick_normal(closures, mid, ns, bumped):
    """The orientation the light pick weighs lights by at this point (light/importance.py): the shading
    normal where the BSDF only reflects about it; none, (0, 0, 0), where light from behind may pass
    through, or where a lobe has a normal of its own (a bump, a coat normal), which may reflect light
    from below ns's horizon: light samples would find that light only by the pick's defensive share."""
    if bumped or closures.lobes[mid] & (GLASS | TRANSLUCENT):
        return (0.0, 0.0, 0.0)
    return ns


@njit
def shading_axes(n, tangent):
    """(t, b) completing n to a right-handed frame: t the tangent made perpendicular to n, as Cycles
    frames an anisotropic microfacet lobe, or any pair where the tangent is 0 or along n."""
    t = normalize3(madd3(tangent, n, -dot3(tangent, n)))
    if t[0] == 0.0 and t[1] == 0.0 and t[2] == 0.0:
        return orthonormal_basis(n)
    return t, cross3(n, t)


@njit(inline="always")
def shade_surface(L, geo, closures, scene_closures, lights, shaders, world_shading, iopt, fopt, s, p, ng, ns,
                  lobe_normals, n0, tangent, p_shadow, entering, mid, pixel, sample, bounce, u_rr, u3):
    """NEE, then the BSDF sample that continues the path or the pass through the surface (written to
    s): ENDED, SCATTERED or PASSED. ``ns`` is the shading frame's normal, ``lobe_normals`` the lobes' own
    (svm.shade_point: the diffuse lobe's, the coat's and the coat's before lifting) and ``n0`` the shading
    normal before a shader's bump or normal map (all ns where it has none);
    ``tangent`` the program's tangent, the frame's first axis (made perpendicular to ns) for the
    anisotropic lobes, or 0; (u_rr, u3) the vertex's pair DIM_RR_CHOICE, u_rr rescaled past the
    roulette: u_rr picks a pass through the surface, u3 the lobe."""
    kind = iopt[I_SAMPLER]
    transparent_depth = s[TRANSPARENT_DEPTH]
    dim = DIM_BOUNCE0 + DIMS_PER_BOUNCE * (bounce + int(transparent_depth))     # each vertex its own numbers
    d = get3(s, RAY_DIRECTION)
    t, b = shading_axes(ns, tangent)
    frame = (t, b, ns)
    wo_l = to_local(scale3(d, -1.0), t, b, ns)
    wo_l = (wo_l[0], wo_l[1], max(wo_l[2], 1e-9))     # ns faces the viewer (intersect.surface)
    beta = get3(s, THROUGHPUT)
    nd, nc, nc_raw = lobe_normals
    bumped = _differs(n0, ns) or _differs(nd, ns) or _differs(nc, ns)
    nl = (_in_frame(nd, t, b, ns), _in_frame(nc, t, b, ns), _in_frame(nc_raw, t, b, ns))
    bump_normals = (n0, nd, nc, nl)
    at = bsdf_at(closures, mid, wo_l, nl)
    T = transparency(closures, mid)
    q = pass_probability(closures, mid, T)
    n_pick = pick_normal(closures, mid, ns, bumped)

    if iopt[I_USE_NEE] != 0 and q < 1.0:
        u0, u1 = sample_2d_pixel(kind, pixel, sample, dim + DIM_LIGHT)
        if next_event(L, geo, closures, scene_closures, lights, shaders, world_shading, iopt, fopt, beta, p, n_pick, ng,
                      p_shadow, frame, bump_normals, bumped, at, wo_l, entering, mid, u0, u1, bounce, 1.0 - q,
                      transparent_depth):
            s[SHADOW_RAYS] += 1.0

    if q > 0.0:
        if u_rr < q:
            set3(s, THROUGHPUT, mul3(beta, scale3(T, 1.0 / q)))
            set3(s, THROUGHPUT_EMISSION, mul3(get3(s, THROUGHPUT_EMISSION), scale3(T, 1.0 / q)))
            s[TRANSPARENT_DEPTH] = transparent_depth + 1.0
            return PASSED
        beta = scale3(beta, 1.0 / (1.0 - q))

    u0, u1 = sample_2d_pixel(kind, pixel, sample, dim + DIM_BSDF)
    wi_l, weight, pdf, delta, lobe = bsdf_sample(closures, mid, at, wo_l, entering, u0, u1, u3, nl)
    if not pdf > 0.0:
        return ENDED
    wi = to_world(wi_l, t, b, ns)
    if bumped and not delta:
        f = _bump_corrected(scale3(weight, pdf), closures, mid, at, wo_l, wi_l, entering, -1, bump_normals, frame, wi,
                            True)
        weight = scale3(f, 1.0 / pdf)
    recurse = iopt[I_RECURSE]
    beta_e = mul3(beta, weight)
    if recurse == RECURSE_ALL or delta:          # delta lobes are glossy in the limit
        beta = beta_e
    elif recurse == 0:
        beta = (0.0, 0.0, 0.0)
    else:
        beta = mul3(beta, scale3(bsdf_eval_lobes(closures, mid, at, wo_l, wi_l, entering, recurse, nl), 1.0 / pdf))
    if iopt[I_USE_BSDF_EMISSION] == 0:
        beta_e = beta               # emission found by a non-recursing ray would get MIS weight 0
    above = dot3(wi, ng) > 0.0
    # Reflection must stay above the geometric surface (a lobe on a normal of its own may reflect
    # below the frame's); refraction is trusted, as in Cycles, and leaves on whichever geometric side
    # it points to; a translucent sample must go below (Cycles).
    transmitted = wi_l[2] < 0.0 and lobe & (GLASS | TRANSLUCENT) != 0
    if not (above or transmitted) or (above and lobe == TRANSLUCENT) or not max3(beta_e) > 0.0:
        return ENDED
    set3(s, RAY_ORIGIN, spawn(p, p, ng, above))
    set3(s, RAY_DIRECTION, normalize3(wi))
    s[RAY_TMIN] = 0.0
    s[RAY_TMAX] = FAR
    set3(s, THROUGHPUT, beta)
    set3(s, THROUGHPUT_EMISSION, beta_e)
    s[PREV_PDF] = pdf * (1.0 - q)
    s[PREV_DELTA] = 1.0 if delta else 0.0
    set3(s, PREV_NORMAL, n_pick)
    if not (transmitted and lobe == GLASS and closures.params[mid, G_ROUGHNESS] <= fopt[F_TRANSPARENT_ROUGHNESS]):
        s[TRANSPARENT_BACKGROUND] = 0.0      # only smooth enough glass keeps the background transparent
    s[RAY_FLAGS] = scattered_flags(lobe & DIFFUSE_KINDS != 0, delta, transmitted)
    depth = TRANSMISSION_DEPTH if transmitted else (DIFFUSE_DEPTH if lobe & DIFFUSE_KINDS else GLOSSY_DEPTH)
    s[depth] += 1.0
    return SCATTERED
