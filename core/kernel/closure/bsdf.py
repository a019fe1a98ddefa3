"""A material's BSDF at one shading point: the weighted sum of the lobes in its mask, read from the
closure table (layout.py). Scalar kernels, and a batch kernel for host code (core/materials/bsdf.py).

Sampling picks one lobe in proportion to its albedo hint and returns the one-sample MIS estimate
over all the material's lobes (the mixture pdf); a failed lobe sample (a direction the lobe cannot
produce) scores 0. The pick spends the direction's first random number and rescales it, so the
samples each lobe gets keep their 2-D stratification. A lobe that is a delta at the point (a
mirror) is returned as such, without MIS. A material of one lobe returns that lobe's own sample.
The diffuse under a specular layer is weighted by 1 - the layer's albedo from wo (Cycles'
Principled layering), every lobe under a coat by the coat's factor (closure/coat.py), and every
lobe under a Principled sheen, the coat included, by what the sheen leaves (closure/sheen.py). A
material's transparency (layout.TRANSPARENT) is no lobe here: the integrator passes through it
(integrator/transparency.py).

``entering`` tells the glass which side the path arrives from (eta or 1/eta). ``nl`` holds the
lobes' own normals in the local frame, (0, 0, 1) where they have none: the diffuse lobe's (where a
bump lifts the frame of the glossy lobes and leaves the diffuse on the bumped normal,
closure/bump.py), the coat's (its Coat Normal, or the smooth surface under a bumped base) and the
coat's before its lift; the sheen's lies between the first and the last, as in Cycles.
"""
from numba import prange

from ..jit import njit
from ..math import add3, dot3, luminance, normalize3, orthonormal_basis, scale3, to_local, to_world
from .coat import coat_below, coat_eval, coat_sample
from .conductor import conductor_albedo_hint, conductor_eval, conductor_sample
from .dielectric import specular_albedo_hint, specular_eval, specular_layer_albedo, specular_sample
from .diffuse import diffuse_eval, diffuse_sample, is_rough
from .glass import glass_eval, glass_sample
from .layout import (
    BSDF_LOBES,
    C_ASPECT,
    C_BECKMANN,
    C_F0,
    C_F82,
    C_FILM,
    C_MULTISCATTER,
    C_ROUGHNESS,
    C_SCHLICK,
    C_WEIGHT,
    COAT,
    CONDUCTOR,
    D_COLOR,
    D_ROUGHNESS,
    D_WEIGHT,
    DIFFUSE,
    G_BECKMANN,
    G_ETA,
    G_F0_TINT,
    G_FILM,
    G_MULTISCATTER,
    G_MULTISCATTER_COLOR,
    G_REFRACT_ONLY,
    G_ROUGHNESS,
    G_TINT_REFLECTION,
    G_WEIGHT,
    GLASS,
    K_AMOUNT,
    K_ETA,
    K_MULTISCATTER,
    K_ROUGHNESS,
    K_TINT,
    K_WEIGHT,
    L_WEIGHT,
    LAYER_COAT,
    LAYER_SPECULAR,
    OP_ALBEDO,
    OP_EVAL,
    OP_LOBE_WEIGHT,
    OP_SAMPLE,
    S_ASPECT,
    S_ETA,
    S_FILM,
    S_MULTISCATTER,
    S_ROUGHNESS,
    S_TINT,
    S_WEIGHT,
    SH_COVER,
    SH_ROUGHNESS,
    SH_WEIGHT,
    SHEEN,
    SPECULAR,
    TRANSLUCENT,
)
from .microfacet import anisotropic_alphas
from .sheen import sheen_below, sheen_eval, sheen_ltc, sheen_sample
from .thin_film import NO_FILM
from .translucent import translucent_eval, translucent_sample

N_LOBES = 9            # bit positions; the transparency's (4) and the holdout's (7) are never in a BSDF mask
ZERO3 = (0.0, 0.0, 0.0)
UP = (0.0, 0.0, 1.0)
FLAT = (UP, UP, UP)     # no lobe with a normal of its own


