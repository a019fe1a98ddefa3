"""The world: radiance Le(w) from every direction.

A constant world is sampled uniformly over the sphere. A world whose shader varies with direction
(an HDRI, a sky) is sampled from a map of its luminance over equirectangular cells, laid out as
Cycles' equirectangular projection (u = 0.5 - azimuth / 2 pi, v = 1 - polar angle / pi, so an
unrotated HDRI's texels are the cells), each cell weighted by its solid angle (sin theta). The map
is two CDFs: ``marginal`` (H + 1) over rows of v, ``conditional`` (H, W + 1) over u within each row.
A direction's density in solid angle is p(u, v) / (2 pi^2 sin theta).

The radiance returned with a sample is the row's: exact for a constant world; for a world shader
the caller evaluates the shader along the sampled direction (shade_background.world_radiance).
"""
import math

from ..jit import njit
from ..sample.warp import UNIFORM_SPHERE_PDF, uniform_sphere
from ..shader.texture import environment_uv
from .layout import INF, LE, ZERO3
from .row import col3


@njit(inline="always")
def map_direction(u, v):
    """The direction of map coordinates (u, v): the inverse of the equirectangular environment_uv."""
    phi = math.pi * (1.0 - 2.0 * u)
    theta = math.pi * (1.0 - v)
    s = math.sin(theta)
    return (s * math.cos(phi), s * math.sin(phi), math.cos(theta))


@njit(inline="always")
def _interval(cdf, u):
    """The i with cdf[i] <= u < cdf[i + 1] (cdf ascending from 0 to 1, of len n + 1), skipping empty
    intervals."""
    lo, hi = 0, cdf.shape[0] - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if cdf[mid] <= u:
            lo = mid
        else:
            hi = mid
    return lo


@njit
def pdf(marginal, conditional, d):
    """The solid-angle density of sampling unit direction d (uniform without a map)."""
    if marginal.shape[0] == 0:
        return UNIFORM_SPHERE_PDF
    h, w = conditional.shape[0], conditional.shape[1] - 1
    u, v = environment_uv(0, d)
    i, j = min(int(u * w), w - 1), min(int(v * h), h - 1)
    sin_theta = math.sqrt(d[0] * d[0] + d[1] * d[1])
    p = (marginal[j + 1] - marginal[j]) * (conditional[j, i + 1] - conditional[j, i]) * (w * h)
    return p / (2.0 * math.pi * math.pi * sin_theta) if sin_theta > 0.0 else 0.0


@njit
def sample(rows, k, marginal, conditional, u0, u1):
    if marginal.shape[0] == 0:
        return (uniform_sphere(u0, u1), INF, ZERO3, ZERO3, col3(rows, k, LE), UNIFORM_SPHERE_PDF, False)
    h, w = conditional.shape[0], conditional.shape[1] - 1
    j = _interval(marginal, u1)
    pj = marginal[j + 1] - marginal[j]
    v = (j + min(max((u1 - marginal[j]) / pj, 0.0), 1.0)) / h
    row = conditional[j]
    i = _interval(row, u0)
    pi = row[i + 1] - row[i]
    u = (i + min(max((u0 - row[i]) / pi, 0.0), 1.0)) / w
    d = map_direction(u, v)
    sin_theta = math.sin(math.pi * v)
    if not sin_theta > 0.0:
        return (d, INF, ZERO3, ZERO3, ZERO3, 0.0, False)
    pdf = pj * pi * (w * h) / (2.0 * math.pi * math.pi * sin_theta)
    return (d, INF, ZERO3, ZERO3, col3(rows, k, LE), pdf, False)

