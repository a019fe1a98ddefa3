"""GGX microfacet pieces, scalar kernels: D, height-correlated Smith, visible-normal sampling
(Heitz 2018), reflection and refraction about a microfacet, the dielectric Fresnel term, and
lookups into the single-scatter albedo tables that the multiscatter compensation reads. A
reflection lobe may be Beckmann instead (the Glossy and Metallic BSDFs' distribution): its D, Smith's
Lambda by Walter et al.'s rational fit (as Cycles), single scatter, its normals sampled from D cos
(Gaussian slopes) rather than the visible ones.

Local frame, normal +z, the tangent +x; alpha = roughness^2 as in Blender. A reflection lobe may be
anisotropic, alpha_x along the tangent and alpha_y across it (each clipped to 1, as Cycles clips
them); it then reads the albedo tables at Cycles' equivalent roughness (alpha_x alpha_y)^(1/4).
Below alpha_x alpha_y = 5e-7 a lobe is a mirror (a delta). Multiple scattering is compensated as Cycles does: a lobe is
scaled by 1 + F_ms (1 - E(mu_o)) / E(mu_o), E the single-scatter albedo for F = 1 and, after
Kulla & Conty 2017, F_ms = F_avg E_avg / (1 - F_avg (1 - E_avg)) the Fresnel of the extra bounces.
"""
import math

from ..jit import njit
from ..math import PI, TWO_PI, cross3, dot3

DELTA_ALPHA2 = 5e-7


@njit(inline="always")
def ggx_d(hz, a2):
    c2 = hz * hz
    t = c2 * (a2 - 1.0) + 1.0
    return a2 / max(PI * t * t, 1e-300)


@njit(inline="always")
def ggx_d_anisotropic(h, ax, ay):
    x, y = h[0] / ax, h[1] / ay
    t = x * x + y * y + h[2] * h[2]
    return 1.0 / max(PI * ax * ay * t * t, 1e-300)


@njit(inline="always")
def ggx_lambda(z, a2):
    z2 = min(max(z * z, 1e-12), 1.0)
    return 0.5 * (math.sqrt(1.0 + a2 * (1.0 - z2) / z2) - 1.0)


@njit(inline="always")
def ggx_lambda_anisotropic(w, ax, ay):
    """Lambda along w: the isotropic one with alpha^2 projected onto w's azimuth."""
    s2 = w[0] * w[0] + w[1] * w[1]
    a2 = (ax * ax * w[0] * w[0] + ay * ay * w[1] * w[1]) / s2 if s2 > 0.0 else ax * ay
    return ggx_lambda(w[2], a2)


@njit(inline="always")
def beckmann_d(h, ax, ay):
    z2 = h[2] * h[2]
    if not z2 > 0.0:
        return 0.0
    e = (h[0] * h[0] / (ax * ax) + h[1] * h[1] / (ay * ay)) / z2
    return math.exp(-e) / (PI * ax * ay * z2 * z2)


@njit(inline="always")
def beckmann_lambda(w, ax, ay):
    z2 = w[2] * w[2]
    a2t2 = (ax * ax * w[0] * w[0] + ay * ay * w[1] * w[1]) / max(z2, 1e-300)
    if a2t2 < 0.39:
        return 0.0
    a = 1.0 / math.sqrt(a2t2)
    return ((0.396 * a - 1.259) * a + 1.0) / ((2.181 * a + 3.535) * a)


@njit
def sample_beckmann_normal(ax, ay, u0, u1):
    """A normal distributed as D(h) cos theta_h: Beckmann's slopes are Gaussian."""
    r = math.sqrt(-math.log(max(1.0 - u0, 1e-300)))
    phi = TWO_PI * u1
    sx, sy = ax * r * math.cos(phi), ay * r * math.sin(phi)
    n = math.sqrt(sx * sx + sy * sy + 1.0)
    return (-sx / n, -sy / n, 1.0 / n)


