"""The sampler a render chose, as a kind tag: ``sample_2d(kind, ...)`` for kernels, and its batch form.

Both samplers are pure functions of (seed, pixel key, sample index, dimension pair), so an image
is bit-identical for a seed whatever the order in which paths are traced.

The megakernel traces all the samples of a pixel in a row, so it keeps the pixel's numbers that do
not depend on the sample in a per-thread row, ``pixel_keys``: the pixel's hash, and the Sobol
scramble keys of each pair the first time a path of the pixel draws it (five of the seven 32-bit
hashes a Sobol pair costs).
"""
import numpy as np

from ..jit import njit
from .hash import GOLDEN, hash_step
from .random import random_2d_pixel
from .sobol import sobol_2d_keyed, sobol_2d_pixel, sobol_keys

SOBOL, RANDOM = 0, 1
KINDS = {"sobol": SOBOL, "random": RANDOM}

KEPT_PAIRS = 72                 # pairs whose keys a pixel keeps (the defaults, 12 bounces and 8 transparent, use 65)
_HASH, _KEPT, _KEYS = 0, 1, 1 + KEPT_PAIRS      # the row: hash, a flag per pair, then three keys per pair
_NO, _YES = np.uint64(0), np.uint64(1)


def pixel_keys():
    """A thread's row for ``begin_pixel``."""
    return np.zeros(_KEYS + 3 * KEPT_PAIRS, np.uint64)


@njit
def pixel_hash(seed, pixel_key):
    """What every number of one pixel starts from."""
    return hash_step(hash_step(GOLDEN, seed), pixel_key)


@njit
def begin_pixel(keys, seed, pixel_key):
    """Make ``keys`` (pixel_keys) the row of pixel ``pixel_key``; no pair's keys kept yet."""
    keys[_HASH] = pixel_hash(seed, pixel_key)
    keys[_KEPT:_KEYS] = _NO


@njit
def _sample_2d_hashed(kind, pixel, sample_index, dimension):
    if kind == RANDOM:
        return random_2d_pixel(pixel, sample_index, dimension)
    return sobol_2d_pixel(pixel, sample_index, dimension)


@njit(inline="always")      # out of line, the call cost more than the keys it kept (16 of 43 ns a pair)
def sample_2d_pixel(kind, keys, sample_index, dimension):
    """(u0, u1) in [0, 1)^2 of dimension pair ``dimension`` in the pixel whose row is ``keys`` (begin_pixel)."""
    if kind == RANDOM or dimension >= KEPT_PAIRS:
        return _sample_2d_hashed(kind, keys[_HASH], sample_index, dimension)
    k = _KEYS + 3 * dimension
    if keys[_KEPT + dimension] == _NO:
        keys[k], keys[k + 1], keys[k + 2] = sobol_keys(keys[_HASH], dimension)
        keys[_KEPT + dimension] = _YES
    return sobol_2d_keyed(sample_index, keys[k], keys[k + 1], keys[k + 2])


@njit
def sample_2d(kind, seed, pixel_key, sample_index, dimension):
    """(u0, u1) in [0, 1)^2 of dimension pair ``dimension``."""
    return _sample_2d_hashed(kind, pixel_hash(seed, pixel_key), sample_index, dimension)


@njit
def sample_2d_batch(kind, seed, dimension, pixel_key, sample_index, out):
    """out[i] = sample_2d(kind, seed, pixel_key[i], sample_index[i], dimension); out is (N, 2)."""
    for i in range(len(out)):
        out[i, 0], out[i, 1] = sample_2d(kind, seed, pixel_key[i], sample_index[i], dimension)
