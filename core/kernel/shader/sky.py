"""The Sky Texture along a direction, from the parameter block core/shader/sky.py worked out at sync:
Preetham's and Hosek-Wilkie's analytic skies in XYZ, and the physical atmospheres' precomputed table
plus their sun disc (already in linear Rec.709). Negative colours are clipped to 0, as Cycles clips
its XYZ-to-RGB conversion. Directions are Blender's: +z up, the sun's rotation about z."""
import math

from ...colorimetry import XYZ_TO_REC709
from ..jit import njit
from .ops import SKY_HOSEK, SKY_NISHITA, SKY_PREETHAM, SKY_SINGLE
from .texture import image_lookup

_M = XYZ_TO_REC709
_HOSEK_SCALE = 2.0 * math.pi / 683.0      # the XYZ model's radiometric units to Blender's


@njit(inline="always")
def _xyz_to_rgb(x, y, z):
    return (max(_M[0][0] * x + _M[0][1] * y + _M[0][2] * z, 0.0),
            max(_M[1][0] * x + _M[1][1] * y + _M[1][2] * z, 0.0),
            max(_M[2][0] * x + _M[2][1] * y + _M[2][2] * z, 0.0))


@njit(inline="always")
def _acos(x):
    return math.acos(min(max(x, -1.0), 1.0))


@njit
def _perez(reg, c, theta, gamma):
    """Perez's sky luminance distribution, coefficients A..E at reg[c:c + 5]."""
    cg = math.cos(gamma)
    return ((1.0 + reg[c] * math.exp(reg[c + 1] / math.cos(theta)))
            * (1.0 + reg[c + 2] * math.exp(reg[c + 3] * gamma) + reg[c + 4] * cg * cg))


@njit
def _hosek_channel(reg, c, theta, gamma):
    """Hosek and Wilkie's extended Perez function, coefficients A..I at reg[c:c + 9]."""
    cg = math.cos(gamma)
    ray = cg * cg
    g = reg[c + 8]
    mie = (1.0 + ray) / (1.0 + g * g - 2.0 * g * cg) ** 1.5
    ct = math.cos(theta)
    return ((1.0 + reg[c] * math.exp(reg[c + 1] / (ct + 0.01)))
            * (reg[c + 2] + reg[c + 3] * math.exp(reg[c + 4] * gamma) + reg[c + 5] * ray + reg[c + 6] * mie
               + reg[c + 7] * math.sqrt(ct)))


@njit
def _analytic(kind, reg, p, d):
    """Preetham or Hosek-Wilkie: theta from the zenith, gamma from the sun."""
    theta = _acos(d[2])
    phi = math.pi / 2.0 - math.atan2(d[1], d[0])
    sun_phi, sun_theta = reg[p], reg[p + 1]
    gamma = _acos(math.sin(theta) * math.sin(sun_theta) * math.cos(sun_phi - phi)
                  + math.cos(theta) * math.cos(sun_theta))
    theta = min(theta, math.pi / 2.0 - 0.001)
    c = p + 5
    if kind == SKY_PREETHAM:
        big_y = reg[p + 2] * _perez(reg, c, theta, gamma)
        x = reg[p + 3] * _perez(reg, c + 9, theta, gamma)
        y = reg[p + 4] * _perez(reg, c + 18, theta, gamma)
        big_x = x / y * big_y if y != 0.0 else 0.0
        big_z = (1.0 - x - y) / y * big_y if y != 0.0 and big_y != 0.0 else 0.0
        return _xyz_to_rgb(big_x, big_y, big_z)
    r, g, b = _xyz_to_rgb(_hosek_channel(reg, c, theta, gamma) * reg[p + 2],
                          _hosek_channel(reg, c + 9, theta, gamma) * reg[p + 3],
                          _hosek_channel(reg, c + 18, theta, gamma) * reg[p + 4])
    return r * _HOSEK_SCALE, g * _HOSEK_SCALE, b * _HOSEK_SCALE


@njit(inline="always")
def _sun_angle(sun_elevation, sun_rotation, d):
    """The angle between d and the sun (atan2 of the chord lengths: precise near 0)."""
    ce = math.cos(sun_elevation)
    sx, sy, sz = -ce * math.sin(sun_rotation), ce * math.cos(sun_rotation), math.sin(sun_elevation)
    minus = math.sqrt((d[0] - sx) ** 2 + (d[1] - sy) ** 2 + (d[2] - sz) ** 2)
    plus = math.sqrt((d[0] + sx) ** 2 + (d[1] + sy) ** 2 + (d[2] + sz) ** 2)
    return 2.0 * math.atan2(minus, plus)


