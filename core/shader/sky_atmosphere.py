"""The Sky Texture's two physical atmospheres, precomputed at sync into a latitude-longitude table of
the sky's XYZ radiance seen from the given altitude, and the radiance at the sun disc's lowest and
highest points (the kernel interpolates between them and darkens the limb).

Both follow Blender's sky library in their constants, step counts and table layout, so that a sky
reads as Cycles' does:

* single scattering (Nishita 1993, Blender's "Nishita" of 2.9x): Rayleigh and Mie scattering and an
  ozone layer, integrated at 21 wavelengths along 32 segments of each view ray, with the optical
  depth towards the sun by an 8-node Gauss-Laguerre rule;
* multiple scattering (Garcia Linan 2024, Blender's default since 5.0): four wavelengths, measured
  aerosol and ozone profiles, the sun's transmittance from a 256 x 64 table, and the light scattered
  more than once by a fitted term plus one bounce off a grey ground; 64 steps per ray.

The table is W x H; column u covers azimuth (the sun at u = 1/2, symmetric about it) and row v the
elevation through v = 1/2 + sign(e) sqrt(|e| / (pi / 2)) / 2, which spends rows near the horizon.
Vectorised numpy over every ray of a table (this runs once per sky, not per sample)."""
from functools import cache

import numpy as np

from . import sky_tables

# -- single scattering (lengths in metres) ------------------------------------------------------
_RAYLEIGH_SCALE = 8e3
_MIE_SCALE = 1.2e3
_MIE_COEFF = 2e-5
_MIE_EXTINCTION = 1.11             # Mie extinction over scattering
_MIE_G = 0.76
_EARTH = 6360e3
_ATMOSPHERE = 6420e3
_STEPS = 32
_LAMBDA_STEP = 20.0                # nm, between the 21 wavelengths
_SINGLE_MAX_ALTITUDE = 59999.0


@cache
def _laguerre_rule():
    """Gauss-Laguerre nodes and weights (n = 8) for the integral of g(x) over [0, 25], exp(x) folded
    into the weights: the optical depth along a ray decays roughly exponentially."""
    x, w = np.polynomial.laguerre.laggauss(8)
    return x / 25.0, w * np.exp(x) / 25.0


def _far_distance(origin, d, radius):
    """Distance along unit d from points inside a sphere about the Earth's centre to its surface."""
    b = np.einsum("...i,...i->...", origin, d)
    c = np.einsum("...i,...i->...", origin, origin) - radius * radius
    return -b + np.sqrt(np.maximum(b * b - c, 0.0))


def _densities(height):
    """Rayleigh, Mie and ozone densities (relative to sea level; ozone's a tent about 25 km)."""
    return np.stack([np.exp(-height / _RAYLEIGH_SCALE), np.exp(-height / _MIE_SCALE),
                     np.maximum(0.0, 1.0 - np.abs(height - 25e3) / 15e3)], axis=-1)


def _optical_depth(origin, d):
    """Integrated densities (.., 3) along d from origin to the top of the atmosphere."""
    length = _far_distance(origin, d, _ATMOSPHERE)
    nodes, weights = _laguerre_rule()
    depth = 0.0
    for node, weight in zip(nodes, weights, strict=True):
        p = origin + (node * length)[..., None] * d
        depth = depth + weight * _densities(np.linalg.norm(p, axis=-1) - _EARTH)
    return depth * length[..., None]


def _single_coefficients():
    t = sky_tables.tables()
    return t["nishita_rayleigh"], t["nishita_ozone"], t["nishita_irradiance"], t["nishita_cmf"]