@njit(inline="always")
def _row3(p, m, col):
    return (p[m, col], p[m, col + 1], p[m, col + 2])


@njit(inline="always")
def _row2(p, m, col):
    return (p[m, col], p[m, col + 1])


@njit(inline="always")
def _blend(c, m, layer, mu):
    """The layer's Fresnel blend s at mu, from its curve."""
    curve = c.layer_blend[m, layer]
    n = curve.shape[0]
    x = min(max(mu, 0.0), 1.0) * (n - 1)
    i = min(int(x), n - 2)
    f = x - i
    return curve[i] * (1 - f) + curve[i + 1] * f


@njit(inline="always")
def layer_albedo(c, m, mu):
    """The specular layer's albedo from mu as Cycles estimates it, 0 without a layer."""
    if not c.lobes[m] & SPECULAR:
        return 0.0
    p = c.params
    r = anisotropic_alphas(p[m, S_ROUGHNESS], p[m, S_ASPECT])[2]
    return specular_layer_albedo(r, p[m, S_ETA], _row3(p, m, S_TINT), p[m, S_MULTISCATTER], _row2(p, m, S_FILM),
                                 c.ggx_e, c.ggx_e_avg, c.thin_film, mu, _blend(c, m, LAYER_SPECULAR, mu))


@njit
def _under_sheen(c, m, mu, w):
    if not c.lobes[m] & SHEEN:
        return w
    p = c.params
    return scale3(w, sheen_below(_row3(p, m, SH_COVER), sheen_ltc(c.sheen_ltc, mu, p[m, SH_ROUGHNESS])[2]))


@njit
def under_layers(c, m, mu_coat, mu_sheen, w):
    """w seen through the material's sheen and coat (w itself without them), from cos theta_o mu_coat
    to the coat's normal and mu_sheen to the sheen's: what lies below them, the other lobes and, as
    in Cycles, the Principled BSDF's emission."""
    if c.lobes[m] & COAT:
        p = c.params
        k = coat_below(p[m, K_AMOUNT], p[m, K_ETA], _row3(p, m, K_TINT), mu_coat, _blend(c, m, LAYER_COAT, mu_coat))
        w = (w[0] * k[0], w[1] * k[1], w[2] * k[2])
    return _under_sheen(c, m, mu_sheen, w)


@njit(inline="always")
def _own_weight(p, m, bit):
    """The lobe's colour weight as the closure table holds it, before any layer above it."""
    if bit == DIFFUSE:
        return _row3(p, m, D_WEIGHT)
    if bit == CONDUCTOR:
        return _row3(p, m, C_WEIGHT)
    if bit == SPECULAR:
        return _row3(p, m, S_WEIGHT)
    if bit == TRANSLUCENT:
        return _row3(p, m, L_WEIGHT)
    return _row3(p, m, G_WEIGHT)


# lobe_weight, lobe_eval and lobe_sample are inlined where they are called, with the lobes of most
# materials (a material without coat or sheen, the diffuse and the Principled specular) worked out
# there: out of line, each call passed the closure table (about 90 words) through the stack.
@njit(inline="always")
def lobe_weight(c, m, bit, wo, nl):
    """The colour weight of one lobe at the point (under its layers: the diffuse's under the
    specular layer, all but the coat under the coat, all but the sheen under the sheen); the
    sheen's includes its albedo from wo."""
    if c.lobes[m] & (COAT | SHEEN) == 0:
        if bit == DIFFUSE:
            return scale3(_row3(c.params, m, D_WEIGHT), 1.0 - layer_albedo(c, m, wo[2]))
        return _own_weight(c.params, m, bit)
    return _layered_weight(c, m, bit, wo, nl)


@njit
def _layered_weight(c, m, bit, wo, nl):
    """lobe_weight's of a material with a coat or a sheen."""
    p = c.params
    mu_s = dot3(wo, sheen_normal(c, m, nl)) if c.lobes[m] & SHEEN else wo[2]
    if bit == SHEEN:
        return scale3(_row3(p, m, SH_WEIGHT), sheen_ltc(c.sheen_ltc, mu_s, p[m, SH_ROUGHNESS])[2])
    if bit == COAT:
        return _under_sheen(c, m, mu_s, _row3(p, m, K_WEIGHT))
    if bit == DIFFUSE:
        w = scale3(_row3(p, m, D_WEIGHT), 1.0 - layer_albedo(c, m, wo[2]))
    else:
        w = _own_weight(p, m, bit)
    return under_layers(c, m, dot3(wo, nl[1]), mu_s, w)


