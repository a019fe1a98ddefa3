"""Thin-film interference (Belcour and Barla 2017, "A Practical Extension to Microfacet Theory for
the Modeling of Varying Iridescence"), as Cycles' Principled and Metallic BSDFs apply it: a film of
``thickness`` nm and IOR ``film_ior`` between the air and the surface. Light reflected inside the
film interferes; the reflectance at one wavelength is the Airy sum over the waves' round trips, and
the colour is that integrated against the colour-matching functions. Integrated in Fourier space,
the sum becomes a series over round-trip path differences m (eq. 10),

    R = R12 + T121^2 R23 / (1 - R12 R23) + sum_m 2 C_m Re(e^{i m phi} S(m OPD)),
    C_m = (T121^2 R23 / (1 - R12 R23) - T121) (R12 R23)^(m / 2),

S the table's matching-function transform at optical path difference m OPD, OPD = 2 n_f d cos theta_2,
phi the phase the two interfaces add. Cut after m = 3, as Cycles. The polarisations are summed
apart and averaged. Under 1 nm the film's IOR fades to the air's (the wave picture no longer holds);
at or under ``CUTOFF`` there is no film.

The film lies over a dielectric of relative IOR eta (real Fresnel, phase 0 or pi) or over a metal
given as F0 and its F82 tint (Cycles reads n and k from them by Gulbrandsen's mapping, takes the
phases from n and k and the reflectance at the film's base from the F82 model). ``table``:
materials/thin_film.colour_table(). Scalar kernels, one colour channel at a time."""
import math

from ..jit import njit
from .microfacet import F82_MU, f0_from_ior, f82_fresnel

CUTOFF = 0.1                 # nm
NO_FILM = (0.0, 1.0)         # (thickness, IOR)
_OPD_RANGE = 60000.0 / (2.0 * math.pi)      # the table's path differences, nm


@njit(inline="always")
def has_film(film):
    return film[0] > CUTOFF


@njit(inline="always")
def _sensitivity(table, ch, opd):
    """The channel's matching-function transform at path difference opd (re, im), linear in opd."""
    n = table.shape[1]
    x = min(max(opd / _OPD_RANGE, 0.0), 1.0) * (n - 1)
    i = min(int(x), n - 2)
    f = x - i
    return ((1.0 - f) * table[ch, i] + f * table[ch, i + 1],
            (1.0 - f) * table[ch + 3, i] + f * table[ch + 3, i + 1])


@njit(inline="always")
def _airy(table, ch, r12, r23, opd, ph_re, ph_im):
    """Eq. 10 for one polarisation: reflectances r12 and r23, phase e^{i phi} = (ph_re, ph_im)."""
    t121 = 1.0 - r12
    r123 = r12 * r23
    rs = t121 * t121 * r23 / (1.0 - r123)
    out = r12 + rs
    cm = rs - t121
    amp = math.sqrt(r123)
    a_re, a_im = ph_re, ph_im
    for m in range(1, 4):
        cm *= amp
        s_re, s_im = _sensitivity(table, ch, m * opd)
        out += 2.0 * cm * (a_re * s_re + a_im * s_im)
        a_re, a_im = a_re * ph_re - a_im * ph_im, a_re * ph_im + a_im * ph_re
    return out


@njit(inline="always")
def _polarized(cos_i, eta):
    """Dielectric Fresnel from a side of IOR 1 into relative IOR eta, cos_i > 0: (Rs, Rp, cos_t,
    the signs of the s and p amplitudes), cos_t < 0 under total internal reflection."""
    c2 = eta * eta - (1.0 - cos_i * cos_i)
    if c2 <= 0.0:
        return 1.0, 1.0, -1.0, 1.0, 1.0
    cos_t = math.sqrt(c2) / eta
    a_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    a_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return a_s * a_s, a_p * a_p, cos_t, 1.0 if a_s >= 0.0 else -1.0, 1.0 if a_p >= 0.0 else -1.0


@njit(inline="always")
def _unit(re, im):
    mag = math.sqrt(re * re + im * im)
    return (1.0, 0.0) if mag == 0.0 else (re / mag, im / mag)