def _single_inscattering(d, sun, origin, scale):
    """Spectral radiance (N, 21) scattered once into rays d (N, 3) from ``origin``; ``scale`` the
    air, aerosol and ozone densities."""
    rayleigh, ozone, irradiance, _ = _single_coefficients()
    mu = d @ sun
    g2 = _MIE_G * _MIE_G
    phase_r = 3.0 / (16.0 * np.pi) * (1.0 + mu * mu)
    phase_m = (3.0 * (1.0 - g2) * (1.0 + mu * mu)
               / (8.0 * np.pi * (2.0 + g2) * (1.0 + g2 - 2.0 * _MIE_G * mu) ** 1.5))
    segment = _far_distance(origin, d, _ATMOSPHERE) / _STEPS
    depth = np.zeros((d.shape[0], 3))
    spectrum = np.zeros((d.shape[0], rayleigh.size))
    extinction = np.stack([rayleigh, np.full_like(rayleigh, _MIE_EXTINCTION * _MIE_COEFF), ozone])    # (3, 21)
    for i in range(_STEPS):
        p = origin + ((i + 0.5) * segment)[:, None] * d
        density = scale * _densities(np.linalg.norm(p, axis=-1) - _EARTH)
        depth += segment[:, None] * density
        # The sun is hidden where the line towards it (either way) meets the Earth, below the horizon.
        b = 2.0 * (p @ sun)
        lit = ~((sun[2] < 0.0) & (b * b - 4.0 * (np.einsum("ij,ij->i", p, p) - _EARTH * _EARTH) >= 0.0))
        p, density, lit_depth = p[lit], density[lit], depth[lit]
        total = lit_depth + scale * _optical_depth(p, np.broadcast_to(sun, p.shape))
        scattered = (density[:, 0:1] * rayleigh * phase_r[lit, None]
                     + (density[:, 1] * _MIE_COEFF * phase_m[lit])[:, None])
        spectrum[lit] += np.exp(-(total @ extinction)) * scattered * irradiance * segment[lit, None]
    return spectrum


def _spectrum_to_xyz(spectrum):
    return spectrum @ _single_coefficients()[3] * _LAMBDA_STEP


def _latitudes(rows, half_height):
    """The table's rows' latitudes (the same for the lower rows' mirror images above the horizon)."""
    return np.pi / 2.0 * (np.asarray(rows) / half_height - 1.0) ** 2


def _direction(lat, lon):
    return np.stack(np.broadcast_arrays(np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)), axis=-1)


def _sky_rows(lat, width, elevation, altitude, air, aerosol, ozone):
    """(len(lat), width, 3) XYZ scattered once into the rows at latitudes ``lat``: the half of each row
    from azimuth -pi computed, the other half its mirror image about the sun's azimuth."""
    altitude = min(max(altitude, 1.0), _SINGLE_MAX_ALTITUDE)
    half_w = width // 2
    lon = 2.0 * np.pi / width * np.arange(half_w) - np.pi
    d = _direction(np.asarray(lat)[:, None], lon[None, :]).reshape(-1, 3)
    origin = np.array([0.0, 0.0, _EARTH + altitude])
    xyz = _spectrum_to_xyz(_single_inscattering(d, _direction(elevation, 0.0), origin, np.array([air, aerosol, ozone])))
    rows = np.zeros((len(lat), width, 3))
    rows[:, :half_w] = xyz.reshape(len(lat), half_w, 3)
    rows[:, width - half_w:] = rows[:, :half_w][:, ::-1]
    return rows


def nishita_table(width, height, elevation, altitude, air, dust, ozone):
    """Blender 4's Nishita sky (the same single scattering): (height, width, 3) XYZ of the upper
    hemisphere only, row y at latitude (pi/2 + half a row) (y / height)^2, from the horizon up."""
    lat = (np.pi / 2.0 + np.pi / (4.0 * height)) * (np.arange(height) / height) ** 2
    return _sky_rows(lat, width, elevation, altitude, air, dust, ozone)


def single_scattering_table(width, height, elevation, altitude, air, aerosol, ozone):
    """(height, width, 3) XYZ: rows from the nadir up; below the horizon, the horizon's row faded."""
    half_h = height // 2
    table = np.zeros((height, width, 3))
    table[half_h:] = _sky_rows(_latitudes(np.arange(half_h, height), half_h), width, elevation, altitude, air,
                               aerosol, ozone)
    z = np.sin(_latitudes(np.arange(half_h), half_h))
    fade = np.where(z < 0.4, (1.0 - 2.5 * z) ** 3, 0.0)
    table[:half_h] = table[half_h][None] * fade[:, None, None]
    return table


