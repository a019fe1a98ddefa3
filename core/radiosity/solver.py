"""The radiosity system L = E + rho F L, solved by Gauss-Seidel gathering.

In radiance units (B = pi L for a Lambertian side): E is a side's emission plus
the light its lamps reflect, rho its albedo, F the form factors. Rows are
gathered in blocks, each block using the radiances the earlier blocks of the
same sweep just updated (block Gauss-Seidel; with one row per block it is
plain Gauss-Seidel). The sweep stops when the largest residual
|E + rho F L - L| falls below ``tolerance`` times the largest radiance.
"""
from dataclasses import dataclass

import numpy as np

_BLOCK = 512


@dataclass
class Solution:
    radiance: np.ndarray     # (sides, 3)
    iterations: int
    residual: float          # relative to the largest radiance
    converged: bool


def gather(ff, rows, lo, hi, radiance):
    """(F L) for rows lo..hi-1; ``rows`` is ff.row_of_entries."""
    a, b = ff.indptr[lo], ff.indptr[hi]
    vals = ff.data[a:b, None] * radiance[ff.indices[a:b]]
    r = rows[a:b] - lo
    return np.stack([np.bincount(r, weights=vals[:, c], minlength=hi - lo) for c in range(radiance.shape[1])], 1)


def residual(ff, emitted, albedo, radiance):
    """max |E + rho F L - L| / max L."""
    rows = ff.row_of_entries
    r = emitted + albedo * gather(ff, rows, 0, ff.sides, radiance) - radiance
    scale = max(float(np.abs(radiance).max()) if radiance.size else 0.0, 1e-300)
    return float(np.abs(r).max()) / scale if r.size else 0.0


def gauss_seidel(ff, emitted, albedo, tolerance=1e-4, max_iterations=1000, tick=None):
    rows = ff.row_of_entries
    radiance = emitted.copy()
    n = ff.sides
    res = residual(ff, emitted, albedo, radiance)
    it = 0
    while res > tolerance and it < max_iterations:
        for lo in range(0, n, _BLOCK):
            hi = min(lo + _BLOCK, n)
            radiance[lo:hi] = emitted[lo:hi] + albedo[lo:hi] * gather(ff, rows, lo, hi, radiance)
        it += 1
        res = residual(ff, emitted, albedo, radiance)
        if tick is not None:
            # Progress as the residual's decades towards the tolerance.
            tick(min(np.log(max(res, 1e-300)) / np.log(max(tolerance, 1e-300)), 1.0))
    return Solution(radiance, it, res, res <= tolerance)
