"""The Sky Texture's host half: each sky model's parameters, worked out once at sync as Cycles works
them out, for the kernel half (kernel/shader/sky.py) to evaluate along each direction.

* Preetham, Shirley and Smits (1999): Perez's five-parameter luminance distribution for each of Y,
  x and y, its coefficients linear in turbidity, scaled to the zenith's value.
* Hosek and Wilkie (2012), its XYZ variant: nine coefficients per channel and the zenith radiance,
  quintic Bezier curves in (solar elevation / 90 degrees)^(1/3) between stored control points,
  linear in turbidity and ground albedo.
* Single and multiple scattering (sky_atmosphere.py): a precomputed radiance table and the sun disc;
  Blender 4's Nishita is the same single scattering in another table (the upper hemisphere only)
  with another sun disc.

The block the kernel reads: Preetham and Hosek (32 floats) the sun's phi and theta, the three
channels' scales, then 9 coefficients per channel; the atmospheres (11) the
sun's elevation, rotation, diameter (negative: no disc) and intensity, the elevation under which the
Earth hides the sun, and the disc's lowest and highest radiance in linear Rec.709."""
import math
from functools import lru_cache

import numpy as np

from ..colorimetry import XYZ_TO_REC709
from ..kernel.shader.ops import SKY_HOSEK, SKY_MULTIPLE, SKY_NISHITA, SKY_PREETHAM, SKY_SINGLE
from . import sky_atmosphere
from .sky_tables import tables

SKY_TYPES = {"PREETHAM": SKY_PREETHAM, "HOSEK_WILKIE": SKY_HOSEK, "SINGLE_SCATTERING": SKY_SINGLE,
             "MULTIPLE_SCATTERING": SKY_MULTIPLE, "NISHITA": SKY_NISHITA}
TABLE_SIZE = {SKY_SINGLE: (512, 256), SKY_MULTIPLE: (512, 256), SKY_NISHITA: (512, 128)}   # width x height, Cycles'
MIN_SUN_SIZE = 0.0005              # radians; Cycles' floor for the disc's angular diameter
_XYZ_TO_RGB = np.array(XYZ_TO_REC709)


def _sun_angles(direction):
    """theta from the zenith (+z) and phi = atan2(x, y), as Cycles reads a Sun Direction."""
    x, y, z = (float(c) for c in direction)
    return math.acos(min(max(z, -1.0), 1.0)), math.atan2(x, y)


def _perez(coefficients, theta, gamma):
    a, b, c, d, e = coefficients[:5]
    return (1.0 + a * math.exp(b / math.cos(theta))) * (1.0 + c * math.exp(d * gamma) + e * math.cos(gamma) ** 2)


def preetham(sun_direction, turbidity):
    """The Preetham block: zenith Y, x, y over the Perez function at the zenith, and each one's A..E."""
    theta, phi = _sun_angles(sun_direction)
    t = float(turbidity)
    chi = (4.0 / 9.0 - t / 120.0) * (math.pi - 2.0 * theta)
    zenith_y = ((4.0453 * t - 4.9710) * math.tan(chi) - 0.2155 * t + 2.4192) * 0.06
    th = np.array([theta ** 3, theta ** 2, theta, 1.0])
    zenith_x = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
                         [0.11693, -0.21196, 0.06052, 0.25886]]) @ th @ np.array([t * t, t, 1.0])
    zenith_yy = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
                          [0.15346, -0.26756, 0.06670, 0.26688]]) @ th @ np.array([t * t, t, 1.0])
    perez = np.array([[0.1787, -1.4630], [-0.3554, 0.4275], [-0.0227, 5.3251], [0.1206, -2.5771],
                      [-0.0670, 0.3703],                                               # Y
                      [-0.0193, -0.2592], [-0.0665, 0.0008], [-0.0004, 0.2125], [-0.0641, -0.8989],
                      [-0.0033, 0.0452],                                               # x
                      [-0.0167, -0.2608], [-0.0950, 0.0092], [-0.0079, 0.2102], [-0.0441, -1.6537],
                      [-0.0109, 0.0529]]) @ np.array([t, 1.0])                         # y
    configs = np.zeros((3, 9))
    configs[:, :5] = perez.reshape(3, 5)
    scales = [z / _perez(c, 0.0, theta) for z, c in zip((zenith_y, zenith_x, zenith_yy), configs, strict=True)]
    return np.concatenate([[phi, theta], scales, configs.reshape(-1)])


