"""The random sampler: a counter-based hash, uniform and independent per dimension; a scalar kernel."""
from ..jit import njit
from .hash import hash_step, to_unit


@njit
def random_2d_pixel(pixel_hash, sample_index, dimension):
    """Pair ``dimension`` is the 1D dimensions 2 dimension and 2 dimension + 1; ``pixel_hash`` the hash
    of (seed, pixel key) (sampler.pixel_hash)."""
    h = hash_step(pixel_hash, sample_index)
    return to_unit(hash_step(h, 2 * dimension)), to_unit(hash_step(h, 2 * dimension + 1))