@njit
def anisotropic_alphas(roughness, aspect):
    """(alpha_x, alpha_y, the equivalent roughness the albedo tables read) of a lobe of this
    roughness whose alpha is stretched by ``aspect`` along the tangent and shrunk by it across."""
    r = min(max(roughness, 0.0), 1.0)
    a = r * r
    if aspect == 1.0:
        return a, a, r
    ax, ay = min(a * aspect, 1.0), min(a / aspect, 1.0)
    return ax, ay, math.sqrt(math.sqrt(ax * ay))


@njit
def sample_visible_normal(wo, ax, ay, u0, u1):
    """Heitz 2018: a half vector distributed as D_wo(h), for wo.z > 0."""
    vx, vy, vz = ax * wo[0], ay * wo[1], wo[2]
    n = math.sqrt(vx * vx + vy * vy + vz * vz)
    vh = (vx / n, vy / n, vz / n)
    lensq = vh[0] * vh[0] + vh[1] * vh[1]
    if lensq > 0.0:
        inv = 1.0 / math.sqrt(lensq)
        t1 = (-vh[1] * inv, vh[0] * inv, 0.0)
    else:
        t1 = (1.0, 0.0, 0.0)
    t2 = cross3(vh, t1)
    r = math.sqrt(u0)
    phi = TWO_PI * u1
    p1, p2 = r * math.cos(phi), r * math.sin(phi)
    s = 0.5 * (1.0 + vh[2])
    p2 = (1.0 - s) * math.sqrt(max(1.0 - p1 * p1, 0.0)) + s * p2
    pz = math.sqrt(max(1.0 - p1 * p1 - p2 * p2, 0.0))
    nx = p1 * t1[0] + p2 * t2[0] + pz * vh[0]
    ny = p1 * t1[1] + p2 * t2[1] + pz * vh[1]
    nz = p1 * t1[2] + p2 * t2[2] + pz * vh[2]
    hx, hy, hz = ax * nx, ay * ny, max(nz, 1e-9)
    m = math.sqrt(hx * hx + hy * hy + hz * hz)
    return (hx / m, hy / m, hz / m)


@njit(inline="always")
def reflect(wo, h):
    c = 2.0 * dot3(wo, h)
    return (c * h[0] - wo[0], c * h[1] - wo[1], c * h[2] - wo[2])


@njit
def refract(wo, h, eta):
    """wo (pointing away) refracted through microfacet h into a medium of relative IOR eta:
    (wi, valid); invalid under total internal reflection."""
    c = dot3(wo, h)
    inv = 1.0 / eta
    s2 = inv * inv * max(1.0 - c * c, 0.0)
    ct = math.sqrt(max(1.0 - s2, 0.0))
    k = inv * c - ct
    x, y, z = -inv * wo[0] + k * h[0], -inv * wo[1] + k * h[1], -inv * wo[2] + k * h[2]
    n = max(math.sqrt(x * x + y * y + z * z), 1e-300)
    return (x / n, y / n, z / n), s2 < 1.0


@njit(inline="always")
def half_vector(a, b):
    """(a + b) / |a + b|, 0 for opposite directions."""
    x, y, z = a[0] + b[0], a[1] + b[1], a[2] + b[2]
    n = max(math.sqrt(x * x + y * y + z * z), 1e-300)
    return (x / n, y / n, z / n)


@njit(inline="always")
def f0_from_ior(eta):
    return ((eta - 1.0) / (eta + 1.0)) ** 2


F82_MU = 1.0 / 7.0          # cos theta of the F82 model's tint (about 82 degrees)


@njit(inline="always")
def f82_b(f0, tint):
    """b of the F82-tint model (Hoffman 2019), F(mu) = Schlick(mu) - b mu (1 - mu)^6, for
    F(1/7) = tint Schlick(1/7)."""
    s_bar = f0 + (1.0 - f0) * (1.0 - F82_MU) ** 5
    return s_bar * (1.0 - tint) / (F82_MU * (1.0 - F82_MU) ** 6)