@njit(inline="always")
def _glass_eta(p, m, entering):
    return p[m, G_ETA] if entering else 1.0 / p[m, G_ETA]


@njit(inline="always")
def _glass_film(p, m, entering):
    """The glass's film, its IOR relative to the side the path arrives from (Cycles' back face: the
    film between the glass and the air seen from inside)."""
    return (p[m, G_FILM], p[m, G_FILM + 1] if entering else p[m, G_FILM + 1] / p[m, G_ETA])


@njit
def sheen_normal(c, m, nl):
    """Cycles' sheen normal: the diffuse lobe's turned towards the coat's (before its lift) by the
    coat's weight."""
    if not c.lobes[m] & COAT:
        return nl[0]
    k = min(max(c.params[m, K_AMOUNT], 0.0), 1.0)
    n = normalize3(add3(scale3(nl[0], 1.0 - k), scale3(nl[2], k)))
    return nl[0] if n[0] == 0.0 and n[1] == 0.0 and n[2] == 0.0 else n


@njit(inline="always")
def _own_normal(c, m, bit, nl):
    """The lobe's own normal in the frame: the sheen's, the coat's for the coat, the frame's (UP)
    for the others."""
    return sheen_normal(c, m, nl) if bit == SHEEN else (nl[1] if bit == COAT else UP)


@njit(inline="always")
def lobe_eval(c, m, bit, w, wo, wi, nl, entering):
    """(f_r |cos theta_i|, pdf) of one lobe of material m, of colour weight w (lobe_weight's);
    ``nl``: the lobes' own normals."""
    p = c.params
    if bit == DIFFUSE:
        nd = nl[0]
        return diffuse_eval(w, p[m, D_ROUGHNESS], _row3(p, m, D_COLOR), dot3(wi, nd), dot3(wo, nd), dot3(wi, wo))
    if bit == SPECULAR:                    # in the frame's own normal
        return specular_eval(w, p[m, S_ROUGHNESS], p[m, S_ASPECT], p[m, S_ETA], _row3(p, m, S_TINT),
                             p[m, S_MULTISCATTER], _row2(p, m, S_FILM), c.ggx_e, c.ggx_e_avg, c.thin_film, wo, wi)
    return _framed_lobe_eval(c, m, bit, w, wo, wi, nl, entering)


@njit
def _framed_lobe_eval(c, m, bit, w, wo, wi, nl, entering):
    """lobe_eval's of the lobes other than the diffuse and the specular."""
    p = c.params
    n = _own_normal(c, m, bit, nl)
    if n[2] != 1.0:
        t, b = orthonormal_basis(n)
        wo, wi = to_local(wo, t, b, n), to_local(wi, t, b, n)
    if bit == SHEEN:
        a, b, _ = sheen_ltc(c.sheen_ltc, wo[2], p[m, SH_ROUGHNESS])
        return sheen_eval(w, a, b, wo, wi)
    if bit == COAT:
        return coat_eval(w, p[m, K_ROUGHNESS], p[m, K_ETA], p[m, K_MULTISCATTER], c.ggx_e, c.ggx_e_avg, wo, wi)
    if bit == TRANSLUCENT:
        return translucent_eval(w, wi[2])
    if bit == CONDUCTOR:
        return conductor_eval(w, p[m, C_ROUGHNESS], p[m, C_ASPECT], _row3(p, m, C_F0), _row3(p, m, C_F82),
                              p[m, C_SCHLICK], p[m, C_MULTISCATTER], p[m, C_BECKMANN], _row2(p, m, C_FILM), c.ggx_e,
                              c.ggx_e_avg, c.thin_film, wo, wi)
    if bit == SPECULAR:
        return specular_eval(w, p[m, S_ROUGHNESS], p[m, S_ASPECT], p[m, S_ETA], _row3(p, m, S_TINT),
                             p[m, S_MULTISCATTER], _row2(p, m, S_FILM), c.ggx_e, c.ggx_e_avg, c.thin_film, wo, wi)
    return glass_eval(w, p[m, G_ROUGHNESS], _glass_eta(p, m, entering), p[m, G_REFRACT_ONLY], p[m, G_TINT_REFLECTION],
                      p[m, G_MULTISCATTER], _row3(p, m, G_MULTISCATTER_COLOR), p[m, G_BECKMANN],
                      _row3(p, m, G_F0_TINT), _glass_film(p, m, entering), c.glass_e, c.glass_e_avg, c.thin_film, wo,
                      wi)