def single_scattering_sun(elevation, diameter, altitude, air, aerosol):
    """XYZ radiance at the sun disc's lowest and highest points (black once all of it has set)."""
    rayleigh, _, irradiance, _ = _single_coefficients()
    altitude = min(max(altitude, 1.0), _SINGLE_MAX_ALTITUDE)
    half = diameter / 2.0
    solid_angle = 2.0 * np.pi * (1.0 - np.cos(half))
    if elevation + half <= 0.0:
        return np.zeros(3), np.zeros(3)
    origin = np.array([0.0, 0.0, _EARTH + altitude])

    def at(e):
        depth = _optical_depth(origin, _direction(max(e, 0.0), 0.0))
        tau = rayleigh * depth[0] * air + _MIE_EXTINCTION * _MIE_COEFF * depth[1] * aerosol
        return _spectrum_to_xyz(irradiance * np.exp(-tau) / solid_angle)
    return at(elevation - half), at(elevation + half)


# -- multiple scattering (lengths in km; four wavelengths: 630, 560, 490, 430 nm) ---------------
_EARTH_KM = 6371.0
_THICKNESS_KM = 100.0
_TOP_KM = _EARTH_KM + _THICKNESS_KM
_MS_MAX_ALTITUDE = 99999.0
_GROUND_ALBEDO = 0.3
_AEROSOL_G = 0.8
_TRANSMITTANCE_STEPS = 64
_INSCATTERING_STEPS = 64
_LUT_W, _LUT_H = 256, 64
_SUN_IRRADIANCE = np.array([1.679, 1.828, 1.986, 1.307])
_MOLECULAR_SCATTERING = np.array([6.605e-3, 1.067e-2, 1.842e-2, 3.156e-2])
_OZONE_CROSS_SECTION = np.array([3.472e-25, 3.914e-25, 1.349e-25, 11.03e-27])
_OZONE_DOBSON = 334.5
_AEROSOL_ABSORPTION = np.array([2.8722e-24, 4.6168e-24, 7.9706e-24, 1.3578e-23])
_AEROSOL_SCATTERING = np.array([1.5908e-22, 1.7711e-22, 2.0942e-22, 2.4033e-22])
_AEROSOL_BASE = 1.3681e20
_AEROSOL_BACKGROUND = 2e6
_AEROSOL_HEIGHT = 0.73
_MULTISCATTER_FIT = 0.02 * np.array([0.217, 0.347, 0.594, 1.0])
_SPECTRAL_XYZ = np.array([             # each wavelength's XYZ weight (rows)
    (53.386917738564668023, 22.981337506691024754, 0.0),
    (43.904844466369358263, 71.347795700053393866, 0.102506867965741307),
    (1.6137278251608962005, 18.422960591455485011, 31.742921188390805758),
    (20.762668673810577145, 2.3614213523314368527, 110.48009643252140334),
])


def _sphere_distance(origin, d, radius):
    """Distance along unit d to a sphere about the Earth's centre: the far side from inside, the
    near side from outside, -1 where it is missed or behind."""
    b = np.einsum("...i,...i->...", origin, d)
    c = np.einsum("...i,...i->...", origin, origin) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.maximum(disc, 0.0))
    t = np.where(disc >= b * b, -b + root, -b - root)
    return np.where(((c > 0.0) & (b > 0.0)) | (disc < 0.0), -1.0, t)


def _sun_at(cos_zenith):
    cos_zenith = np.asarray(cos_zenith, float)
    return np.stack([-np.sqrt(np.maximum(1.0 - cos_zenith ** 2, 0.0)), np.zeros_like(cos_zenith), cos_zenith], -1)


def _extinction_and_scattering(altitude, air, aerosol, ozone):
    """Extinction and the molecular and aerosol scattering coefficients (.., 4), per km."""
    aerosols = _AEROSOL_BASE * (np.exp(-altitude / _AEROSOL_HEIGHT) + _AEROSOL_BACKGROUND / _AEROSOL_BASE) * aerosol
    log_h = np.log(np.maximum(altitude, 1e-4))
    ozone_density = 3.78547397e20 * np.exp(-(log_h - 3.22261) ** 2 * 5.55555555 - log_h)
    molecular = _MOLECULAR_SCATTERING * (np.exp(-0.07771971 * altitude ** 1.16364243) * air)[..., None]
    aerosol_scattering = _AEROSOL_SCATTERING * aerosols[..., None]
    extinction = (molecular + aerosol_scattering + _AEROSOL_ABSORPTION * aerosols[..., None]
                  + _OZONE_CROSS_SECTION * _OZONE_DOBSON * (ozone_density * ozone)[..., None])
    return extinction, molecular, aerosol_scattering


