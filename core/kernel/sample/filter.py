"""Pixel filter importance sampling: u -> offset from the pixel centre by inverting a tabulated CDF.

The table is built host-side (``film.PixelFilter.table``): ``inverse``, the inverse CDF at equal
steps of u; ``cdf`` increasing from 0 to 1 at the offsets ``x``, the filter's 1D CDF (the 2D filter
is separable, so x and y are drawn independently); and ``guide``, for each of G equal steps of u the
last entry whose CDF lies below the step's start, so that a lookup searches a few entries near u
instead of the whole table.

Between the inverse table's first and last cells the offset is read from it, linear in u: one
multiply and two loads, where the search took a tenth of the megakernel's own samples on the
Cornell box (perf). In the two end cells, where the filter's density falls to nothing and a straight
line in u would spread their samples over the whole tail (as Cycles' 1024-entry table does), the
tabulated CDF is inverted by search, with np.interp's arithmetic.
"""
from ..jit import njit


@njit(inline="always")
def filter_offset(u, table):
    """The offset x with CDF(x) = u."""
    inverse, cdf, x, guide = table
    n = len(inverse) - 1
    t = u * n
    if t >= 1.0 and t < n - 1:
        i = int(t)
        return inverse[i] + (t - i) * (inverse[i + 1] - inverse[i])
    return _inverted_cdf(u, cdf, x, guide)


@njit(inline="always")
def _inverted_cdf(u, cdf, x, guide):
    """The tabulated CDF's inverse at u, linear between table entries; x[0] below cdf[0], x[-1] from
    cdf[-1] on."""
    last = len(cdf) - 1
    if u != u:
        return u
    if u < cdf[0]:
        return x[0]
    if u >= cdf[last]:
        return x[last]
    g = len(guide) - 1
    k = min(max(int(u * g), 0), g - 1)
    lo = guide[k]                    # cdf[lo] <= u < cdf[lo + n]; a select, not a branch, per halving
    n = min(guide[k + 1] + 1, last) - lo
    while n > 1:
        half = n >> 1
        lo = lo + half if cdf[lo + half] <= u else lo
        n -= half
    if cdf[lo] == u:
        return x[lo]
    return (x[lo + 1] - x[lo]) / (cdf[lo + 1] - cdf[lo]) * (u - cdf[lo]) + x[lo]


@njit
def filter_sample_batch(u, table, out):
    """out[i] = filter_offset(u[i]) over flat arrays (both offsets of a pixel sample, interleaved)."""
    for i in range(len(u)):
        out[i] = filter_offset(u[i], table)