@njit(inline="always")
def _disc(reg, p, t, angle, half, intensity):
    """The limb-darkened disc at ``angle`` from its centre: its colour t of the way from its lowest
    point (reg[p + 5:]) to its highest (reg[p + 8:])."""
    k = intensity * (1.0 - 0.6 * (1.0 - math.sqrt(1.0 - (angle / half) ** 2)))
    return ((reg[p + 5] + (reg[p + 8] - reg[p + 5]) * t) * k, (reg[p + 6] + (reg[p + 9] - reg[p + 6]) * t) * k,
            (reg[p + 7] + (reg[p + 10] - reg[p + 7]) * t) * k)


@njit(inline="always")
def _table_u(d, sun_rotation):
    """The table's column coordinate of d: the azimuth from the sun's."""
    u = (-math.atan2(d[1], d[0]) - math.pi / 2.0 + sun_rotation) / (2.0 * math.pi)
    return u - math.floor(u)


@njit
def _atmosphere(reg, p, d, tex_info, tex_bytes, tex_floats, tex):
    """A physical sky: the sun disc (limb-darkened, its colour from its lowest to its highest
    point) above the Earth's edge, plus the table's sky."""
    sun_elevation, sun_rotation, diameter, intensity, earth = reg[p], reg[p + 1], reg[p + 2], reg[p + 3], reg[p + 4]
    elevation = math.pi / 2.0 - _acos(d[2])
    r = g = b = 0.0
    if diameter >= 0.0 and elevation > earth:
        angle = _sun_angle(sun_elevation, sun_rotation, d)
        half = 0.5 * diameter
        if angle < half:
            r, g, b = _disc(reg, p, (elevation - sun_elevation) / diameter + 0.5, angle, half, intensity)
    v = math.copysign(math.sqrt(abs(elevation) * 2.0 / math.pi), elevation) * 0.5 + 0.5
    tr, tg, tb, _ = image_lookup(tex_info, tex_bytes, tex_floats, tex, _table_u(d, sun_rotation), v, 1, 1)
    return max(r + tr, 0.0), max(g + tg, 0.0), max(b + tb, 0.0)


@njit
def _nishita(reg, p, d, tex_info, tex_bytes, tex_floats, tex):
    """Blender 4's Nishita sky: above the horizon, the sun disc in place of the sky (its colour from
    its lowest to its highest point, or where it is setting from the horizon to its top), else the
    table of the upper hemisphere; below it, the horizon's row fading out by 0.4 down."""
    sun_elevation, sun_rotation, diameter, intensity = reg[p], reg[p + 1], reg[p + 2], reg[p + 3]
    u = _table_u(d, sun_rotation)
    if d[2] < 0.0:
        if d[2] < -0.4:
            return 0.0, 0.0, 0.0
        fade = (1.0 + 2.5 * d[2]) ** 3
        tr, tg, tb, _ = image_lookup(tex_info, tex_bytes, tex_floats, tex, u, -0.5, 1, 1)
        return max(tr * fade, 0.0), max(tg * fade, 0.0), max(tb * fade, 0.0)
    elevation = math.pi / 2.0 - _acos(d[2])
    half = 0.5 * diameter
    if diameter >= 0.0:
        angle = _sun_angle(sun_elevation, sun_rotation, d)
        if angle < half:
            if sun_elevation - half > 0.0:
                t = (elevation - sun_elevation) / diameter + 0.5
            elif sun_elevation + half > 0.0:
                t = elevation / (sun_elevation + half)
            else:
                return 0.0, 0.0, 0.0
            r, g, b = _disc(reg, p, t, angle, half, intensity)
            return max(r, 0.0), max(g, 0.0), max(b, 0.0)
    v = math.sqrt(max(elevation, 0.0) * 2.0 / math.pi)     # more rows towards the horizon
    tr, tg, tb, _ = image_lookup(tex_info, tex_bytes, tex_floats, tex, u, v, 1, 1)
    return max(tr, 0.0), max(tg, 0.0), max(tb, 0.0)


@njit
def sky_texture(kind, reg, p, d, tex_info, tex_bytes, tex_floats, tex):
    """The sky's radiance (linear Rec.709) along d, the block at reg[p:]."""
    if kind == SKY_NISHITA:
        return _nishita(reg, p, d, tex_info, tex_bytes, tex_floats, tex)
    if kind >= SKY_SINGLE:
        return _atmosphere(reg, p, d, tex_info, tex_bytes, tex_floats, tex)
    if kind == SKY_PREETHAM or kind == SKY_HOSEK:
        return _analytic(kind, reg, p, d)
    return 0.0, 0.0, 0.0
