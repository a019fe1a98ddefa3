"""The Gabor Texture (Blender 4.3 on): sparse convolution noise, a sum of Gabor kernels (a Gaussian
envelope under a Hann window, times a phasor along the kernel's orientation) scattered eight to a
unit cell, as Tricard et al. (2019) build it and Cycles evaluates it: the same hash of each cell's
coordinates places, turns and signs the kernels, so the noise is Blender's value for value.

Value is the phasor's imaginary part, Intensity its length, both over six standard deviations of
the sum (Value remapped to [0, 1]); Phase its angle, over [0, 1]."""
import math

from ..jit import njit
from .noise import hash_floats

_IMPULSES = 8
_SD_2D = 1.0                                                   # sqrt(8 x 1/2 x 1/4)
_SD_3D = math.sqrt(_IMPULSES * 0.5 / (4.0 * math.sqrt(2.0)))


@njit(inline="always")
def _envelope(d2):
    """The kernel's windowed Gaussian at squared distance d2 (0 from d2 = 1 on)."""
    return math.exp(-math.pi * d2) * (0.5 + 0.5 * math.cos(math.pi * d2))


@njit
def _cell_2d(cx, cy, px, py, frequency, isotropy, base):
    re = im = 0.0
    for i in range(_IMPULSES):
        s = 3.0 * i
        orientation = base + (hash_floats(3, cx, cy, s, 0.0) - 0.5) * math.pi * isotropy
        dx = px - hash_floats(3, cx, cy, s + 1.0, 0.0)
        dy = py - hash_floats(3, s + 1.0, cx, cy, 0.0)
        d2 = dx * dx + dy * dy
        if d2 >= 1.0:
            continue
        sign = -1.0 if hash_floats(3, cx, cy, s + 2.0, 0.0) < 0.5 else 1.0
        envelope = sign * _envelope(d2)
        angle = 2.0 * math.pi * frequency * (dx * math.cos(orientation) + dy * math.sin(orientation))
        re += envelope * math.cos(angle)
        im += envelope * math.sin(angle)
    return re, im


@njit
def _orientation_3d(ox, oy, oz, isotropy, cx, cy, cz, s):
    """The base orientation, turned in inclination and azimuth by up to pi x isotropy at random."""
    if isotropy == 0.0:
        return ox, oy, oz
    inclination = math.acos(min(max(oz, -1.0), 1.0))
    r = math.hypot(ox, oy)
    azimuth = (-1.0 if oy < 0.0 else 1.0) * math.acos(min(max(ox / r, -1.0), 1.0)) if r > 0.0 else 0.0
    inclination += hash_floats(4, cx, cy, cz, s) * math.pi * isotropy
    azimuth += hash_floats(4, cz, cx, s, cy) * math.pi * isotropy
    st = math.sin(inclination)
    return st * math.cos(azimuth), st * math.sin(azimuth), math.cos(inclination)


@njit
def _cell_3d(cx, cy, cz, px, py, pz, frequency, isotropy, ox, oy, oz):
    re = im = 0.0
    for i in range(_IMPULSES):
        s = 3.0 * i
        kx, ky, kz = _orientation_3d(ox, oy, oz, isotropy, cx, cy, cz, s)
        c = s + 1.0
        dx = px - hash_floats(4, cx, cy, cz, c)
        dy = py - hash_floats(4, cz, cx, c, cy)
        dz = pz - hash_floats(4, c, cz, cy, cx)
        d2 = dx * dx + dy * dy + dz * dz
        if d2 >= 1.0:
            continue
        sign = -1.0 if hash_floats(4, cx, cy, cz, s + 2.0) < 0.5 else 1.0
        envelope = sign * _envelope(d2)
        angle = 2.0 * math.pi * frequency * (dx * kx + dy * ky + dz * kz)
        re += envelope * math.cos(angle)
        im += envelope * math.sin(angle)
    return re, im


@njit
def gabor_texture(dimensions, vector, scale, frequency, anisotropy, orientation_2d, orientation_3d):
    """(Value, Phase, Intensity) of the 2D or 3D noise at ``vector`` x ``scale``."""
    x, y, z = vector[0] * scale, vector[1] * scale, vector[2] * scale
    isotropy = 1.0 - min(max(anisotropy, 0.0), 1.0)
    frequency = max(0.001, frequency)
    re = im = 0.0
    fx, fy = math.floor(x), math.floor(y)
    if dimensions == 2:
        sd = _SD_2D
        for j in range(-1, 2):
            for i in range(-1, 2):
                a, b = _cell_2d(fx + i, fy + j, x - fx - i, y - fy - j, frequency, isotropy, orientation_2d)
                re, im = re + a, im + b
    else:
        sd = _SD_3D
        ox, oy, oz = orientation_3d
        n = math.sqrt(ox * ox + oy * oy + oz * oz)
        ox, oy, oz = (ox / n, oy / n, oz / n) if n > 0.0 else (0.0, 0.0, 0.0)
        fz = math.floor(z)
        for k in range(-1, 2):
            for j in range(-1, 2):
                for i in range(-1, 2):
                    a, b = _cell_3d(fx + i, fy + j, fz + k, x - fx - i, y - fy - j, z - fz - k, frequency,
                                    isotropy, ox, oy, oz)
                    re, im = re + a, im + b
    norm = 6.0 * sd
    return (im / norm * 0.5 + 0.5, (math.atan2(im, re) + math.pi) / (2.0 * math.pi),
            math.sqrt(re * re + im * im) / norm)
