"""Owen-scrambled, index-shuffled (0,2)-sequence per pixel and dimension pair (Burley 2020); scalar kernels.

Sobol dimensions 0 and 1 form a (0,2)-sequence. Each (pixel, pair) gets its own nested uniform
scramble of the index (a shuffle: without it every pair would visit the points in one order and the
pairs would be correlated) and of each coordinate ("padded" Sobol): low discrepancy within a pair,
independence between pairs. A power-of-two prefix of the shuffled index is still an aligned block,
so the first 2^m samples of a pixel form a (0,m,2)-net.
"""
import numpy as np

from ..jit import njit
from .hash import MASK32, hash_step, hash_u32, to_unit, u32

_SHUFFLE_KEY = np.uint64(0x1B873593)
_X_KEY = np.uint64(0xA511E9B3)
_Y_KEY = np.uint64(0x63D83595)
_OWEN_1 = np.uint64(0x3D20ADEA)
_OWEN_2 = np.uint64(0x05526C56)
_OWEN_3 = np.uint64(0x53A22864)
_ONE = np.uint64(1)
_S = tuple(np.uint64(s) for s in (1, 2, 4, 8, 16))          # reverse_bits' swap widths
_BITS = tuple(np.uint64(m) for m in (0x55555555, 0x33333333, 0x0F0F0F0F, 0x00FF00FF))
_BYTE = np.uint64(255)
_8, _16, _24 = np.uint64(8), np.uint64(16), np.uint64(24)


def _dim1_byte_tables():
    """XOR of the direction numbers of Sobol dimension 1 for every byte value at each byte position."""
    v = [1 << 31]
    for _ in range(31):
        v.append(v[-1] ^ (v[-1] >> 1))
    tables = np.zeros((4, 256), np.uint64)
    for k in range(4):
        for byte in range(256):
            for bit in range(8):
                if byte >> bit & 1:
                    tables[k, byte] ^= np.uint64(v[8 * k + bit])     # numpy < 2 refuses uint64 ^ int
    return tables


_DIM1 = _dim1_byte_tables()


@njit
def reverse_bits(x):
    x = ((x >> _S[0]) & _BITS[0]) | ((x & _BITS[0]) << _S[0])
    x = ((x >> _S[1]) & _BITS[1]) | ((x & _BITS[1]) << _S[1])
    x = ((x >> _S[2]) & _BITS[2]) | ((x & _BITS[2]) << _S[2])
    x = ((x >> _S[3]) & _BITS[3]) | ((x & _BITS[3]) << _S[3])
    return ((x >> _S[4]) | (x << _S[4])) & MASK32


@njit
def owen_scramble(x, seed):
    """Nested uniform scramble of the bits of x (most significant first), keyed by seed."""
    x = reverse_bits(x)
    x ^= (x * _OWEN_1) & MASK32
    x = (x + seed) & MASK32
    x = (x * ((seed >> _16) | _ONE)) & MASK32
    x ^= (x * _OWEN_2) & MASK32
    x ^= (x * _OWEN_3) & MASK32
    return reverse_bits(x)


@njit
def sobol_dim1(index):
    """Sobol dimension 1 of ``index`` as a 32-bit fixed-point fraction (dimension 0 is reverse_bits)."""
    return (_DIM1[0, index & _BYTE] ^ _DIM1[1, (index >> _8) & _BYTE]
            ^ _DIM1[2, (index >> _16) & _BYTE] ^ _DIM1[3, index >> _24])


@njit
def sobol_2d_pixel(pixel_hash, sample_index, dimension):
    """sobol_2d with the hash of (seed, pixel key) computed once per pixel (sampler.pixel_hash)."""
    key = hash_step(pixel_hash, dimension)
    index = owen_scramble(u32(sample_index), hash_u32(key ^ _SHUFFLE_KEY))
    x = owen_scramble(reverse_bits(index), hash_u32(key ^ _X_KEY))
    y = owen_scramble(sobol_dim1(index), hash_u32(key ^ _Y_KEY))
    return to_unit(x), to_unit(y)
