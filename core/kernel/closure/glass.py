"""Rough dielectric reflection and refraction (Walter et al. 2007), in Cycles' convention: ``eta`` is
the relative IOR of the side the path goes into when refracting (IOR when entering, 1/IOR when
leaving). Reflection and refraction are chosen by the Fresnel term, so both sample weights are
G2/G1 (a delta below alpha^2 = 5e-7). IOR 1 passes straight through. ``refract_only`` (the
Refraction BSDF) has no Fresnel term, as in Cycles: it refracts all it receives.

``f0_tint`` (the Principled BSDF's Specular Tint) colours the Fresnel term as Cycles' generalised
Schlick form does, F = mix(F0 tint, 1, s), s the real term's position between F0 and 1; under a thin
film (``film``, closure/thin_film.py; its IOR relative to the side the path arrives from) F is the
film's colour scaled towards that tint. A coloured F weighs reflection by F and refraction by 1 - F,
the choice between them taking the mean over channels. At IOR 1 a filmed surface still reflects the
film's colour and passes the rest straight through (a soap bubble).

``beckmann`` makes the microfacets Beckmann's (the Glass and Refraction BSDFs' option, single
scatter as in Cycles): its D and Smith Lambda (microfacet.py), normals sampled from D cos.

With ``multiscatter`` (Cycles' multiscatter GGX glass; not for refract-only) both parts are scaled
by 1 + F_ms (1 - E) / E, E the glass's single-scatter albedo seen from wo and F_ms the Fresnel of
the extra bounces from the colour ``ms_color`` (Cycles' Fss: the glass colour, the transmission
tint for the Principled BSDF); white glass then scatters all it receives. Scalar kernels."""
import math

from ..jit import njit
from ..math import dot3, mul3, scale3
from .dielectric import specular_fresnel
from .microfacet import (
    DELTA_ALPHA2,
    beckmann_d,
    beckmann_lambda,
    fresnel_dielectric,
    ggx_d,
    ggx_lambda,
    glass_albedo,
    multiscatter_fresnel,
    reflect,
    refract,
    sample_beckmann_normal,
    sample_visible_normal,
)
from .thin_film import has_film

_PASSTHROUGH = 1e-4         # |eta - 1| at or below which the surface is invisible


@njit
def _energy(refract_only, multiscatter, ms_color, glass_e, glass_e_avg, wo, r, eta):
    """The multiscatter factor per channel; 1 when off."""
    if not (multiscatter > 0.5 and refract_only < 0.5):
        return (1.0, 1.0, 1.0)
    e, e_avg = glass_albedo(glass_e, glass_e_avg, wo[2], r, eta)
    e = max(e, 1e-3)
    f_ss = (min(max(ms_color[0], 0.0), 1.0), min(max(ms_color[1], 0.0), 1.0), min(max(ms_color[2], 0.0), 1.0))
    f_ms = multiscatter_fresnel(f_ss, e_avg)
    k = (1.0 - e) / e
    return (1.0 + f_ms[0] * k, 1.0 + f_ms[1] * k, 1.0 + f_ms[2] * k)


@njit(inline="always")
def _tint(weight, tint_reflection, refracted):
    return weight if (refracted or tint_reflection >= 0.5) else (1.0, 1.0, 1.0)


@njit(inline="always")
def _coloured(f0_tint, film):
    return has_film(film) or not (f0_tint[0] == 1.0 and f0_tint[1] == 1.0 and f0_tint[2] == 1.0)


@njit
def _fresnel(cos, eta, f0_tint, film, tf):
    """The Fresnel term per channel and the probability of reflecting (its mean): coloured, the
    specular layer's (dielectric.py), whose tinted, filmed form is Cycles' generalised Schlick."""
    if not _coloured(f0_tint, film):
        f = fresnel_dielectric(min(max(cos, 0.0), 1.0), eta)
        return (f, f, f), f
    f3 = specular_fresnel(eta, f0_tint, cos, film, tf)
    return f3, (f3[0] + f3[1] + f3[2]) / 3.0


@njit(inline="always")
def _microfacets(a, beckmann, wo, wi, h):
    """D(h), Lambda(wo), Lambda(wi) and the density of the sampler's normal h: GGX's visible normals,
    Beckmann's D cos."""
    if beckmann:
        d = beckmann_d(h, a, a)
        return d, beckmann_lambda(wo, a, a), beckmann_lambda(wi, a, a), d * h[2]
    a2 = a * a
    d = ggx_d(h[2], max(a2, 1e-300))
    lo = ggx_lambda(wo[2], a2)
    return d, lo, ggx_lambda(wi[2], a2), max(dot3(wo, h), 0.0) * d / ((1.0 + lo) * max(wo[2], 1e-12))


