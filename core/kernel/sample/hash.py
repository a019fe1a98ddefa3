"""32-bit integer hashing shared by the samplers; scalar kernels.

Values are 32-bit words carried in uint64 and masked after every product and sum: numba widens
uint32 arithmetic to 64 bits, and every constant is a uint64 so that no signed or float type creeps
in (uint64 mixed with a plain int literal is typed int64, whose >> is arithmetic).

The samplers' helpers are plain @njit, not inline="always": numba's IR inlining redoes typing at
every call site (the sampler's batch kernel took 1.7-2.9 s of CPU to compile inlined, 1.0-1.3 s
not), while LLVM inlines these small calls anyway (the same ns per sample). The megakernel's entry,
sampler.sample_2d_pixel, is the exception: LLVM left it out of line.
"""
import numpy as np

from ..jit import njit

MASK32 = np.uint64(0xFFFFFFFF)
GOLDEN = np.uint64(0x9E3779B9)              # the seed of every hash_combine chain
_LOWBIAS_1 = np.uint64(0x21F0AAAD)
_LOWBIAS_2 = np.uint64(0x735A2D97)
_S15 = np.uint64(15)
_S16 = np.uint64(16)
INV_2_32 = 1.0 / 4294967296.0


@njit
def u32(x):
    """Any integer as a 32-bit word (mod 2^32, as numpy's astype(uint32))."""
    return np.uint64(x) & MASK32


@njit
def hash_u32(x):
    """A 32-bit integer finaliser with good avalanche (lowbias32 constants)."""
    x ^= x >> _S16
    x = (x * _LOWBIAS_1) & MASK32
    x ^= x >> _S15
    x = (x * _LOWBIAS_2) & MASK32
    x ^= x >> _S15
    return x


@njit
def hash_step(h, key):
    """One link of a hash_combine chain: hash(h ^ hash(key))."""
    return hash_u32(h ^ hash_u32(u32(key)))


@njit
def to_unit(x):
    """32-bit word -> float64 in [0, 1), exactly x / 2^32."""
    return float(x) * INV_2_32