@njit
def _lobe_sample_local(c, m, bit, w, wo, entering, u0, u1, u3):
    """(wi, f cos / pdf, pdf, delta) of a lobe other than the diffuse in its own frame."""
    p = c.params
    if bit == SHEEN:
        a, b, _ = sheen_ltc(c.sheen_ltc, wo[2], p[m, SH_ROUGHNESS])
        return sheen_sample(w, a, b, wo, u0, u1)
    if bit == COAT:
        return coat_sample(w, p[m, K_ROUGHNESS], p[m, K_ETA], p[m, K_MULTISCATTER], c.ggx_e, c.ggx_e_avg, wo, u0, u1)
    if bit == TRANSLUCENT:
        return translucent_sample(w, u0, u1)
    if bit == CONDUCTOR:
        return conductor_sample(w, p[m, C_ROUGHNESS], p[m, C_ASPECT], _row3(p, m, C_F0), _row3(p, m, C_F82),
                                p[m, C_SCHLICK], p[m, C_MULTISCATTER], p[m, C_BECKMANN], _row2(p, m, C_FILM), c.ggx_e,
                                c.ggx_e_avg, c.thin_film, wo, u0, u1)
    if bit == SPECULAR:
        return specular_sample(w, p[m, S_ROUGHNESS], p[m, S_ASPECT], p[m, S_ETA], _row3(p, m, S_TINT),
                               p[m, S_MULTISCATTER], _row2(p, m, S_FILM), c.ggx_e, c.ggx_e_avg, c.thin_film, wo, u0,
                               u1)
    return glass_sample(w, p[m, G_ROUGHNESS], _glass_eta(p, m, entering), p[m, G_REFRACT_ONLY],
                        p[m, G_TINT_REFLECTION], p[m, G_MULTISCATTER], _row3(p, m, G_MULTISCATTER_COLOR),
                        p[m, G_BECKMANN], _row3(p, m, G_F0_TINT), _glass_film(p, m, entering), c.glass_e,
                        c.glass_e_avg, c.thin_film, wo, u0, u1, u3)


@njit(inline="always")
def lobe_sample(c, m, bit, w, wo, nl, entering, u0, u1, u3):
    """(wi, f cos / pdf, pdf, delta) of one lobe of colour weight w; u3 is the lobe's own discrete
    choice."""
    p = c.params
    if bit == SPECULAR:                    # in the frame's own normal
        return specular_sample(w, p[m, S_ROUGHNESS], p[m, S_ASPECT], p[m, S_ETA], _row3(p, m, S_TINT),
                               p[m, S_MULTISCATTER], _row2(p, m, S_FILM), c.ggx_e, c.ggx_e_avg, c.thin_film, wo, u0,
                               u1)
    if bit == DIFFUSE:
        nd = nl[0]
        weight = w
        wi, w, pdf, delta = diffuse_sample(weight, u0, u1)
        if nd[2] != 1.0:
            t, b = orthonormal_basis(nd)
            wi = to_world(wi, t, b, nd)
        if is_rough(p[m, D_ROUGHNESS]) and pdf > 0.0:
            f, pdf = diffuse_eval(weight, p[m, D_ROUGHNESS], _row3(p, m, D_COLOR), dot3(wi, nd), dot3(wo, nd),
                                  dot3(wi, wo))
            w = scale3(f, 1.0 / pdf) if pdf > 0.0 else ZERO3
        return wi, w, pdf, delta
    return _framed_lobe_sample(c, m, bit, w, wo, nl, entering, u0, u1, u3)