def _bezier(control, elevation, axis):
    """The Hosek-Wilkie quintic Bezier over the six control points along ``axis`` of ``control``."""
    s = (elevation / (math.pi / 2.0)) ** (1.0 / 3.0)
    weights = np.array([math.comb(5, k) * (1.0 - s) ** (5 - k) * s ** k for k in range(6)])
    return np.tensordot(weights, control, axes=([0], [axis]))


def hosek(sun_direction, turbidity, albedo):
    """The Hosek-Wilkie block (XYZ): coefficients and zenith radiances, interpolated over turbidity
    (1..10) and ground albedo (0..1) at the sun's elevation (the horizon at the lowest)."""
    theta, phi = _sun_angles(sun_direction)
    theta = min(max(theta, 0.0), math.pi / 2.0)
    elevation = math.pi / 2.0 - theta
    t = tables()
    turbidity = min(max(float(turbidity), 1.0), 10.0)
    albedo = min(max(float(albedo), 0.0), 1.0)
    low = min(int(turbidity), 10)
    rest = turbidity - low
    configs = np.zeros((3, 9))
    scales = np.zeros(3)
    for turbidity_index, turbidity_weight in ((low - 1, 1.0 - rest), (low, rest)):
        if turbidity_weight == 0.0 or turbidity_index > 9:
            continue
        for albedo_index, albedo_weight in ((0, 1.0 - albedo), (1, albedo)):
            w = turbidity_weight * albedo_weight
            configs += w * _bezier(t["hosek_configs"][:, albedo_index, turbidity_index], elevation, 1)
            scales += w * _bezier(t["hosek_radiances"][:, albedo_index, turbidity_index], elevation, 1)
    return np.concatenate([[phi, theta], scales, configs.reshape(-1)])


def sun_position(elevation, rotation):
    """Cycles' sun elevation in [-pi/2, pi/2] and rotation in [0, 2 pi], the sun where the node's
    angles put it however far they are wound (the rotation then turned the kernel's way)."""
    elevation = math.fmod(elevation, 2.0 * math.pi)
    if abs(elevation) >= math.pi:
        elevation -= math.copysign(2.0 * math.pi, elevation)
    if elevation >= math.pi / 2.0 or elevation <= -math.pi / 2.0:
        elevation = math.copysign(math.pi, elevation) - elevation
        rotation += math.pi
    rotation = math.fmod(rotation, 2.0 * math.pi)
    if rotation < 0.0:
        rotation += 2.0 * math.pi
    return elevation, 2.0 * math.pi - rotation


@lru_cache(maxsize=8)
def atmosphere(kind, sun_disc, sun_size, sun_intensity, elevation, rotation, altitude, air, aerosol, ozone):
    """(block, table) of a physical sky (SKY_SINGLE, SKY_MULTIPLE or SKY_NISHITA): the table (H, W, 3)
    in linear Rec.709, rows upwards. Cached: the viewport syncs the same sky again at each edit."""
    elevation, rotation = sun_position(elevation, rotation)
    size = max(sun_size, MIN_SUN_SIZE)
    w, h = TABLE_SIZE[kind]
    if kind == SKY_MULTIPLE:
        xyz = sky_atmosphere.multiple_scattering_table(w, h, elevation, altitude, air, aerosol, ozone)
        bottom, top = sky_atmosphere.multiple_scattering_sun(elevation, size, altitude, air, aerosol, ozone)
    else:
        table = sky_atmosphere.nishita_table if kind == SKY_NISHITA else sky_atmosphere.single_scattering_table
        xyz = table(w, h, elevation, altitude, air, aerosol, ozone)
        bottom, top = sky_atmosphere.single_scattering_sun(elevation, size, altitude, air, aerosol)
    block = np.concatenate([[elevation, rotation, size if sun_disc else -1.0, sun_intensity,
                             -sky_atmosphere.earth_angle(altitude)],
                            _XYZ_TO_RGB @ bottom, _XYZ_TO_RGB @ top])
    table = xyz @ _XYZ_TO_RGB.T
    table.setflags(write=False)
    return block, table
