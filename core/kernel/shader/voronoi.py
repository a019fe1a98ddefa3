"""Blender's Voronoi Texture, value for value: one jittered point per lattice cell (lookup3 of the
cell's float bits in 1D, PCG of its integer coordinates in 2D-4D, as Cycles hashes them), searched
over the neighbouring cells for F1, F2, Smooth F1 (Inigo Quilez's smooth minimum, in Cycles' order
of cells), the distance to the nearest edge and the n-sphere radius, under the Euclidean,
Manhattan, Chebychev or Minkowski metric; and the fractal sum over octaves of the Noise Texture's
kind, with Cycles' normalisation.

Points are 4-tuples; a coordinate past the texture's dimension count is 0. 1D keeps its coordinate
in slot 0 internally (Cycles reports it as W)."""
import math

import numpy as np

from ..jit import njit
from .noise import M32, hash_floats, texture_point
from .ops import METRIC, VORONOI

F1, F2, SMOOTH_F1 = VORONOI["F1"], VORONOI["F2"], VORONOI["SMOOTH_F1"]
DISTANCE_TO_EDGE, N_SPHERE_RADIUS = VORONOI["DISTANCE_TO_EDGE"], VORONOI["N_SPHERE_RADIUS"]
EUCLIDEAN, MANHATTAN, CHEBYCHEV = METRIC["EUCLIDEAN"], METRIC["MANHATTAN"], METRIC["CHEBYCHEV"]
_BIG = 3.4028234663852886e38


@njit(inline="always")
def _i32(x):
    return ((x + 0x80000000) & M32) - 0x80000000


@njit
def pcg(n, x, y, z, w):
    """Cycles' hash_pcg{n}d_i on signed 32-bit integers: n values in [0, 2^31)."""
    x, y, z, w = _i32(x * 1664525 + 1013904223), _i32(y * 1664525 + 1013904223), \
        _i32(z * 1664525 + 1013904223), _i32(w * 1664525 + 1013904223)
    for r in range(2):
        if n == 2:
            x = _i32(x + y * 1664525)
            y = _i32(y + x * 1664525)
        elif n == 3:
            x = _i32(x + y * z)
            y = _i32(y + z * x)
            z = _i32(z + x * y)
        else:
            x = _i32(x + y * w)
            y = _i32(y + z * x)
            z = _i32(z + x * y)
            w = _i32(w + y * z)
        if r == 0:
            x, y, z, w = _i32(x ^ (x >> 16)), _i32(y ^ (y >> 16)), _i32(z ^ (z >> 16)), _i32(w ^ (w >> 16))
    return x & 0x7FFFFFFF, y & 0x7FFFFFFF, z & 0x7FFFFFFF, w & 0x7FFFFFFF


@njit(inline="always")
def _unit(h):
    return float(np.float32(h) * np.float32(1.0 / 2147483648.0))


@njit
def _jitter(n, c):
    """The cell's point within it, in [0, 1)^n, before the randomness scale."""
    if n == 1:
        return (hash_floats(1, float(c[0]), 0.0, 0.0, 0.0), 0.0, 0.0, 0.0)
    h = pcg(n, c[0], c[1], c[2], c[3])
    return (_unit(h[0]), _unit(h[1]), _unit(h[2]) if n > 2 else 0.0, _unit(h[3]) if n > 3 else 0.0)


@njit
def _colour(n, c):
    if n == 1:
        x = float(c[0])
        return (hash_floats(1, x, 0.0, 0.0, 0.0), hash_floats(2, x, 1.0, 0.0, 0.0), hash_floats(2, x, 2.0, 0.0, 0.0))
    h = pcg(3 if n < 4 else 4, c[0], c[1], c[2] if n > 2 else 0, c[3])
    return (_unit(h[0]), _unit(h[1]), _unit(h[2]))


@njit(inline="always")
def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3])


@njit(inline="always")
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3])


@njit(inline="always")
def _scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s, a[3] * s)


@njit(inline="always")
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


@njit
def _distance(n, metric, exponent, a, b, bound):
    """The metric's distance from a to b (``bound``: a cheaper value of the same order, for the
    nearest-point search: squared Euclidean, Minkowski without its root)."""
    d = _sub(a, b)
    if n == 1:
        return abs(d[0])
    if metric == EUCLIDEAN:
        s = _dot(d, d)
        return s if bound else math.sqrt(s)
    if metric == MANHATTAN:
        return abs(d[0]) + abs(d[1]) + abs(d[2]) + abs(d[3])
    if metric == CHEBYCHEV:
        return max(max(abs(d[0]), abs(d[1])), max(abs(d[2]), abs(d[3])))
    s = 0.0
    for k in range(n):
        s += abs(d[k]) ** exponent
    return s if bound else s ** (1.0 / exponent)


