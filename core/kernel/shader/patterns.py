"""The Wave, Magic and Brick textures as Cycles evaluates them (its constants, its order of
operations, its integer hash for a brick's tint)."""
import math

import numpy as np

from ..jit import njit
from .noise import M32, NOISE_FBM, fractal
from .ops import PROFILE, WAVE

WAVE_BANDS = WAVE["BANDS"]
PROFILE_SIN, PROFILE_SAW = PROFILE["SIN"], PROFILE["SAW"]


@njit
def wave(kind, direction, profile, p, distortion, detail, detail_scale, detail_roughness, phase):
    """The Wave texture's factor at p (already scaled); ``direction``: X, Y, Z, then diagonal (bands)
    or spherical (rings)."""
    x, y, z = (p[0] + 1e-6) * 0.999999, (p[1] + 1e-6) * 0.999999, (p[2] + 1e-6) * 0.999999
    if kind == WAVE_BANDS:
        n = (x * 20.0 if direction == 0 else y * 20.0 if direction == 1 else z * 20.0 if direction == 2
             else (x + y + z) * 10.0)
    else:
        rx = 0.0 if direction == 0 else x
        ry = 0.0 if direction == 1 else y
        rz = 0.0 if direction == 2 else z
        n = math.sqrt(rx * rx + ry * ry + rz * rz) * 20.0
    n += phase
    if distortion != 0.0:
        q = (x * detail_scale, y * detail_scale, z * detail_scale, 0.0)
        d = min(max(detail, 0.0), 15.0)
        n += distortion * (fractal(NOISE_FBM, 3, q, d, max(detail_roughness, 0.0), 2.0, 0.0, 0.0, True) * 2.0 - 1.0)
    if profile == PROFILE_SIN:
        return 0.5 + 0.5 * math.sin(n - 0.5 * math.pi)
    n /= 2.0 * math.pi
    if profile == PROFILE_SAW:
        return n - math.floor(n)
    return abs(n - math.floor(n + 0.5)) * 2.0


@njit
def magic(p, scale, depth, distortion):
    """The Magic texture's colour: nested sines and cosines, ``depth`` of them."""
    tau = 2.0 * math.pi
    px, py, pz = np.fmod(p[0] * scale, tau), np.fmod(p[1] * scale, tau), np.fmod(p[2] * scale, tau)
    x = math.sin((px + py + pz) * 5.0)
    y = math.cos((-px + py - pz) * 5.0)
    z = -math.cos((-px - py + pz) * 5.0)
    if depth > 0:
        x, y, z = x * distortion, y * distortion, z * distortion
        y = -math.cos(x - y + z) * distortion
        if depth > 1:
            x = math.cos(x - y - z) * distortion
        if depth > 2:
            z = math.sin(-x - y - z) * distortion
        if depth > 3:
            x = -math.cos(-x + y - z) * distortion
        if depth > 4:
            y = -math.sin(-x + y + z) * distortion
        if depth > 5:
            y = -math.cos(-x + y + z) * distortion
        if depth > 6:
            x = math.cos(x + y + z) * distortion
        if depth > 7:
            z = math.sin(x + y - z) * distortion
        if depth > 8:
            x = -math.cos(-x - y + z) * distortion
        if depth > 9:
            y = -math.sin(x - y + z) * distortion
    if distortion != 0.0:
        k = 2.0 * distortion
        x, y, z = x / k, y / k, z / k
    return (0.5 - x, 0.5 - y, 0.5 - z)


@njit(inline="always")
def _c_remainder(a, b):
    """C's a % b (the sign of a), for b != 0."""
    return a - b * int(a / b)


@njit
def _brick_noise(n):
    n = (n + 1013) & 0x7FFFFFFF
    n = (n >> 13) ^ n
    nn = ((n * ((n * n * 60493 + 19990303) & M32) + 1376312589) & M32) & 0x7FFFFFFF
    return 0.5 * float(np.float32(nn) / np.float32(1073741824.0))


@njit
def brick(p, mortar_size, mortar_smooth, bias, brick_width, row_height, offset_amount, offset_frequency,
          squash_amount, squash_frequency):
    """(tint, mortar) of the Brick texture at p (already scaled)."""
    row = int(math.floor(p[1] / row_height))
    offset = 0.0
    if offset_frequency != 0 and squash_frequency != 0:
        brick_width *= 1.0 if _c_remainder(row, squash_frequency) != 0 else squash_amount
        offset = 0.0 if _c_remainder(row, offset_frequency) != 0 else brick_width * offset_amount
    column = int(math.floor((p[0] + offset) / brick_width))
    x = (p[0] + offset) - brick_width * column
    y = p[1] - row_height * row
    tint = min(max(_brick_noise(((row << 16) + (column & 0xFFFF)) & M32) + bias, 0.0), 1.0)
    nearest = min(min(x, y), min(brick_width - x, row_height - y))
    if nearest >= mortar_size:
        return tint, 0.0
    if mortar_smooth == 0.0:
        return tint, 1.0
    f = (1.0 - nearest / mortar_size) / mortar_smooth
    if f <= 0.0:
        return tint, 0.0
    if f >= 1.0:
        return tint, 1.0
    return tint, 3.0 * f * f - 2.0 * f * f * f