@njit
def _framed_lobe_sample(c, m, bit, w, wo, nl, entering, u0, u1, u3):
    """lobe_sample's of the lobes other than the diffuse and the specular."""
    n = _own_normal(c, m, bit, nl)
    if n[2] == 1.0:
        return _lobe_sample_local(c, m, bit, w, wo, entering, u0, u1, u3)
    t, b = orthonormal_basis(n)
    wi, w, pdf, delta = _lobe_sample_local(c, m, bit, w, to_local(wo, t, b, n), entering, u0, u1, u3)
    return to_world(wi, t, b, n), w, pdf, delta


@njit(inline="always")
def _albedo_hint(c, m, bit, w, wo):
    """Rough reflectance of a lobe of colour weight w from wo, its luminance the lobe's share of the
    samples."""
    p = c.params
    if bit == CONDUCTOR:
        h = conductor_albedo_hint(w, _row3(p, m, C_F0), _row3(p, m, C_F82), p[m, C_SCHLICK], _row2(p, m, C_FILM),
                                  c.thin_film, wo)
    elif bit == SPECULAR:
        h = specular_albedo_hint(w, p[m, S_ETA], _row3(p, m, S_TINT), _row2(p, m, S_FILM), c.thin_film, wo)
    elif bit == COAT:
        h = specular_albedo_hint(w, p[m, K_ETA], (1.0, 1.0, 1.0), NO_FILM, None, wo)
    else:
        h = w
    return luminance((max(h[0], 0.0), max(h[1], 0.0), max(h[2], 0.0)))


@njit(inline="always")
def _hint(c, m, mask, bit, w, wo):
    return _albedo_hint(c, m, bit, w, wo) if mask & bit else 0.0


@njit(inline="always")
def _selection(c, m, mask, w, wo):
    """Probabilities of choosing each lobe (by bit position, N_LOBES of them; 0 for lobes the
    material lacks): by albedo hint, else uniform over its lobes."""
    h = (_hint(c, m, mask, DIFFUSE, w[0], wo), _hint(c, m, mask, CONDUCTOR, w[1], wo),
         _hint(c, m, mask, SPECULAR, w[2], wo), _hint(c, m, mask, GLASS, w[3], wo), 0.0,
         _hint(c, m, mask, COAT, w[5], wo), _hint(c, m, mask, TRANSLUCENT, w[6], wo), 0.0,
         _hint(c, m, mask, SHEEN, w[8], wo))
    total = h[0] + h[1] + h[2] + h[3] + h[5] + h[6] + h[8]
    if not total > 0.0:
        return _uniform(mask)
    q = 1.0 / total
    return (h[0] * q, h[1] * q, h[2] * q, h[3] * q, 0.0, h[5] * q, h[6] * q, 0.0, h[8] * q)


@njit(inline="always")
def _uniform(mask):
    h = ((mask & 1) * 1.0, ((mask >> 1) & 1) * 1.0, ((mask >> 2) & 1) * 1.0, ((mask >> 3) & 1) * 1.0, 0.0,
         ((mask >> 5) & 1) * 1.0, ((mask >> 6) & 1) * 1.0, 0.0, ((mask >> 8) & 1) * 1.0)
    q = 1.0 / max(h[0] + h[1] + h[2] + h[3] + h[5] + h[6] + h[8], 1.0)
    return (h[0] * q, h[1] * q, h[2] * q, h[3] * q, 0.0, h[5] * q, h[6] * q, 0.0, h[8] * q)


@njit(inline="always")
def _weight_if(c, m, mask, bit, wo, nl):
    return lobe_weight(c, m, bit, wo, nl) if mask & bit else ZERO3


