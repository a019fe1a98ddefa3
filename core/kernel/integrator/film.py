"""The film stage: a path's sample added to its pixel (core/film.py holds the film's arrays: sums and
sums of squares, the bounce terms, the AOVs). A launch sums one pixel's samples in sample order in a
scratch block and adds the block to the film once, so a film is the sum of its calls' pixel sums
whatever the thread count or launch size, and films of consecutive sample ranges merge to the same
numbers. A sample that is not finite is counted and dropped, never spread into the film.

The block (``pixel_block``) holds, by row: the radiance, its bounce terms and light groups (as ``L``), the sum of
squares, the normal and albedo AOVs, (depth, samples, AOV samples), (samples dropped, closest-hit
rays, shadow rays) and (alpha, samples with a negative component, 0).
"""
import math

import numpy as np

from ..jit import njit


def pixel_block(radiance_rows):
    return np.zeros((radiance_rows + 6, 3))


@njit(inline="always")
def _rows(block):
    return block.shape[0] - 6


@njit
def add_sample(block, L, alpha, rays, shadow_rays):
    n = _rows(block)
    block[n + 3, 1] += 1.0
    block[n + 5, 0] += alpha
    block[n + 4, 1] += rays
    block[n + 4, 2] += shadow_rays
    for r in range(L.shape[0]):
        for c in range(3):
            if not math.isfinite(L[r, c]):
                block[n + 4, 0] += 1.0
                return
    if L[0, 0] < 0.0 or L[0, 1] < 0.0 or L[0, 2] < 0.0:
        block[n + 5, 1] += 1.0
    for r in range(L.shape[0]):
        for c in range(3):
            block[r, c] += L[r, c]
    for c in range(3):
        block[n, c] += L[0, c] * L[0, c]


@njit
def add_aovs(block, depth, normal, albedo):
    n = _rows(block)
    block[n + 3, 0] += depth
    block[n + 3, 2] += 1.0
    for c in range(3):
        block[n + 1, c] += normal[c]
        block[n + 2, c] += albedo[c]


@njit
def write_pixel(film, i, block):
    """Add pixel i's block to the film."""
    n = _rows(block)
    for c in range(3):
        film.sum[i, c] += block[0, c]
        film.sum_sq[i, c] += block[n, c]
        film.normal[i, c] += block[n + 1, c]
        film.albedo[i, c] += block[n + 2, c]
    for r in range(1, n):
        for c in range(3):
            film.pass_sum[r - 1, i, c] += block[r, c]
    film.depth[i, 0] += block[n + 3, 0]
    film.count[i] += block[n + 3, 1]
    film.aov_count[i] += block[n + 3, 2]
    film.alpha[i] += block[n + 5, 0]
    film.nonfinite[i] += np.int64(block[n + 4, 0])
    film.negative[i] += np.int64(block[n + 5, 1])
    film.rays[i, 0] += np.int64(block[n + 4, 1])
    film.rays[i, 1] += np.int64(block[n + 4, 2])