@njit(inline="always")
def _conductor_base(cos, eta1, n, k, g):
    """Reflectance (both polarisations: the F82 model's) and the s and p phasors at a metal of
    complex IOR n + ik under a medium of IOR eta1 (Born and Wolf 14.4.1, n + ik convention)."""
    t1 = n * n - k * k - eta1 * eta1 * (1.0 - cos * cos)
    t2 = math.sqrt(t1 * t1 + (2.0 * n * k) ** 2)
    u2, v2 = max(0.5 * (t2 + t1), 0.0), max(0.5 * (t2 - t1), 0.0)
    u, v = math.sqrt(u2), math.sqrt(v2)
    nr, kr2 = n / eta1, (k / eta1) ** 2
    f0 = ((nr - 1.0) ** 2 + kr2) / ((nr + 1.0) ** 2 + kr2)
    r = f82_fresnel(f0, g / (f0 + (1.0 - f0) * (1.0 - F82_MU) ** 5), cos)     # the tint that keeps F(1/7) = g
    ps = _unit(-u2 - v2 + (eta1 * cos) ** 2, -2.0 * eta1 * cos * v)
    pp = _unit(((n * n + k * k) * cos) ** 2 - eta1 * eta1 * (u2 + v2),
               2.0 * eta1 * cos * (2.0 * n * k * u - (n * n - k * k) * v))
    return r, ps, pp


@njit
def iridescence(table, ch, film, cos_1, eta, k, g, conductor):
    """Channel ch's reflectance of the film over the base (relative IOR eta, or with ``conductor``
    a metal of IOR eta + ik whose F82 reflectance is g), light arriving at cos_1 > 0."""
    thickness, film_ior = film
    if thickness < 1.0:
        t = min(max(thickness, 0.0), 1.0)
        film_ior = 1.0 + (film_ior - 1.0) * t * t * (3.0 - 2.0 * t)
    r12s, r12p, cos_2, sign_s, sign_p = _polarized(cos_1, film_ior)
    if cos_2 < 0.0:
        return 1.0
    if conductor:
        r23, (s_re, s_im), (p_re, p_im) = _conductor_base(cos_2, film_ior, eta, k, g)
        r23s = r23p = r23
    else:
        r23s, r23p, cos_3, s_re, p_re = _polarized(cos_2, eta / film_ior)
        if cos_3 < 0.0:
            return 1.0
        s_im = p_im = 0.0
    opd = 2.0 * film_ior * thickness * cos_2
    rs = _airy(table, ch, r12s, r23s, opd, -sign_s * s_re, -sign_s * s_im)
    rp = _airy(table, ch, r12p, r23p, opd, -sign_p * p_re, -sign_p * p_im)
    return min(max(0.5 * (rs + rp), 0.0), 1.0)


@njit(inline="always")
def _over_metal(table, ch, film, f0, f82, cos):
    r = min(f0, 0.999)
    g = f82_fresnel(f0, f82, F82_MU)
    sr = math.sqrt(max(r, 0.0))
    n = (1.0 + sr) / (1.0 - sr) * (1.0 - g) + (1.0 - r) / (1.0 + r) * g
    k = math.sqrt(max((r * (n + 1.0) ** 2 - (n - 1.0) ** 2) / (1.0 - r), 0.0))
    return iridescence(table, ch, film, cos, n, k, g, True)


@njit
def film_over_metal(table, film, f0, f82, cos):
    """The film over a metal of F82-tint Fresnel (conductor.py: f0 and the tint f82), per channel:
    n and k estimated from F0 and the model's reflectance g at cos theta = 1/7 (Gulbrandsen 2014)."""
    return (_over_metal(table, 0, film, f0[0], f82[0], cos), _over_metal(table, 1, film, f0[1], f82[1], cos),
            _over_metal(table, 2, film, f0[2], f82[2], cos))


@njit(inline="always")
def _towards_tint(f, f0, f0_tinted):
    s = min(max((f - 1.0) / (f0 - 1.0), 0.0), 1.0)
    return f * (1.0 + (min(max(f0_tinted, 0.0), 1.0) / f0 - 1.0) * s)


@njit
def film_over_dielectric(table, film, eta, f0_tinted, cos):
    """The film over a dielectric of relative IOR eta, per channel, scaled towards the tinted F0
    as Cycles scales it: by f0_tinted / F0(eta), the more the nearer the film's reflectance is to
    F0(eta) (the tint is artistic control; the film's reflectance may lie below F0)."""
    f = (iridescence(table, 0, film, cos, eta, 0.0, 0.0, False), iridescence(table, 1, film, cos, eta, 0.0, 0.0, False),
         iridescence(table, 2, film, cos, eta, 0.0, 0.0, False))
    f0 = f0_from_ior(eta)
    if not f0 > 1e-5 or (f[0] == 1.0 and f[1] == 1.0 and f[2] == 1.0):
        return f
    return (_towards_tint(f[0], f0, f0_tinted[0]), _towards_tint(f[1], f0, f0_tinted[1]),
            _towards_tint(f[2], f0, f0_tinted[2]))