@njit
def _glass_parts(roughness, eta, refract_only, beckmann, f0_tint, film, tf, wo, wi):
    """The BSDF (untinted, uncompensated) f_r |cos theta_i| per channel and the pdf at (wo, wi)."""
    r = min(max(roughness, 0.0), 1.0)
    a2 = (r * r) ** 2
    eta = max(eta, 1e-6)
    refr = wi[2] < 0.0
    if refr:
        x, y, z = -(wo[0] + eta * wi[0]), -(wo[1] + eta * wi[1]), -(wo[2] + eta * wi[2])
    else:
        x, y, z = wo[0] + wi[0], wo[1] + wi[1], wo[2] + wi[2]
    n = max(math.sqrt(x * x + y * y + z * z), 1e-300)
    if z < 0.0:
        n = -n
    h = (x / n, y / n, z / n)
    i_h, o_h = dot3(wo, h), dot3(wi, h)
    ok = (a2 > DELTA_ALPHA2 and i_h > 0.0 and ((o_h < 0.0) if refr else (o_h > 0.0))
          and (abs(eta - 1.0) > _PASSTHROUGH or (has_film(film) and not refr)))
    if not ok:
        return (0.0, 0.0, 0.0), 0.0
    f, p_f = _fresnel(i_h, eta, f0_tint, film, tf)
    d, lo, li, dn = _microfacets(r * r, beckmann > 0.5, wo, wi, h)
    g2 = 1.0 / (1.0 + lo + li)
    cos_o = max(wo[2], 1e-12)
    p_reflect = 0.0 if refract_only > 0.5 else p_f
    if refr:
        denom = max((i_h + eta * o_h) ** 2, 1e-300)
        common = d * g2 * eta * eta * abs(i_h * o_h) / (cos_o * denom)
        val = (common, common, common) if refract_only > 0.5 else \
            ((1.0 - f[0]) * common, (1.0 - f[1]) * common, (1.0 - f[2]) * common)
        pdf = dn * eta * eta * abs(o_h) / denom * (1.0 - p_reflect)
    else:
        val = (0.0, 0.0, 0.0) if refract_only > 0.5 else scale3(f, d * g2 / (4.0 * cos_o))
        pdf = dn / max(4.0 * abs(i_h), 1e-300) * p_reflect
    return val, pdf


@njit
def glass_eval(weight, roughness, eta, refract_only, tint_reflection, multiscatter, ms_color, beckmann, f0_tint,
               film, glass_e, glass_e_avg, tf, wo, wi):
    """(f_r |cos theta_i|, pdf); ``beckmann`` > 0.5 for Beckmann microfacets (single scatter)."""
    val, pdf = _glass_parts(roughness, eta, refract_only, beckmann, f0_tint, film, tf, wo, wi)
    if val[0] == 0.0 and val[1] == 0.0 and val[2] == 0.0:
        return val, pdf
    r = min(max(roughness, 0.0), 1.0)
    energy = _energy(refract_only, multiscatter, ms_color, glass_e, glass_e_avg, wo, r, max(eta, 1e-6))
    return mul3(mul3(_tint(weight, tint_reflection, wi[2] < 0.0), energy), val), pdf


@njit
def glass_sample(weight, roughness, eta, refract_only, tint_reflection, multiscatter, ms_color, beckmann, f0_tint,
                 film, glass_e, glass_e_avg, tf, wo, u0, u1, u3):
    """(wi, f cos / pdf, pdf, delta); u3 chooses reflection or refraction. pdf 0 for a direction on
    the wrong side (refract-only under total internal reflection loses the path, as Cycles'
    Refraction BSDF does)."""
    r = min(max(roughness, 0.0), 1.0)
    a = r * r
    a2 = a * a
    eta = max(eta, 1e-6)
    passthrough = abs(eta - 1.0) <= _PASSTHROUGH
    invisible = passthrough and not has_film(film)
    delta = a2 <= DELTA_ALPHA2 or invisible
    if delta:
        h = (0.0, 0.0, 1.0)
    elif beckmann > 0.5:
        h = sample_beckmann_normal(a, a, u0, u1)
        if not dot3(wo, h) > 0.0:                   # a normal wo cannot see
            return wo, (0.0, 0.0, 0.0), 0.0, False
    else:
        h = sample_visible_normal(wo, max(a, 1e-6), max(a, 1e-6), u0, u1)
    f, p_f = _fresnel(dot3(wo, h), eta, f0_tint, film, tf)
    p_reflect = 0.0 if (refract_only > 0.5 or invisible) else p_f
    do_refract = u3 >= p_reflect
    wt, ok_t = refract(wo, h, eta)
    wi = wt if do_refract else reflect(wo, h)
    if passthrough and do_refract:
        wi = (-wo[0], -wo[1], -wo[2])
        delta = True
    valid = (ok_t and wi[2] < 0.0) if do_refract else wi[2] > 0.0
    if not valid:
        return wi, (0.0, 0.0, 0.0), 0.0, delta
    if delta:
        g = 1.0
        pdf = (1.0 - p_reflect) if do_refract else p_reflect
        energy = (1.0, 1.0, 1.0)       # nothing is missing from a smooth surface
    else:
        d, lo, li, dn = _microfacets(a, beckmann > 0.5, wo, wi, h)
        # f cos over the pdf, but for the Fresnel share: D G2 (wo.h) / (cos theta_o density(h)).
        g = d * dot3(wo, h) / ((1.0 + lo + li) * max(wo[2], 1e-12) * dn) if dn > 0.0 else 0.0
        pdf = _glass_parts(roughness, eta, refract_only, beckmann, f0_tint, film, tf, wo, wi)[1]
        energy = _energy(refract_only, multiscatter, ms_color, glass_e, glass_e_avg, wo, r, eta)
    w = scale3(mul3(_tint(weight, tint_reflection, do_refract), energy), g)
    if _coloured(f0_tint, film) and p_reflect > 0.0:          # each channel's Fresnel over the choice's mean
        share = scale3((1.0 - f[0], 1.0 - f[1], 1.0 - f[2]), 1.0 / (1.0 - p_reflect)) if do_refract else \
            scale3(f, 1.0 / p_reflect)
        w = mul3(w, share)
    return wi, w, pdf, delta
