"""The Principled BSDF's coat, in Cycles' form: a clear GGX reflection off a dielectric of IOR eta
(the real Fresnel term, untinted) lying over every other lobe.

What lies below is seen through it by a factor of the outgoing direction alone (layering is not
reciprocal, in Cycles too): the part the coat does not cover (1 - amount), plus the covered part
dimmed by the coat's albedo as Cycles estimates it, E = F0 + (1 - F0) s(mu) (s the coat's Fresnel
blend at mu: materials/microfacet.fresnel_blend, the specular layer's table), and tinted by Beer's
law along the outgoing direction refracted into the coat: tint is the colour at normal incidence
through a coat of unit thickness, so the path 1 / cos theta_t gives tint^(1 / cos theta_t).
(Measured against Cycles 5.3's Diffuse Color pass: tests/blender/test_layering_vs_cycles.py.)

The coat itself is multiscatter-compensated (multiscatter 1) with the real Fresnel's hemispherical
average, as Cycles' coat is. Scalar kernels."""
import math

from ..jit import njit
from .dielectric import specular_eval, specular_sample
from .microfacet import f0_from_ior
from .thin_film import NO_FILM

WHITE = (1.0, 1.0, 1.0)


@njit
def coat_eval(weight, roughness, eta, multiscatter, e_table, e_avg_table, wo, wi):
    """(f_r |cos theta_i|, pdf)."""
    return specular_eval(weight, roughness, 1.0, eta, WHITE, multiscatter, NO_FILM, e_table, e_avg_table, None, wo, wi)


@njit
def coat_sample(weight, roughness, eta, multiscatter, e_table, e_avg_table, wo, u0, u1):
    """(wi, f cos / pdf, pdf, delta)."""
    return specular_sample(weight, roughness, 1.0, eta, WHITE, multiscatter, NO_FILM, e_table, e_avg_table, None, wo,
                           u0, u1)


@njit
def coat_albedo(eta, s):
    """Cycles' estimate of the coat's reflectance from a direction whose Fresnel blend is s."""
    f0 = f0_from_ior(eta)
    return f0 + (1.0 - f0) * s


@njit
def coat_below(amount, eta, tint, mu, s):
    """The colour factor on everything under the coat, seen from mu (s: the coat's blend there): the
    uncovered part, plus the covered part through the coat, (1 - amount) + amount (1 - E) T."""
    through = 1.0 - coat_albedo(eta, s)
    if tint[0] == 1.0 and tint[1] == 1.0 and tint[2] == 1.0:
        k = min(max(1.0 - amount + amount * through, 0.0), 1.0)
        return (k, k, k)
    cos_t = math.sqrt(max(1.0 - (1.0 - mu * mu) / (eta * eta), 1e-12))
    depth = 1.0 / cos_t
    return (max(1.0 - amount + amount * through * max(tint[0], 0.0) ** depth, 0.0),
            max(1.0 - amount + amount * through * max(tint[1], 0.0) ** depth, 0.0),
            max(1.0 - amount + amount * through * max(tint[2], 0.0) ** depth, 0.0))
