"""Blender's noise, value for value: Bob Jenkins' lookup3 hash of lattice cells and of float bits,
Perlin gradient noise in 1-4 dimensions with Cycles' gradient sets and output scales, the five
fractal sums of the Noise Texture (fBM, multifractal, hybrid and ridged multifractal, heterogeneous
terrain) with distortion and the colour channels' seed offsets, and White Noise.

Hashes are exact (32-bit unsigned arithmetic in int64, masked); a float is hashed by its float32 bits,
as Cycles does. The rest is float64 where Cycles uses float32: the same pattern to ~1e-7."""
import math

import numpy as np

from ..jit import njit
from .ops import NOISE

M32 = 0xFFFFFFFF
SEED = 0xDEADBEEF
NOISE_MULTIFRACTAL, NOISE_FBM, NOISE_HYBRID, NOISE_RIDGED = (NOISE["MULTIFRACTAL"], NOISE["FBM"],
                                                        NOISE["HYBRID_MULTIFRACTAL"], NOISE["RIDGED_MULTIFRACTAL"])
_SCALE = (0.0, 0.25, 0.6616, 0.9820, 0.8344)       # Perlin's output to about [-1, 1], per dimension


@njit(inline="always")
def _rot(x, k):
    return ((x << k) | (x >> (32 - k))) & M32


@njit(inline="always")
def _final(a, b, c):
    c ^= b
    c = (c - _rot(b, 14)) & M32
    a ^= c
    a = (a - _rot(c, 11)) & M32
    b ^= a
    b = (b - _rot(a, 25)) & M32
    c ^= b
    c = (c - _rot(b, 16)) & M32
    a ^= c
    a = (a - _rot(c, 4)) & M32
    b ^= a
    b = (b - _rot(a, 14)) & M32
    c ^= b
    c = (c - _rot(b, 24)) & M32
    return c


@njit(inline="always")
def _mix(a, b, c):
    a = ((a - c) & M32) ^ _rot(c, 4)
    c = (c + b) & M32
    b = ((b - a) & M32) ^ _rot(a, 6)
    a = (a + c) & M32
    c = ((c - b) & M32) ^ _rot(b, 8)
    b = (b + a) & M32
    a = ((a - c) & M32) ^ _rot(c, 16)
    c = (c + b) & M32
    b = ((b - a) & M32) ^ _rot(a, 19)
    a = (a + c) & M32
    c = ((c - b) & M32) ^ _rot(b, 4)
    b = (b + a) & M32
    return a, b, c


@njit
def hash_uint(n, k0, k1, k2, k3):
    """lookup3 of the first n of (k0, k1, k2, k3), each taken as an unsigned 32-bit integer."""
    a = b = c = (SEED + (n << 2) + 13) & M32
    k0, k1, k2, k3 = k0 & M32, k1 & M32, k2 & M32, k3 & M32
    if n == 1:
        a = (a + k0) & M32
    elif n == 2:
        b = (b + k1) & M32
        a = (a + k0) & M32
    elif n == 3:
        c = (c + k2) & M32
        b = (b + k1) & M32
        a = (a + k0) & M32
    else:
        a, b, c = (a + k0) & M32, (b + k1) & M32, (c + k2) & M32
        a, b, c = _mix(a, b, c)
        a = (a + k3) & M32
    return _final(a, b, c)


@njit(inline="always")
def _unit_float(h):
    """Cycles' uint_to_float_incl, in float32 as it computes it."""
    return float(np.float32(h) * np.float32(1.0 / 4294967296.0))


@njit
def float_bits(x):
    """The bits of float32(x) as an unsigned integer (__float_as_uint)."""
    f = float(np.float32(x))
    sign = 0x80000000 if math.copysign(1.0, f) < 0.0 else 0
    f = abs(f)
    if f == 0.0:
        return sign
    if math.isinf(f):
        return sign | 0x7F800000
    if math.isnan(f):
        return 0x7FC00000
    m, e = math.frexp(f)                     # f = m 2^e, 0.5 <= m < 1
    exponent = e + 126
    if exponent <= 0:                        # subnormal: multiples of 2^-149
        return sign | int(round(f * 2.0 ** 149))
    return sign | (exponent << 23) | int((2.0 * m - 1.0) * 8388608.0)


@njit
def hash_floats(n, x0, x1, x2, x3):
    """hash_float{n}_to_float: a float in [0, 1] from the float32 bits of n floats."""
    return _unit_float(hash_uint(n, float_bits(x0), float_bits(x1), float_bits(x2), float_bits(x3)))


@njit(inline="always")
def _fade(t):
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


@njit(inline="always")
def _flip(v, bit):
    return -v if bit else v


