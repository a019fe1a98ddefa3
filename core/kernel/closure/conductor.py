"""GGX conductor: Schlick's Fresnel from f0 with the F82 tint (Hoffman 2019, as the Principled
metal and the Metallic BSDF use), F(mu) = Schlick(mu) - a mu (1 - mu)^6 with a set so that
F(1/7) = f82 Schlick(1/7); with ``schlick`` off the Fresnel term is the constant f0 (Blender's
Glossy BSDF colour). A thin film (``film``, closure/thin_film.py) replaces the Fresnel term by its
interference colour; the multiscatter compensation keeps the bare metal's average, as Cycles'.
Multiscatter-compensated as microfacet.ggx_energy; scalar kernels."""
from ..jit import njit
from ..math import dot3, mul3, scale3
from .microfacet import anisotropic_alphas, f82_b, f82_fresnel, ggx_energy, ggx_reflection, ggx_reflection_sample
from .thin_film import film_over_metal, has_film


@njit
def conductor_fresnel(f0, f82, schlick, cos, film, tf):
    if not schlick > 0.5:
        return f0
    c = min(max(cos, 0.0), 1.0)
    if has_film(film):
        return film_over_metal(tf, film, f0, f82, c)
    return (f82_fresnel(f0[0], f82[0], c), f82_fresnel(f0[1], f82[1], c), f82_fresnel(f0[2], f82[2], c))


@njit(inline="always")
def _average1(f0, f82):
    # 2 int mu F dmu: Schlick gives f0 + (1 - f0) / 21, the tint term a / 126.
    return f0 + (1.0 - f0) / 21.0 - f82_b(f0, f82) / 126.0


@njit
def conductor_fresnel_average(f0, f82, schlick):
    if not schlick > 0.5:
        return f0
    return (_average1(f0[0], f82[0]), _average1(f0[1], f82[1]), _average1(f0[2], f82[2]))


@njit
def _energy(e_table, e_avg_table, wo, r, f0, f82, schlick, multiscatter):
    return ggx_energy(e_table, e_avg_table, wo[2], r, conductor_fresnel_average(f0, f82, schlick), multiscatter)


@njit
def conductor_eval(weight, roughness, aspect, f0, f82, schlick, multiscatter, beckmann, film, e_table, e_avg_table, tf,
                   wo, wi):
    """(f_r |cos theta_i|, pdf); ``aspect`` stretches alpha along the tangent (microfacet.anisotropic_alphas),
    ``beckmann`` > 0.5 makes it a Beckmann lobe."""
    ax, ay, r = anisotropic_alphas(roughness, aspect)
    h, val, pdf = ggx_reflection(wo, wi, ax, ay, beckmann > 0.5)
    if val == 0.0:
        return (0.0, 0.0, 0.0), pdf
    f = mul3(conductor_fresnel(f0, f82, schlick, dot3(wo, h), film, tf),
             _energy(e_table, e_avg_table, wo, r, f0, f82, schlick, multiscatter))
    return scale3(mul3(weight, f), val), pdf


@njit
def conductor_sample(weight, roughness, aspect, f0, f82, schlick, multiscatter, beckmann, film, e_table, e_avg_table,
                     tf, wo, u0, u1):
    """(wi, f cos / pdf, pdf, delta); pdf 0 for a reflection below the horizon."""
    ax, ay, r = anisotropic_alphas(roughness, aspect)
    h, wi, g, delta = ggx_reflection_sample(wo, ax, ay, u0, u1, beckmann > 0.5)
    f = mul3(conductor_fresnel(f0, f82, schlick, dot3(wo, h), film, tf),
             _energy(e_table, e_avg_table, wo, r, f0, f82, schlick, multiscatter))
    pdf = 1.0 if delta else ggx_reflection(wo, wi, ax, ay, beckmann > 0.5)[2]
    return wi, scale3(mul3(weight, f), g), pdf, delta


@njit
def conductor_albedo_hint(weight, f0, f82, schlick, film, tf, wo):
    return mul3(weight, conductor_fresnel(f0, f82, schlick, wo[2], film, tf))