@njit(inline="always")
def f82_fresnel(f0, tint, c):
    """One channel of the F82-tint Fresnel term at cos theta c in [0, 1], clipped to [0, 1]."""
    s = f0 + (1.0 - f0) * (1.0 - c) ** 5
    return min(max(s - f82_b(f0, tint) * c * (1.0 - c) ** 6, 0.0), 1.0)


@njit
def fresnel_dielectric(cos_i, eta):
    """Unpolarised Fresnel reflectance for relative IOR eta, light arriving at cos_i > 0."""
    s2 = max(1.0 - cos_i * cos_i, 0.0) / (eta * eta)
    if s2 >= 1.0:
        return 1.0
    cos_t = math.sqrt(max(1.0 - s2, 0.0))
    rs = (cos_i - eta * cos_t) / max(cos_i + eta * cos_t, 1e-30)
    rp = (eta * cos_i - cos_t) / max(eta * cos_i + cos_t, 1e-30)
    return min(0.5 * (rs * rs + rp * rp), 1.0)


@njit(inline="always")
def fresnel_dielectric_average_fit(eta):
    """2 int F(mu) mu dmu for eta >= 1, the numerical fit of Kulla & Conty 2017 that Cycles uses."""
    return (eta - 1.0) / (4.08567 + 1.00071 * eta)


@njit
def ggx_reflection(wo, wi, ax, ay, beckmann=False):
    """The single-scatter GGX (or Beckmann) reflection for F = 1: (h, f_r |cos theta_i|, pdf of
    ggx_reflection_sample); 0 and 0 below the horizon or for a mirror."""
    h = half_vector(wo, wi)
    if not (wi[2] > 0.0 and ax * ay > DELTA_ALPHA2):
        return h, 0.0, 0.0
    if beckmann:
        d = beckmann_d(h, ax, ay)
        cos_o = max(wo[2], 1e-12)
        f = d / (4.0 * cos_o * (1.0 + beckmann_lambda(wo, ax, ay) + beckmann_lambda(wi, ax, ay)))
        return h, f if wo[2] > 0.0 else 0.0, d * h[2] / max(4.0 * abs(dot3(wo, h)), 1e-300)
    if ax == ay:
        a2 = ax * ax
        lo, li = ggx_lambda(wo[2], a2), ggx_lambda(wi[2], a2)
        d = ggx_d(h[2], a2)
    else:
        lo, li = ggx_lambda_anisotropic(wo, ax, ay), ggx_lambda_anisotropic(wi, ax, ay)
        d = ggx_d_anisotropic(h, ax, ay)
    cos_o = max(wo[2], 1e-12)
    f = d / (4.0 * cos_o * (1.0 + lo + li)) if wo[2] > 0.0 else 0.0
    return h, f, d / ((1.0 + lo) * 4.0 * cos_o)


@njit
def ggx_reflection_sample(wo, ax, ay, u0, u1, beckmann=False):
    """A reflection off a visible normal (Beckmann: a normal from D cos): (h, wi, f / (F pdf) (G2/G1
    for GGX; 0 below the horizon), delta)."""
    delta = ax * ay <= DELTA_ALPHA2
    if beckmann and not delta:
        h = sample_beckmann_normal(ax, ay, u0, u1)
        wi = reflect(wo, h)
        c = dot3(wo, h)
        if not (wi[2] > 0.0 and c > 0.0):
            return h, wi, 0.0, False
        g = c / (max(wo[2], 1e-12) * h[2] * (1.0 + beckmann_lambda(wo, ax, ay) + beckmann_lambda(wi, ax, ay)))
        return h, wi, g, False
    h = (0.0, 0.0, 1.0) if delta else sample_visible_normal(wo, max(ax, 1e-6), max(ay, 1e-6), u0, u1)
    wi = reflect(wo, h)
    if delta:
        g = 1.0
    else:
        lo, li = ggx_lambda_anisotropic(wo, ax, ay), ggx_lambda_anisotropic(wi, ax, ay)
        g = (1.0 + lo) / (1.0 + lo + li)
    return h, wi, (g if wi[2] > 0.0 else 0.0), delta