def _transmittance_to_sun(cos_zenith, normalised_altitude, density):
    """The atmosphere's transmittance (.., 4) towards a sun at cos_zenith, by midpoint marching."""
    cos_zenith, normalised_altitude = np.broadcast_arrays(np.asarray(cos_zenith, float),
                                                          np.asarray(normalised_altitude, float))
    d = _sun_at(cos_zenith)
    origin = np.zeros(d.shape)
    origin[..., 2] = _EARTH_KM + normalised_altitude * _THICKNESS_KM
    dt = _sphere_distance(origin, d, _TOP_KM) / _TRANSMITTANCE_STEPS
    depth = 0.0
    for i in range(_TRANSMITTANCE_STEPS):
        p = origin + ((i + 0.5) * dt)[..., None] * d
        extinction = _extinction_and_scattering(np.maximum(np.linalg.norm(p, axis=-1) - _EARTH_KM, 0.0), *density)[0]
        depth = depth + extinction * dt[..., None]
    return np.exp(-depth)


class _TransmittanceTable:
    """The transmittance towards the sun over (cos zenith in [-1, 1]) x (altitude in [0, 1] of the
    atmosphere), bilinear between its 256 x 64 nodes."""

    def __init__(self, density):
        u = np.arange(_LUT_W) / (_LUT_W - 1)
        v = np.arange(_LUT_H) / (_LUT_H - 1)
        self.nodes = _transmittance_to_sun(2.0 * u[None, :] - 1.0, v[:, None], density)    # (H, W, 4)
        self._flat = self.nodes.reshape(-1, 4)

    @staticmethod
    def _x(cos_zenith):
        return (_LUT_W - 1) * np.clip(cos_zenith * 0.5 + 0.5, 0.0, 1.0)

    @staticmethod
    def _y(normalised_altitude):
        return (_LUT_H - 1) * np.clip(normalised_altitude, 0.0, 1.0)

    def __call__(self, cos_zenith, normalised_altitude):
        x, y = self._x(cos_zenith), self._y(normalised_altitude)
        x1, y1 = x.astype(int), y.astype(int)
        x2, y2 = np.minimum(x1 + 1, _LUT_W - 1), np.minimum(y1 + 1, _LUT_H - 1)
        fx, fy = (x - x1)[..., None], (y - y1)[..., None]
        take = self._flat.take
        a, b = take(y1 * _LUT_W + x1, axis=0), take(y1 * _LUT_W + x2, axis=0)
        c, d = take(y2 * _LUT_W + x1, axis=0), take(y2 * _LUT_W + x2, axis=0)
        bottom = a + (b - a) * fx
        return bottom + (c + (d - c) * fx - bottom) * fy

    def at_ground(self, cos_zenith):
        """The bottom row (sea level)."""
        x = self._x(cos_zenith)
        return np.stack([np.interp(x, np.arange(_LUT_W), self.nodes[0, :, k]) for k in range(4)], axis=-1)

    def overhead(self, normalised_altitude):
        """The last column (the sun at the zenith)."""
        y = self._y(normalised_altitude)
        return np.stack([np.interp(y, np.arange(_LUT_H), self.nodes[:, -1, k]) for k in range(4)], axis=-1)


def _multiple_scattering_term(table, cos_zenith, normalised_altitude, r):
    """Light scattered more than once into a point: the fit for the atmosphere's, plus the sun's light
    off a Lambertian ground of albedo 0.3 in the solid angle the Earth fills (the transmittance from
    the ground to the point is the ground's to the top over the point's, both straight up)."""
    omega = 2.0 * np.pi * (1.0 - np.sqrt(np.maximum(1.0 - (_EARTH_KM / r) ** 2, 0.0)))
    ground_to_point = table.nodes[0, -1] / table.overhead(normalised_altitude)
    ground = ((omega * cos_zenith / (4.0 * np.pi))[..., None] * (_GROUND_ALBEDO / np.pi)
              * table.at_ground(cos_zenith) * ground_to_point)
    fit = _MULTISCATTER_FIT / (1.0 + 5.0 * np.exp(-17.92 * cos_zenith))[..., None]
    return fit + ground


