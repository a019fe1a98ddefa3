"""The dielectric specular layer (the Principled BSDF's): GGX reflection off a relative IOR eta in
Cycles' form, F = mix(F0 tint, 1, s), s the position of the real Fresnel term between F0 and 1, so
the tint colours normal incidence and fades to white at grazing angles. Multiscatter-compensated
as microfacet.ggx_energy. ``specular_layer_albedo`` is what the diffuse below loses. A thin film
(``film``; closure/thin_film.py, its table ``tf``; None for none: the coat's) replaces the Fresnel
term by its interference colour scaled towards the tint; the multiscatter compensation keeps the bare
layer's average and the layer's albedo is the film's reflectance from mu, as in Cycles. Scalar kernels."""
from ..jit import njit
from ..math import dot3, mul3, scale3
from .microfacet import (
    anisotropic_alphas,
    f0_from_ior,
    fresnel_dielectric,
    fresnel_dielectric_average_fit,
    ggx_albedo,
    ggx_albedo_average,
    ggx_energy,
    ggx_reflection,
    ggx_reflection_sample,
    multiscatter_fresnel,
)
from .thin_film import film_over_dielectric, has_film


@njit(inline="always")
def _towards_white(f0, s):
    f0 = min(max(f0, 0.0), 1.0)             # Cycles saturates the tinted F0
    return f0 + (1.0 - f0) * s


@njit(inline="always")
def _mix(eta, tint, s):
    f0 = f0_from_ior(eta)
    return (_towards_white(f0 * tint[0], s), _towards_white(f0 * tint[1], s), _towards_white(f0 * tint[2], s))


@njit(inline="always")
def _blend(eta, f):
    f0 = f0_from_ior(eta)
    return min(max((f - f0) / (1.0 - f0), 0.0), 1.0)


@njit
def specular_fresnel(eta, tint, cos, film, tf):
    c = min(max(cos, 0.0), 1.0)
    if tf is not None and has_film(film):
        return film_over_dielectric(tf, film, eta, scale3(tint, f0_from_ior(eta)), c)
    return _mix(eta, tint, _blend(eta, fresnel_dielectric(c, eta)))


@njit
def specular_fresnel_average(eta, tint):
    return _mix(eta, tint, _blend(eta, fresnel_dielectric_average_fit(eta)))


@njit
def specular_eval(weight, roughness, aspect, eta, tint, multiscatter, film, e_table, e_avg_table, tf, wo, wi):
    """(f_r |cos theta_i|, pdf); ``aspect`` stretches alpha along the tangent (microfacet.anisotropic_alphas)."""
    ax, ay, r = anisotropic_alphas(roughness, aspect)
    h, val, pdf = ggx_reflection(wo, wi, ax, ay)
    if val == 0.0:
        return (0.0, 0.0, 0.0), pdf
    f = mul3(specular_fresnel(eta, tint, dot3(wo, h), film, tf),
             ggx_energy(e_table, e_avg_table, wo[2], r, specular_fresnel_average(eta, tint), multiscatter))
    return scale3(mul3(weight, f), val), pdf


@njit
def specular_sample(weight, roughness, aspect, eta, tint, multiscatter, film, e_table, e_avg_table, tf, wo, u0, u1):
    """(wi, f cos / pdf, pdf, delta); pdf 0 for a reflection below the horizon."""
    ax, ay, r = anisotropic_alphas(roughness, aspect)
    h, wi, g, delta = ggx_reflection_sample(wo, ax, ay, u0, u1)
    f = mul3(specular_fresnel(eta, tint, dot3(wo, h), film, tf),
             ggx_energy(e_table, e_avg_table, wo[2], r, specular_fresnel_average(eta, tint), multiscatter))
    pdf = 1.0 if delta else ggx_reflection(wo, wi, ax, ay)[2]
    return wi, scale3(mul3(weight, f), g), pdf, delta


@njit
def specular_albedo_hint(weight, eta, tint, film, tf, wo):
    return mul3(weight, specular_fresnel(eta, tint, wo[2], film, tf))


@njit
def specular_layer_albedo(roughness, eta, tint, multiscatter, film, e_table, e_avg_table, tf, mu, s):
    """Cycles' estimate of the layer's albedo seen from mu (``roughness`` its equivalent one,
    microfacet.anisotropic_alphas), the amount the base below loses (grey: the largest channel):
    mix(F0 tint, 1, s), s the layer's Fresnel blend at mu (under a film, the film's reflectance at
    mu, the smooth surface's), times the energy the weight carries,
    E + F_ms (1 - E) with multiscatter (eval then divides by E), 1 without. It depends on the
    outgoing direction only: layering is not reciprocal (in Cycles too)."""
    r = min(max(roughness, 0.0), 1.0)
    f = specular_fresnel(eta, tint, mu, film, tf) if has_film(film) else _mix(eta, tint, s)
    if multiscatter > 0.5:
        e = ggx_albedo(e_table, mu, r)
        f_ms = multiscatter_fresnel(specular_fresnel_average(eta, tint), ggx_albedo_average(e_avg_table, r))
        f = mul3(f, (e + f_ms[0] * (1.0 - e), e + f_ms[1] * (1.0 - e), e + f_ms[2] * (1.0 - e)))
    return min(max(max(f[0], max(f[1], f[2])), 0.0), 1.0)
