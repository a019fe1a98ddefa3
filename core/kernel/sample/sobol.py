"""Owen-scrambled, index-shuffled (0,2)-sequence per pixel and dimension pair (Burley 2020); scalar kernels.

Sobol dimensions 0 and 1 form a (0,2)-sequence. Each (pixel, pair) gets its own nested uniform
scramble of the index (a shuffle: without it every pair would visit the points in one order and the
pairs would be correlated) and of each coordinate ("padded" Sobol): low discrepancy within a pair,
independence between pairs. A power-of-two prefix of the shuffled index is still an aligned block,
so the first 2^m samples of a pixel form a (0,m,2)-net.
"""
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from ..jit import njit
from .hash import MASK32, hash_step, hash_u32, to_unit, u32

_SHUFFLE_KEY = np.uint64(0x1B873593)
_X_KEY = np.uint64(0xA511E9B3)
_Y_KEY = np.uint64(0x63D83595)
_OWEN_1 = np.uint64(0x3D20ADEA)
_OWEN_2 = np.uint64(0x05526C56)
_OWEN_3 = np.uint64(0x53A22864)
_ONE = np.uint64(1)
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


@intrinsic
def reverse_bits(typingctx, x):
    """The low 32 bits of uint64 ``x`` in reverse order, as a uint64 (LLVM's bitreverse: a few
    instructions where five mask-and-shift steps took twenty)."""
    if x != types.uint64:
        return None

    def codegen(context, builder, sig, args):
        i32 = ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(i32, [i32]), "llvm.bitreverse.i32")
        return builder.zext(builder.call(fn, [builder.trunc(args[0], i32)]), ir.IntType(64))
    return types.uint64(types.uint64), codegen


@njit
def _scramble_reversed(x, seed):
    """Owen's nested uniform scramble on bit-reversed words (least significant bit first)."""
    x ^= (x * _OWEN_1) & MASK32
    x = (x + seed) & MASK32
    x = (x * ((seed >> _16) | _ONE)) & MASK32
    x ^= (x * _OWEN_2) & MASK32
    x ^= (x * _OWEN_3) & MASK32
    return x


@njit
def owen_scramble(x, seed):
    """Nested uniform scramble of the bits of x (most significant first), keyed by seed."""
    return reverse_bits(_scramble_reversed(reverse_bits(x), seed))


@njit
def sobol_dim1(index):
    """Sobol dimension 1 of ``index`` as a 32-bit fixed-point fraction (dimension 0 is reverse_bits)."""
    return (_DIM1[0, index & _BYTE] ^ _DIM1[1, (index >> _8) & _BYTE]
            ^ _DIM1[2, (index >> _16) & _BYTE] ^ _DIM1[3, index >> _24])


@njit
def sobol_keys(pixel_hash, dimension):
    """The three scramble keys of pair ``dimension`` in the pixel of hash ``pixel_hash``: of the index
    shuffle and of each coordinate. They do not depend on the sample, so a pixel may keep them."""
    key = hash_step(pixel_hash, dimension)
    return hash_u32(key ^ _SHUFFLE_KEY), hash_u32(key ^ _X_KEY), hash_u32(key ^ _Y_KEY)


@njit
def sobol_2d_keyed(sample_index, shuffle, x_key, y_key):
    """The point of the shuffled, scrambled (0,2)-sequence at ``sample_index``, keyed by sobol_keys."""
    index = owen_scramble(u32(sample_index), shuffle)
    x = reverse_bits(_scramble_reversed(index, x_key))      # owen_scramble(reverse_bits(index))
    y = owen_scramble(sobol_dim1(index), y_key)
    return to_unit(x), to_unit(y)


@njit
def sobol_2d_pixel(pixel_hash, sample_index, dimension):
    """sobol_2d with the hash of (seed, pixel key) computed once per pixel (sampler.pixel_hash)."""
    shuffle, x_key, y_key = sobol_keys(pixel_hash, dimension)
    return sobol_2d_keyed(sample_index, shuffle, x_key, y_key)