def _multiple_inscattering(table, density, sun, origin, d, length):
    """Radiance (N, 4) scattered into rays d (N, 3) from origin over ``length`` km, with the
    step's transmittance integrated analytically (Hillaire 2016)."""
    g = _AEROSOL_G
    cos_theta = -(d @ sun)
    phase_molecular = 3.0 / (16.0 * np.pi) * (1.0 + cos_theta ** 2)
    den = 1.0 + g * g + 2.0 * g * cos_theta
    phase_aerosol = (1.0 - g * g) / (4.0 * np.pi * den * np.sqrt(den))
    dt = length / _INSCATTERING_STEPS
    radiance = np.zeros((d.shape[0], 4))
    throughput = np.ones((d.shape[0], 4))
    for i in range(_INSCATTERING_STEPS):
        p = origin + ((i + 0.5) * dt)[:, None] * d
        r = np.linalg.norm(p, axis=-1)
        altitude = np.maximum(r - _EARTH_KM, 0.0)
        h = altitude / _THICKNESS_KM
        cos_sun = np.einsum("ij,j->i", p, sun) / r
        extinction, molecular, aerosol = _extinction_and_scattering(altitude, *density)
        to_sun = table(cos_sun, h)
        ms = _multiple_scattering_term(table, cos_sun, h, r)
        source = _SUN_IRRADIANCE * (molecular * (phase_molecular[:, None] * to_sun + ms)
                                    + aerosol * (phase_aerosol[:, None] * to_sun + ms))
        step = np.exp(-dt[:, None] * extinction)
        radiance += throughput * (source - source * step) / np.maximum(extinction, 1e-7)
        throughput *= step
    return radiance


def multiple_scattering_table(width, height, elevation, altitude, air, aerosol, ozone):
    """(height, width, 3) XYZ, rows from the nadir up (below the horizon: the air between the eye
    and the ground)."""
    density = (air, aerosol, ozone)
    table = _TransmittanceTable(density)
    altitude = min(max(altitude, 1.0), _MS_MAX_ALTITUDE) / 1000.0
    half_w = width // 2
    u = (np.arange(half_w) + 0.5) / width
    s = 2.0 * (np.arange(height) + 0.5) / height - 1.0          # elevations spent towards the horizon
    elev = np.copysign(s * s, s) * (np.pi / 2.0)
    azimuth = 2.0 * np.pi * u
    d = np.stack(np.broadcast_arrays(np.cos(elev)[:, None] * np.cos(azimuth)[None, :],
                                     np.cos(elev)[:, None] * np.sin(azimuth)[None, :],
                                     np.sin(elev)[:, None]), axis=-1).reshape(-1, 3)
    origin = np.array([0.0, 0.0, _EARTH_KM + altitude])
    top = _sphere_distance(origin, d, _TOP_KM)
    ground = _sphere_distance(origin, d, _EARTH_KM)
    length = np.where(ground < 0.0, top, ground)
    sun = _sun_at(np.cos(np.pi / 2.0 - elevation))
    xyz = (_multiple_inscattering(table, density, sun, origin, d, length) @ _SPECTRAL_XYZ).reshape(height, half_w, 3)
    out = np.zeros((height, width, 3))
    out[:, :half_w] = xyz
    out[:, width - half_w:] = xyz[:, ::-1]
    return out


def multiple_scattering_sun(elevation, diameter, altitude, air, aerosol, ozone):
    """XYZ radiance at the sun disc's lowest and highest points."""
    altitude = min(max(altitude, 1.0), _MS_MAX_ALTITUDE) / 1000.0
    half = diameter / 2.0
    solid_angle = 2.0 * np.pi * (1.0 - np.cos(half))
    cos_zenith = np.cos(np.pi / 2.0 - np.array([elevation - half, elevation + half]))
    t = _transmittance_to_sun(cos_zenith, np.full(2, altitude / _THICKNESS_KM), (air, aerosol, ozone))
    xyz = (_SUN_IRRADIANCE * t / solid_angle) @ _SPECTRAL_XYZ
    return xyz[0], xyz[1]


def earth_angle(altitude):
    """How far below the horizontal the Earth's edge lies, seen from ``altitude`` metres."""
    return np.pi / 2.0 - np.arcsin(_EARTH_KM / (_EARTH_KM + altitude / 1000.0))