@njit
def _grad(n, h, x, y, z, w):
    if n == 1:
        h &= 15
        return _flip(1.0 + (h & 7), h & 8) * x
    if n == 2:
        h &= 7
        u, v = (x, y) if h < 4 else (y, x)
        return _flip(u, h & 1) + _flip(2.0 * v, h & 2)
    if n == 3:
        h &= 15
        u = x if h < 8 else y
        v = y if h < 4 else (x if h == 12 or h == 14 else z)
        return _flip(u, h & 1) + _flip(v, h & 2)
    h &= 31
    u = x if h < 24 else y
    v = y if h < 16 else z
    s = z if h < 8 else w
    return _flip(u, h & 1) + _flip(v, h & 2) + _flip(s, h & 4)


@njit
def perlin(n, x, y, z, w):
    """Perlin noise of the first n coordinates: gradients at the 2^n corners of the lattice cell,
    blended by the quintic fade."""
    fx, fy, fz, fw = math.floor(x), math.floor(y), math.floor(z), math.floor(w)
    cx, cy, cz, cw = int(fx), int(fy), int(fz), int(fw)
    tx, ty, tz, tw = x - fx, y - fy, z - fz, w - fw
    ux, uy, uz, uw = _fade(tx), _fade(ty), _fade(tz), _fade(tw)
    total = 0.0
    for corner in range(1 << n):
        bx, by, bz, bw = corner & 1, (corner >> 1) & 1, (corner >> 2) & 1, (corner >> 3) & 1
        h = hash_uint(n, cx + bx, cy + by, cz + bz, cw + bw)
        g = _grad(n, h, tx - bx, ty - by, tz - bz, tw - bw)
        weight = ux if bx else 1.0 - ux
        if n > 1:
            weight *= uy if by else 1.0 - uy
        if n > 2:
            weight *= uz if bz else 1.0 - uz
        if n > 3:
            weight *= uw if bw else 1.0 - uw
        total += weight * g
    return total


@njit(inline="always")
def _wrap(p):
    """Cycles repeats the noise every 100000 (and shifts it by half a cell beyond 1e6)."""
    return np.fmod(p, 100000.0) + (0.5 if abs(p) >= 1000000.0 else 0.0)


@njit
def snoise(n, x, y, z, w):
    """Signed noise in about [-1, 1]."""
    return _SCALE[n] * perlin(n, _wrap(x), _wrap(y), _wrap(z), _wrap(w))


@njit
def _fbm(n, p, detail, roughness, lacunarity, normalize):
    fscale, amp, maxamp, total = 1.0, 1.0, 0.0, 0.0
    for _ in range(int(detail) + 1):
        total += snoise(n, fscale * p[0], fscale * p[1], fscale * p[2], fscale * p[3]) * amp
        maxamp += amp
        amp *= roughness
        fscale *= lacunarity
    rmd = detail - math.floor(detail)
    if rmd != 0.0:
        total2 = total + snoise(n, fscale * p[0], fscale * p[1], fscale * p[2], fscale * p[3]) * amp
        if normalize:
            return (1.0 - rmd) * (0.5 * total / maxamp + 0.5) + rmd * (0.5 * total2 / (maxamp + amp) + 0.5)
        return (1.0 - rmd) * total + rmd * total2
    return 0.5 * total / maxamp + 0.5 if normalize else total


@njit(inline="always")
def _scaled(p, s):
    return (p[0] * s, p[1] * s, p[2] * s, p[3] * s)


@njit
def _multifractal(n, p, detail, roughness, lacunarity):
    value, pwr = 1.0, 1.0
    for _ in range(int(detail) + 1):
        value *= pwr * snoise(n, p[0], p[1], p[2], p[3]) + 1.0
        pwr *= roughness
        p = _scaled(p, lacunarity)
    rmd = detail - math.floor(detail)
    if rmd != 0.0:
        value *= rmd * pwr * snoise(n, p[0], p[1], p[2], p[3]) + 1.0
    return value


@njit
def _hetero_terrain(n, p, detail, roughness, lacunarity, offset):
    pwr = roughness
    value = offset + snoise(n, p[0], p[1], p[2], p[3])
    p = _scaled(p, lacunarity)
    for _ in range(1, int(detail) + 1):
        value += (snoise(n, p[0], p[1], p[2], p[3]) + offset) * pwr * value
        pwr *= roughness
        p = _scaled(p, lacunarity)
    rmd = detail - math.floor(detail)
    if rmd != 0.0:
        value += rmd * (snoise(n, p[0], p[1], p[2], p[3]) + offset) * pwr * value
    return value


@njit
def _hybrid_multifractal(n, p, detail, roughness, lacunarity, offset, gain):
    pwr, value, weight = 1.0, 0.0, 1.0
    i = 0
    while weight > 0.001 and i <= int(detail):
        weight = min(weight, 1.0)
        signal = (snoise(n, p[0], p[1], p[2], p[3]) + offset) * pwr
        pwr *= roughness
        value += weight * signal
        weight *= gain * signal
        p = _scaled(p, lacunarity)
        i += 1
    rmd = detail - math.floor(detail)
    if rmd != 0.0 and weight > 0.001:
        weight = min(weight, 1.0)
        value += rmd * weight * (snoise(n, p[0], p[1], p[2], p[3]) + offset) * pwr
    return value


