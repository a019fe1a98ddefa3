"""The sampler a render chose, as a kind tag: ``sample_2d(kind, ...)`` for kernels, and its batch form.

Both samplers are pure functions of (seed, pixel key, sample index, dimension pair), so an image
is bit-identical for a seed whatever the order in which paths are traced.
"""
from ..jit import njit
from .hash import GOLDEN, hash_step
from .random import random_2d_pixel
from .sobol import sobol_2d_pixel

SOBOL, RANDOM = 0, 1
KINDS = {"sobol": SOBOL, "random": RANDOM}


@njit
def pixel_hash(seed, pixel_key):
    """What every number of one pixel starts from: computed once per pixel by the megakernel."""
    return hash_step(hash_step(GOLDEN, seed), pixel_key)


@njit
def sample_2d_pixel(kind, pixel, sample_index, dimension):
    """(u0, u1) in [0, 1)^2 of dimension pair ``dimension`` in the pixel of hash ``pixel``."""
    if kind == RANDOM:
        return random_2d_pixel(pixel, sample_index, dimension)
    return sobol_2d_pixel(pixel, sample_index, dimension)


@njit
def sample_2d(kind, seed, pixel_key, sample_index, dimension):
    """(u0, u1) in [0, 1)^2 of dimension pair ``dimension``."""
    return sample_2d_pixel(kind, pixel_hash(seed, pixel_key), sample_index, dimension)


@njit
def sample_2d_batch(kind, seed, dimension, pixel_key, sample_index, out):
    """out[i] = sample_2d(kind, seed, pixel_key[i], sample_index[i], dimension); out is (N, 2)."""
    for i in range(len(out)):
        out[i, 0], out[i, 1] = sample_2d(kind, seed, pixel_key[i], sample_index[i], dimension)
