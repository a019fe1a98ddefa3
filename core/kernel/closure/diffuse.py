"""Diffuse reflection: Lambertian, f_r = rho / pi, or above a roughness of 1e-5 the Oren-Nayar model
Cycles uses: Fujii's improved Oren-Nayar, f_r = rho (a + b t), with OpenPBR's energy-preserving
multiple-scattering term (1 - E(mu_o)) (1 - E(mu_i)) rho_ms / (pi (1 - E_avg)), rho_ms =
rho^2 E_avg / (1 - rho (1 - E_avg)). (Matched to Cycles 5.3's renders: its multiple scattering goes
as rho^2; a rho^3 form, one colour factor too many, left a rough sphere 2-4% darker.) Cosine-sampled
either way; scalar kernels on the cosines to the diffuse normal (nl to the light, nv to the viewer)
and between the directions (lv)."""
import math

from ..jit import njit
from ..math import INV_PI, PI, scale3
from ..sample.warp import cosine_hemisphere

_ROUGH = 1e-5
_G0 = 0.5 * math.pi - 2.0 / 3.0


@njit(inline="always")
def _g(cos):
    """The Oren-Nayar directional-albedo term G(theta); its Taylor form near the horizon."""
    if cos < 1e-6:
        return _G0 - cos
    sin = math.sqrt(max(1.0 - cos * cos, 0.0))
    theta = math.acos(min(cos, 1.0))
    return sin * (theta - 2.0 / 3.0 - sin * cos) + 2.0 / 3.0 * (sin / cos) * (1.0 - sin * sin * sin)


@njit
def diffuse_eval(weight, roughness, color, nl, nv, lv):
    """(f_r |cos theta_i|, pdf)."""
    if not nl > 0.0:
        return (0.0, 0.0, 0.0), 0.0
    pdf = nl * INV_PI
    sigma = min(max(roughness, 0.0), 1.0)
    if sigma < _ROUGH:
        return scale3(weight, pdf), pdf
    a = 1.0 / (PI + sigma * _G0)
    b = sigma * a
    nv = max(nv, 0.0)
    t = lv - nl * nv
    if t > 0.0:
        t /= max(nl, nv) + 1e-38
    single = a + b * t
    e_l, e_v = a * PI + b * _g(nl), a * PI + b * _g(nv)
    e_avg = a * PI + ((2.0 * PI - 5.6) / 3.0) * b
    ms = (1.0 - e_v) * (1.0 - e_l) * e_avg / (1.0 - e_avg) * INV_PI
    return (weight[0] * nl * (single + ms * _albedo_ms(color[0], e_avg)),
            weight[1] * nl * (single + ms * _albedo_ms(color[1], e_avg)),
            weight[2] * nl * (single + ms * _albedo_ms(color[2], e_avg))), pdf


@njit(inline="always")
def _albedo_ms(c, e_avg):
    """rho_ms / (rho E_avg): the closure weight supplies the other factor of rho."""
    c = min(max(c, 0.0), 1.0)
    return c / (1.0 - c * (1.0 - e_avg))


@njit(inline="always")
def diffuse_sample(weight, u0, u1):
    """(wi, f cos / pdf, pdf, delta) of a Lambertian, wi local to the diffuse normal; pdf 0 (a failed
    sample) on the horizon. Oren-Nayar's weight is its eval over this pdf (the caller's)."""
    wi = cosine_hemisphere(u0, u1)
    return wi, weight, wi[2] * INV_PI, False


@njit(inline="always")
def is_rough(roughness):
    return min(max(roughness, 0.0), 1.0) >= _ROUGH