# bsdf_at, bsdf_eval and bsdf_sample are inlined where the megakernel calls them: out of line, passing
# the closure table and ``at`` (36 floats) went through the stack, 78-87% of those calls' time.
@njit(inline="always")
def bsdf_at(c, m, wo, nl):
    """Material m's closure at the point, seen from wo, worked out once per shading point (as Cycles
    sets up its closures' weights and sample weights) for bsdf_eval and bsdf_sample there: (each
    lobe's colour weight under its layers, by bit position, N_LOBES of them and 0 for lobes the
    material lacks; the lobe selection probabilities)."""
    mask = c.lobes[m] & BSDF_LOBES
    w = (_weight_if(c, m, mask, DIFFUSE, wo, nl), _weight_if(c, m, mask, CONDUCTOR, wo, nl),
         _weight_if(c, m, mask, SPECULAR, wo, nl), _weight_if(c, m, mask, GLASS, wo, nl), ZERO3,
         _weight_if(c, m, mask, COAT, wo, nl), _weight_if(c, m, mask, TRANSLUCENT, wo, nl), ZERO3,
         _weight_if(c, m, mask, SHEEN, wo, nl))
    if mask & (mask - 1) == 0:             # one lobe (or none): no selection
        return w, _uniform(mask)
    return w, _selection(c, m, mask, w, wo)


@njit(inline="always")
def bsdf_eval(c, m, at, wo, wi, entering, nl, lobes=-1):
    """f_r |cos theta_i| summed over the material's lobes and the mixture pdf (0 and 0 for none);
    ``at`` is bsdf_at's at the point. ``lobes`` leaves out the lobes not in that bit mask from both
    (a light that some kinds of closure do not see, as Cycles excludes them); the pdf keeps every
    lobe's selection share."""
    mask = c.lobes[m] & BSDF_LOBES
    f, pdf = ZERO3, 0.0
    if mask & lobes == 0:
        return f, pdf
    weights, p_sel = at
    if mask & (mask - 1) == 0:
        return lobe_eval(c, m, mask, weights[bit_index(mask)], wo, wi, nl, entering)
    mask &= lobes
    for k in range(N_LOBES):
        if mask & (1 << k):
            f_k, pdf_k = lobe_eval(c, m, 1 << k, weights[k], wo, wi, nl, entering)
            f = add3(f, f_k)
            pdf += p_sel[k] * pdf_k
    return f, pdf


@njit(inline="always")
def bit_index(bit):
    k = 0
    while bit > 1:
        bit >>= 1
        k += 1
    return k


@njit
def bsdf_eval_lobes(c, m, at, wo, wi, entering, lobes, nl):
    """f_r |cos theta_i| of the lobes in the bit mask ``lobes`` only."""
    mask = c.lobes[m] & lobes & BSDF_LOBES
    weights = at[0]
    f = ZERO3
    for k in range(N_LOBES):
        if mask & (1 << k):
            f = add3(f, lobe_eval(c, m, 1 << k, weights[k], wo, wi, nl, entering)[0])
    return f


@njit(inline="always")
def bsdf_sample(c, m, at, wo, entering, u0, u1, u3, nl):
    """(wi, weight f cos / pdf, pdf, delta, the lobe's bit); u0, u1 the direction (u0 also picks the
    lobe), u3 a lobe's own discrete choice. pdf 0 marks a failed sample (also where the material has
    no lobe)."""
    mask = c.lobes[m] & BSDF_LOBES
    if mask == 0:
        return ZERO3, ZERO3, 0.0, False, 0
    weights, p_sel = at
    if mask & (mask - 1) == 0:
        wi, w, pdf, delta = lobe_sample(c, m, mask, weights[bit_index(mask)], wo, nl, entering, u0, u1, u3)
        return wi, w, pdf, delta, mask
    chosen, last, cdf, lo = -1, 0, 0.0, 0.0
    for k in range(N_LOBES):
        if mask & (1 << k):
            last = k
            if chosen < 0:
                lo = cdf
            cdf += p_sel[k]
            if chosen < 0 and not u0 >= cdf:
                chosen = k
    if chosen < 0:
        chosen = last
    width = p_sel[chosen]
    u0 = min(max((u0 - lo) / width, 0.0), 1.0 - 1e-16) if width > 0.0 else u0
    bit = 1 << chosen
    wi, w, lobe_pdf, delta = lobe_sample(c, m, bit, weights[chosen], wo, nl, entering, u0, u1, u3)
    if delta:
        return wi, scale3(w, 1.0 / max(width, 1e-12)), width, True, bit
    # A failed lobe sample is no sample of the mixture density: it scores 0, not the other lobes'
    # f at its direction. A valid one of weight 0 (a Fresnel term clipped to 0) still scores.
    f, pdf = bsdf_eval(c, m, at, wo, wi, entering, nl)
    if pdf > 0.0 and lobe_pdf > 0.0:
        return wi, scale3(f, 1.0 / pdf), pdf, False, bit
    return wi, ZERO3, pdf, False, bit


