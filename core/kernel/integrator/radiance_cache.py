"""Radiosity's solved patches read at a ray hit (core/radiosity): the flat value of the patch side
hit, or the value interpolated from the patch grid's vertices (SMOOTH). Patches follow
core/radiosity/patches.py: triangle ``prim`` is cut into m x m sub-triangles of its (u, v) grid."""
import math

from ..jit import njit
from .params import TERMINAL_FLAT


@njit(inline="always")
def _cell(m, u, v):
    x, y = u * m, v * m
    j = min(max(int(math.floor(y)), 0), m - 1)
    i = min(max(int(math.floor(x)), 0), m - 1 - j)
    fx, fy = x - i, y - j
    return i, j, fx, fy, (fx + fy > 1.0) and (i + j <= m - 2)


@njit(inline="always")
def _vertex(i, j, m):
    return j * (m + 1) - j * (j - 1) // 2 + i


@njit
def lookup(cache, kind, prim, u, v, back, out):
    """Write the values (C,) of the side of prim that the ray hits (``back``: against the geometric
    normal) at barycentrics (u, v) into out."""
    m = cache.m[prim]
    i, j, fx, fy, upper = _cell(m, u, v)
    side = 1 if back else 0
    if kind == TERMINAL_FLAT:
        local = (m * (m + 1) // 2 + j * (m - 1) - j * (j - 1) // 2 + i) if upper else (j * m - j * (j - 1) // 2 + i)
        row = 2 * (cache.offset[prim] + local) + side
        for c in range(out.shape[0]):
            out[c] = cache.values[row, c]
        return
    if upper:
        k0, k1, k2 = _vertex(i + 1, j, m), _vertex(i + 1, j + 1, m), _vertex(i, j + 1, m)
        w0, w1, w2 = 1.0 - fy, fx + fy - 1.0, 1.0 - fx
    else:
        k0, k1, k2 = _vertex(i, j, m), _vertex(i + 1, j, m), _vertex(i, j + 1, m)
        w0, w1, w2 = 1.0 - fx - fy, fx, fy
    w0, w1, w2 = min(max(w0, 0.0), 1.0), min(max(w1, 0.0), 1.0), min(max(w2, 0.0), 1.0)
    norm = 1.0 / max(w0 + w1 + w2, 1e-300)
    base = cache.vertex_offset[prim]
    a, b, c3 = cache.vertex[base + k0], cache.vertex[base + k1], cache.vertex[base + k2]
    for c in range(out.shape[0]):
        out[c] = (w0 * cache.value[a, side, c] + w1 * cache.value[b, side, c] + w2 * cache.value[c3, side, c]) * norm