@njit
def _ridged_multifractal(n, p, detail, roughness, lacunarity, offset, gain):
    pwr = roughness
    signal = offset - abs(snoise(n, p[0], p[1], p[2], p[3]))
    signal *= signal
    value = signal
    for _ in range(1, int(detail) + 1):
        p = _scaled(p, lacunarity)
        weight = min(max(signal * gain, 0.0), 1.0)
        signal = offset - abs(snoise(n, p[0], p[1], p[2], p[3]))
        signal = signal * signal * weight
        value += signal * pwr
        pwr *= roughness
    return value


@njit
def fractal(kind, n, p, detail, roughness, lacunarity, offset, gain, normalize):
    if kind == NOISE_FBM:
        return _fbm(n, p, detail, roughness, lacunarity, normalize)
    if kind == NOISE_MULTIFRACTAL:
        return _multifractal(n, p, detail, roughness, lacunarity)
    if kind == NOISE_HYBRID:
        return _hybrid_multifractal(n, p, detail, roughness, lacunarity, offset, gain)
    if kind == NOISE_RIDGED:
        return _ridged_multifractal(n, p, detail, roughness, lacunarity, offset, gain)
    return _hetero_terrain(n, p, detail, roughness, lacunarity, offset)


@njit
def _offset(n, seed, k):
    """Component k of the seed offset in [100, 200] that decorrelates distortion and colour."""
    if n == 1:
        return 100.0 + hash_floats(1, seed, 0.0, 0.0, 0.0) * 100.0
    return 100.0 + hash_floats(2, seed, float(k), 0.0, 0.0) * 100.0


@njit
def _shifted(n, p, seed):
    return (p[0] + _offset(n, seed, 0), p[1] + (_offset(n, seed, 1) if n > 1 else 0.0),
            p[2] + (_offset(n, seed, 2) if n > 2 else 0.0), p[3] + (_offset(n, seed, 3) if n > 3 else 0.0))


@njit(inline="always")
def texture_point(n, vector, w, scale):
    """The point an n-dimensional texture reads: W for 1D, (x, y) for 2D, (x, y, z) for 3D, (x, y, z,
    W) for 4D, all times the scale; 0 in the slots past n."""
    if n == 1:
        return (w * scale, 0.0, 0.0, 0.0)
    if n == 4:
        return (vector[0] * scale, vector[1] * scale, vector[2] * scale, w * scale)
    return (vector[0] * scale, vector[1] * scale, vector[2] * scale if n == 3 else 0.0, 0.0)


@njit
def _distortion(n, p, k, amount):
    """Coordinate k's displacement: noise seeded by k (0 beyond the n dimensions)."""
    if k >= n:
        return 0.0
    q = _shifted(n, p, float(k))
    return snoise(n, q[0], q[1], q[2], q[3]) * amount


@njit
def noise_texture(n, kind, normalize, color, vector, w, scale, detail, roughness, lacunarity, offset, gain,
                  distortion):
    """The Noise Texture: (Fac, Color) at ``vector`` (and W) for n dimensions; Color only where
    ``color`` (else (Fac, 0, 0))."""
    detail = min(max(detail, 0.0), 15.0)
    roughness = max(roughness, 0.0)
    p = texture_point(n, vector, w, scale)
    if distortion != 0.0:
        p = (p[0] + _distortion(n, p, 0, distortion), p[1] + _distortion(n, p, 1, distortion),
             p[2] + _distortion(n, p, 2, distortion), p[3] + _distortion(n, p, 3, distortion))
    fac = fractal(kind, n, p, detail, roughness, lacunarity, offset, gain, normalize)
    if not color:
        return fac, (fac, 0.0, 0.0)
    first = 1.0 if n == 1 else float(n)            # the colour channels' seeds follow distortion's
    g = fractal(kind, n, _shifted(n, p, first), detail, roughness, lacunarity, offset, gain, normalize)
    b = fractal(kind, n, _shifted(n, p, first + 1.0), detail, roughness, lacunarity, offset, gain, normalize)
    return fac, (fac, g, b)


@njit
def white_noise(n, vector, w):
    """White Noise: (Value, Color) hashed from the float32 bits of the input."""
    x, y, z = vector
    if n == 1:
        return (hash_floats(1, w, 0.0, 0.0, 0.0),
                (hash_floats(1, w, 0.0, 0.0, 0.0), hash_floats(2, w, 1.0, 0.0, 0.0), hash_floats(2, w, 2.0, 0.0, 0.0)))
    if n == 2:
        v = hash_floats(2, x, y, 0.0, 0.0)
        return v, (v, hash_floats(3, x, y, 1.0, 0.0), hash_floats(3, x, y, 2.0, 0.0))
    if n == 3:
        v = hash_floats(3, x, y, z, 0.0)
        return v, (v, hash_floats(4, x, y, z, 1.0), hash_floats(4, x, y, z, 2.0))
    v = hash_floats(4, x, y, z, w)
    return v, (v, hash_floats(4, z, x, w, y), hash_floats(4, w, z, y, x))