@njit
def material_albedo(c, m):
    """The sum of the lobe weights, clipped to [0, 1]: the albedo AOV."""
    p = c.params
    a = add3(add3(_row3(p, m, D_WEIGHT), _row3(p, m, C_WEIGHT)), add3(_row3(p, m, S_WEIGHT), _row3(p, m, G_WEIGHT)))
    a = add3(a, _row3(p, m, L_WEIGHT))
    return (min(max(a[0], 0.0), 1.0), min(max(a[1], 0.0), 1.0), min(max(a[2], 0.0), 1.0))


@njit(parallel=True)
def bsdf_batch(op, c, mid, entering, wo, wi, u, lobes, out_f, out_pdf, out_wi, out_delta):
    """One of the scalar kernels over N points (outputs preallocated by the caller; an op writes
    only its own): OP_EVAL f and pdf at (wo, wi); OP_EVAL_LOBES f of the lobes in ``lobes``;
    OP_SAMPLE wi, weight (in out_f), pdf, delta from u (N, 3: the direction, a lobe's own choice);
    OP_LOBE_WEIGHT the weight of lobe ``lobes``; OP_ALBEDO the albedo."""
    for i in prange(mid.shape[0]):
        _batch_point(op, c, mid, entering, wo, wi, u, lobes, out_f, out_pdf, out_wi, out_delta, i)


@njit
def _batch_point(op, c, mid, entering, wo, wi, u, lobes, out_f, out_pdf, out_wi, out_delta, i):
    """bsdf_batch's point i, out of line: numba's parallel array analysis fails on the scalar
    kernels inlined into the prange loop (it takes their tuples for array shapes)."""
    m = mid[i]
    if op == OP_ALBEDO:
        a = material_albedo(c, m)
        out_f[i, 0], out_f[i, 1], out_f[i, 2] = a[0], a[1], a[2]
        return
    wo_i = (wo[i, 0], wo[i, 1], wo[i, 2])
    at = bsdf_at(c, m, wo_i, FLAT)
    if op == OP_SAMPLE:
        wi_s, w, pdf, delta, _ = bsdf_sample(c, m, at, wo_i, entering[i], u[i, 0], u[i, 1], u[i, 2], FLAT)
        out_wi[i, 0], out_wi[i, 1], out_wi[i, 2] = wi_s[0], wi_s[1], wi_s[2]
        out_f[i, 0], out_f[i, 1], out_f[i, 2] = w[0], w[1], w[2]
        out_pdf[i] = pdf
        out_delta[i] = delta
    elif op == OP_LOBE_WEIGHT:
        w = lobe_weight(c, m, lobes, wo_i, FLAT) if c.lobes[m] & lobes & BSDF_LOBES else ZERO3
        out_f[i, 0], out_f[i, 1], out_f[i, 2] = w[0], w[1], w[2]
    else:
        wi_i = (wi[i, 0], wi[i, 1], wi[i, 2])
        if op == OP_EVAL:
            f, pdf = bsdf_eval(c, m, at, wo_i, wi_i, entering[i], FLAT)
            out_pdf[i] = pdf
        else:
            f = bsdf_eval_lobes(c, m, at, wo_i, wi_i, entering[i], lobes, FLAT)
        out_f[i, 0], out_f[i, 1], out_f[i, 2] = f[0], f[1], f[2]
