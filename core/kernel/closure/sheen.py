"""Microfiber sheen (Zeltner, Burley and Chiang 2022, Cycles' Sheen BSDF and Principled sheen): a
linearly transformed cosine fitted to a layer of fibres. In the frame whose first axis is the
viewer wo projected on the surface, the lobe is D(w) = D_o(M^-1 w / |M^-1 w|) |M^-1| / |M^-1 w|^3,
D_o the clamped cosine over pi, M^-1 = [[a, 0, b], [0, a, 0], [0, 0, 1]] (a > 0; b < 0 leans the
lobe back towards the viewer). a, b and the layer's albedo come from the fitted table over (roughness, cos theta_o)
(core/materials/sheen.py); f_r cos = albedo x D, sampled exactly (weight albedo), so a Principled
sheen dims what lies below it by its albedo (Cycles' layering). Scalar kernels on local directions."""
import math

from ..jit import njit
from ..math import INV_PI, scale3
from ..sample.warp import concentric_disk

ZERO3 = (0.0, 0.0, 0.0)


@njit(inline="always")
def _bilinear(table, k, x, y):
    """Table k at x (cos theta, columns) and y (roughness, rows), clamped to [0, 1], as Cycles reads it."""
    ny, nx = table.shape[1], table.shape[2]
    fy = min(max(y, 0.0), 1.0) * (ny - 1)
    fx = min(max(x, 0.0), 1.0) * (nx - 1)
    iy, ix = min(int(fy), ny - 1), min(int(fx), nx - 1)
    jy, jx = min(iy + 1, ny - 1), min(ix + 1, nx - 1)
    ty, tx = fy - iy, fx - ix
    r0 = (1.0 - tx) * table[k, iy, ix] + tx * table[k, iy, jx]
    r1 = (1.0 - tx) * table[k, jy, ix] + tx * table[k, jy, jx]
    return (1.0 - ty) * r0 + ty * r1


@njit
def sheen_ltc(table, mu, roughness):
    """(a, b, albedo) seen from cos theta_o = mu; albedo 0 where the fit has no valid lobe."""
    r = min(max(roughness, 1e-3), 1.0)
    a, b, albedo = _bilinear(table, 0, mu, r), _bilinear(table, 1, mu, r), _bilinear(table, 2, mu, r)
    if abs(a) < 1e-5 or albedo < 1e-5:
        return 1.0, 0.0, 0.0
    return a, b, albedo


@njit(inline="always")
def _frame(wo):
    """The lobe's tangent axes: wo's projection on the surface and its perpendicular."""
    s = math.sqrt(wo[0] * wo[0] + wo[1] * wo[1])
    if not s > 0.0:
        return (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    return (wo[0] / s, wo[1] / s, 0.0), (-wo[1] / s, wo[0] / s, 0.0)


@njit(inline="always")
def _density(a, b, x, y, z):
    """D(w) of the transformed cosine at the unit direction (x, y, z) of its frame."""
    if not z > 0.0:
        return 0.0
    q = (a * x + b * z) ** 2 + (a * y) ** 2 + z * z
    return INV_PI * z * (a / q) ** 2


@njit
def sheen_eval(weight, a, b, wo, wi):
    """(f_r cos theta_i, pdf); ``weight`` includes the albedo."""
    t, s = _frame(wo)
    d = _density(a, b, wi[0] * t[0] + wi[1] * t[1], wi[0] * s[0] + wi[1] * s[1], wi[2])
    return scale3(weight, d), d


@njit
def sheen_sample(weight, a, b, wo, u0, u1):
    """(wi, f cos / pdf, pdf, delta): a cosine sample carried through M."""
    t, s = _frame(wo)
    dx, dy = concentric_disk(u0, u1)
    dz = math.sqrt(max(1.0 - dx * dx - dy * dy, 0.0))
    x, y, z = dx - dz * b, dy, dz * a
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    pdf = _density(a, b, x, y, z)
    wi = (x * t[0] + y * s[0], x * t[1] + y * s[1], z)
    if not pdf > 0.0:
        return wi, ZERO3, 0.0, False
    return wi, weight, pdf, False


@njit(inline="always")
def sheen_below(cover, albedo):
    """What a sheen layer of ``cover`` (weight x tint) and this albedo leaves of the lobes below it."""
    k = 1.0 - albedo * max(cover[0], max(cover[1], cover[2]))
    return min(max(k, 0.0), 1.0)