@njit(inline="always")
def _lerp_index(x, n):
    """Cell and fraction of x in [0, 1] on n uniform nodes."""
    t = min(max(x, 0.0), 1.0) * (n - 1)
    i = min(int(t), n - 2)
    return i, t - i


@njit
def ggx_albedo(e, mu, roughness):
    """E(mu, roughness) of single-scatter GGX (F = 1), bilinear in its (mu, roughness) table."""
    i, fx = _lerp_index(mu, e.shape[0])
    j, fy = _lerp_index(roughness, e.shape[1])
    return ((e[i, j] * (1 - fx) + e[i + 1, j] * fx) * (1 - fy)
            + (e[i, j + 1] * (1 - fx) + e[i + 1, j + 1] * fx) * fy)


@njit
def ggx_albedo_average(e_avg, roughness):
    """E_avg(roughness) = 2 int E(mu) mu dmu, linear in its table."""
    j, f = _lerp_index(roughness, e_avg.shape[0])
    return e_avg[j] * (1 - f) + e_avg[j + 1] * f


@njit
def glass_albedo(glass_e, glass_e_avg, mu, roughness, eta):
    """(E(mu), E_avg) of rough glass of relative IOR eta (the leaving side's tables for eta < 1),
    trilinear in (roughness, mu, F0^(1/4)) and bilinear in (roughness, F0^(1/4))."""
    side = 1 if eta < 1.0 else 0
    ior = 1.0 / eta if eta < 1.0 else eta
    z = math.sqrt(abs((ior - 1.0) / (ior + 1.0)))
    i, fr = _lerp_index(roughness, glass_e.shape[1])
    j, fm = _lerp_index(mu, glass_e.shape[2])
    k, fz = _lerp_index(z, glass_e.shape[3])
    e = 0.0
    for di in range(2):
        wr = fr if di else 1.0 - fr
        for dj in range(2):
            wm = fm if dj else 1.0 - fm
            for dk in range(2):
                wz = fz if dk else 1.0 - fz
                e += wr * wm * wz * glass_e[side, i + di, j + dj, k + dk]
    e_avg = 0.0
    for di in range(2):
        wr = fr if di else 1.0 - fr
        for dk in range(2):
            wz = fz if dk else 1.0 - fz
            e_avg += wr * wz * glass_e_avg[side, i + di, k + dk]
    return e, e_avg


@njit
def multiscatter_fresnel(f_avg, e_avg):
    """F_ms = F_avg E_avg / (1 - F_avg (1 - E_avg)) per channel (Kulla & Conty 2017)."""
    return (f_avg[0] * e_avg / max(1.0 - f_avg[0] * (1.0 - e_avg), 1e-9),
            f_avg[1] * e_avg / max(1.0 - f_avg[1] * (1.0 - e_avg), 1e-9),
            f_avg[2] * e_avg / max(1.0 - f_avg[2] * (1.0 - e_avg), 1e-9))


@njit
def ggx_energy(e_table, e_avg_table, mu, roughness, f_avg, multiscatter):
    """Cycles' compensation of a GGX reflection lobe: 1 + multiscatter F_ms (1 - E) / E."""
    e = max(ggx_albedo(e_table, mu, roughness), 1e-3)
    f_ms = multiscatter_fresnel(f_avg, ggx_albedo_average(e_avg_table, roughness))
    k = multiscatter * (1.0 - e) / e
    return (1.0 + k * f_ms[0], 1.0 + k * f_ms[1], 1.0 + k * f_ms[2])