@njit(inline="always")
def _offset(n, idx, radius):
    """Offset number idx of the (2 radius + 1)^n neighbourhood, the first axis varying fastest."""
    side = 2 * radius + 1
    o0 = idx % side - radius
    o1 = (idx // side) % side - radius if n > 1 else 0
    o2 = (idx // (side * side)) % side - radius if n > 2 else 0
    o3 = (idx // (side * side * side)) % side - radius if n > 3 else 0
    return (o0, o1, o2, o3)


@njit(inline="always")
def _floor(p):
    f = (math.floor(p[0]), math.floor(p[1]), math.floor(p[2]), math.floor(p[3]))
    return f, (int(f[0]), int(f[1]), int(f[2]), int(f[3]))


@njit(inline="always")
def _point(n, cell, o, randomness):
    c = (cell[0] + o[0], cell[1] + o[1], cell[2] + o[2], cell[3] + o[3])
    j = _jitter(n, c)
    return (o[0] + j[0] * randomness, o[1] + j[1] * randomness, o[2] + j[2] * randomness,
            o[3] + j[3] * randomness), c


@njit(inline="always")
def _first(n, x):
    """x in the first n slots, 0 in the others."""
    return (x, x if n > 1 else 0.0, x if n > 2 else 0.0, x if n > 3 else 0.0)


@njit
def _features(n, feature, metric, exponent, randomness, smoothness, p):
    """One octave at p: (distance, colour, position) of F1, F2 or Smooth F1."""
    cf, cell = _floor(p)
    local = _sub(p, cf)
    if feature == SMOOTH_F1:
        dist, col, pos, h = 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), -1.0
        for idx in range(5 ** n):
            point, c = _point(n, cell, _offset(n, idx, 2), randomness)
            d = _distance(n, metric, exponent, point, local, False)
            if h == -1.0:
                h = 1.0
            else:
                t = min(max(0.5 + 0.5 * (dist - d) / smoothness, 0.0), 1.0)
                h = t * t * (3.0 - 2.0 * t)
            correction = smoothness * h * (1.0 - h)
            dist = (1.0 - h) * dist + h * d - correction
            correction /= 1.0 + 3.0 * smoothness
            cc = _colour(n, c)
            col = ((1.0 - h) * col[0] + h * cc[0] - correction, (1.0 - h) * col[1] + h * cc[1] - correction,
                   (1.0 - h) * col[2] + h * cc[2] - correction)
            pos = _sub(_add(_scale(pos, 1.0 - h), _scale(point, h)), _first(n, correction))
        return dist, col, _add(cf, pos)
    d1, d2 = _BIG, _BIG
    p1 = p2 = (0.0, 0.0, 0.0, 0.0)
    c1 = c2 = cell
    for idx in range(3 ** n):
        point, c = _point(n, cell, _offset(n, idx, 1), randomness)
        d = _distance(n, metric, exponent, point, local, feature == F1)
        if d < d1:
            d2, p2, c2 = d1, p1, c1
            d1, p1, c1 = d, point, c
        elif d < d2:
            d2, p2, c2 = d, point, c
    if feature == F1:
        return _distance(n, metric, exponent, p1, local, False), _colour(n, c1), _add(p1, cf)
    return d2, _colour(n, c2), _add(p2, cf)


@njit
def _edge_distance(n, randomness, p):
    cf, cell = _floor(p)
    local = _sub(p, cf)
    if n == 1:
        mid = hash_floats(1, cf[0], 0.0, 0.0, 0.0) * randomness
        left = -1.0 + hash_floats(1, cf[0] - 1.0, 0.0, 0.0, 0.0) * randomness
        right = 1.0 + hash_floats(1, cf[0] + 1.0, 0.0, 0.0, 0.0) * randomness
        return min(abs((mid + left) / 2.0 - local[0]), abs((mid + right) / 2.0 - local[0]))
    closest, best = (0.0, 0.0, 0.0, 0.0), _BIG
    for idx in range(3 ** n):
        point, _ = _point(n, cell, _offset(n, idx, 1), randomness)
        v = _sub(point, local)
        if _dot(v, v) < best:
            best, closest = _dot(v, v), v
    best = _BIG
    for idx in range(3 ** n):
        point, _ = _point(n, cell, _offset(n, idx, 1), randomness)
        v = _sub(point, local)
        perpendicular = _sub(v, closest)
        length2 = _dot(perpendicular, perpendicular)
        if length2 > 0.0001:
            best = min(best, _dot(_scale(_add(closest, v), 0.5), perpendicular) / math.sqrt(length2))
    return best


@njit
def _sphere_radius(n, randomness, p):
    cf, cell = _floor(p)
    local = _sub(p, cf)
    closest, closest_offset, best = (0.0, 0.0, 0.0, 0.0), (0, 0, 0, 0), _BIG
    for idx in range(3 ** n):
        o = _offset(n, idx, 1)
        point, _ = _point(n, cell, o, randomness)
        d = _sub(point, local)
        d = abs(d[0]) if n == 1 else _dot(d, d)
        if d < best:
            best, closest, closest_offset = d, point, o
    best, other = _BIG, (0.0, 0.0, 0.0, 0.0)
    for idx in range(3 ** n):
        o = _offset(n, idx, 1)
        if o[0] == 0 and o[1] == 0 and o[2] == 0 and o[3] == 0:
            continue
        point, _ = _point(n, cell, (o[0] + closest_offset[0], o[1] + closest_offset[1], o[2] + closest_offset[2],
                                    o[3] + closest_offset[3]), randomness)
        d = _sub(closest, point)
        d = abs(d[0]) if n == 1 else _dot(d, d)
        if d < best:
            best, other = d, point
    d = _sub(other, closest)
    return math.sqrt(_dot(d, d)) / 2.0


@njit
def voronoi_texture(n, feature, metric, normalize, vector, w, scale, detail, roughness, lacunarity, smoothness,
                    exponent, randomness):
    """(distance, colour, position (3), W, radius) of the Voronoi Texture for n dimensions."""
    detail = min(max(detail, 0.0), 15.0)
    roughness = min(max(roughness, 0.0), 1.0)
    randomness = min(max(randomness, 0.0), 1.0)
    smoothness = min(max(smoothness / 2.0, 0.0), 0.5)
    p = texture_point(n, vector, w, scale)
    zero = detail == 0.0 or roughness == 0.0
    octaves = int(math.ceil(detail)) + 1
    remainder = detail - math.floor(detail)
    half = 0.5 + 0.5 * randomness
    if feature == N_SPHERE_RADIUS:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, _sphere_radius(n, randomness, p)
    if feature == DISTANCE_TO_EDGE:
        amplitude, max_amplitude, octave_scale, dist = 1.0, half, 1.0, 8.0
        for i in range(octaves):
            d = _edge_distance(n, randomness, _scale(p, octave_scale))
            if zero:
                dist = d
                break
            if i <= detail:
                max_amplitude = (1.0 - amplitude) * max_amplitude + amplitude * half / octave_scale
                dist = (1.0 - amplitude) * dist + amplitude * min(dist, d / octave_scale)
                octave_scale *= lacunarity
                amplitude *= roughness
            elif remainder != 0.0:
                lerp_amplitude = (1.0 - amplitude) * max_amplitude + amplitude * half / octave_scale
                max_amplitude = (1.0 - remainder) * max_amplitude + remainder * lerp_amplitude
                lerp_distance = (1.0 - amplitude) * dist + amplitude * min(dist, d / octave_scale)
                dist = (1.0 - remainder) * dist + remainder * min(dist, lerp_distance)
        if normalize:
            dist /= max_amplitude
        return dist, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, 0.0
    if feature == SMOOTH_F1 and smoothness == 0.0:
        feature = F1
    max_distance = _distance(n, metric, exponent, (0.0, 0.0, 0.0, 0.0), _first(n, half), False) * (2.0 if feature == F2
                                                                                             else 1.0)
    amplitude, max_amplitude, octave_scale = 1.0, 0.0, 1.0
    dist, col, pos = 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)
    for i in range(octaves):
        d, c, q = _features(n, feature, metric, exponent, randomness, smoothness, _scale(p, octave_scale))
        if zero:
            max_amplitude, dist, col, pos = 1.0, d, c, q
            break
        if i <= detail:
            max_amplitude += amplitude
            dist += d * amplitude
            col = (col[0] + c[0] * amplitude, col[1] + c[1] * amplitude, col[2] + c[2] * amplitude)
            pos = _add(_scale(pos, 1.0 - amplitude), _scale(q, amplitude / octave_scale))
            octave_scale *= lacunarity
            amplitude *= roughness
        elif remainder != 0.0:
            max_amplitude = (1.0 - remainder) * max_amplitude + remainder * (max_amplitude + amplitude)
            dist = (1.0 - remainder) * dist + remainder * (dist + d * amplitude)
            col = ((1.0 - remainder) * col[0] + remainder * (col[0] + c[0] * amplitude),
                   (1.0 - remainder) * col[1] + remainder * (col[1] + c[1] * amplitude),
                   (1.0 - remainder) * col[2] + remainder * (col[2] + c[2] * amplitude))
            mixed = _add(_scale(pos, 1.0 - amplitude), _scale(q, amplitude / octave_scale))
            pos = _add(_scale(pos, 1.0 - remainder), _scale(mixed, remainder))
    if normalize:
        dist /= max_amplitude * max_distance
        col = (col[0] / max_amplitude, col[1] / max_amplitude, col[2] / max_amplitude)
    pos = _scale(pos, 1.0 / scale) if scale != 0.0 else (0.0, 0.0, 0.0, 0.0)
    if n == 1:
        return dist, col, (0.0, 0.0, 0.0), pos[0], 0.0
    return dist, col, (pos[0], pos[1], pos[2]), pos[3], 0.0
