"""Reproducible random streams keyed by (seed, pixel, sample, dimension).

Two generators share one interface, ``Sampler.get2d(dim, pixel, sample)``:

* ``sobol``: the (0,2)-sequence (Sobol dimensions 0 and 1) with hash-based
  Owen scrambling and index shuffling (Burley 2020), one independent scramble
  per pixel and per dimension pair ("padded" Sobol). Low discrepancy within
  each pair, independence between pairs.
* ``random``: a counter-based hash, uniform and independent per dimension.

Both are pure functions of their key, so an image is bit-identical for a seed
whatever the wave size or thread count.
"""
import numpy as np

_U32 = np.uint32
_INV_2_32 = 1.0 / 4294967296.0


def _u32(x):
    return np.asarray(x).astype(_U32, copy=False)


def hash_u32(x):
    """A 32-bit integer finaliser with good avalanche (lowbias32 constants)."""
    x = _u32(x).copy()
    x ^= x >> _U32(16)
    x *= _U32(0x21F0AAAD)
    x ^= x >> _U32(15)
    x *= _U32(0x735A2D97)
    x ^= x >> _U32(15)
    return x


def hash_combine(*keys):
    h = _u32(0x9E3779B9)
    for k in keys:
        h = hash_u32(h ^ hash_u32(k))
    return h


def reverse_bits(x):
    x = _u32(x).copy()
    x = ((x >> _U32(1)) & _U32(0x55555555)) | ((x & _U32(0x55555555)) << _U32(1))
    x = ((x >> _U32(2)) & _U32(0x33333333)) | ((x & _U32(0x33333333)) << _U32(2))
    x = ((x >> _U32(4)) & _U32(0x0F0F0F0F)) | ((x & _U32(0x0F0F0F0F)) << _U32(4))
    x = ((x >> _U32(8)) & _U32(0x00FF00FF)) | ((x & _U32(0x00FF00FF)) << _U32(8))
    return (x >> _U32(16)) | (x << _U32(16))


def owen_scramble(x, seed):
    """Nested uniform scramble of the bits of x (most significant first)."""
    x = reverse_bits(x)
    seed = _u32(seed)
    x ^= x * _U32(0x3D20ADEA)
    x += seed
    x *= (seed >> _U32(16)) | _U32(1)
    x ^= x * _U32(0x05526C56)
    x ^= x * _U32(0x53A22864)
    return reverse_bits(x)


def _sobol_dim1_tables():
    """XOR of the direction numbers of Sobol dimension 1 for every byte value at each byte position."""
    v = [1 << 31]
    for _ in range(31):
        v.append(v[-1] ^ (v[-1] >> 1))
    tables = np.zeros((4, 256), np.uint32)
    for k in range(4):
        for byte in range(256):
            acc = 0
            for bit in range(8):
                if byte >> bit & 1:
                    acc ^= v[8 * k + bit]
            tables[k, byte] = acc
    return tables


_SOBOL1 = _sobol_dim1_tables()


def _sobol_dim1(index):
    b = index.view(np.uint8).reshape(-1, 4) if index.dtype.byteorder in "=<" and np.little_endian else None
    if b is None:
        b = np.stack([(index >> _U32(8 * k)) & _U32(255) for k in range(4)], -1)
    return _SOBOL1[0][b[:, 0]] ^ _SOBOL1[1][b[:, 1]] ^ _SOBOL1[2][b[:, 2]] ^ _SOBOL1[3][b[:, 3]]


def sobol02(index):
    """The first two Sobol dimensions as uint32 fixed point."""
    index = np.ascontiguousarray(_u32(index)).reshape(-1)
    return reverse_bits(index), _sobol_dim1(index)


def to_unit(x):
    """uint32 -> float64 in [0, 1)."""
    return x.astype(np.float64) * _INV_2_32


class Sampler:
    KINDS = ("sobol", "random")

    def __init__(self, seed=0, kind="sobol"):
        if kind not in self.KINDS:
            raise ValueError(f"unknown sampler {kind!r}; expected one of {self.KINDS}")
        self.seed = int(seed) & 0xFFFFFFFF
        self.kind = kind

    def get2d(self, dim, pixel, sample):
        """(N, 2) uniform numbers in [0, 1) for dimension pair ``dim``."""
        pixel = _u32(pixel)
        sample = _u32(sample)
        if self.kind == "random":
            a = hash_combine(self.seed, pixel, sample, 2 * dim)
            b = hash_combine(self.seed, pixel, sample, 2 * dim + 1)
            return np.stack([to_unit(a), to_unit(b)], axis=-1)
        key = hash_combine(self.seed, pixel, dim)
        # Shuffle the index per pixel and pair (a nested uniform scramble of the index):
        # without it every pair would reuse the same point order and the pairs would be
        # correlated. A power-of-two prefix still maps to an aligned block, i.e. a (0,m,2)-net.
        index = owen_scramble(sample, hash_u32(key ^ _U32(0x1B873593)))
        x, y = sobol02(index)
        out = np.empty((len(index), 2))
        np.multiply(owen_scramble(x, hash_u32(key ^ _U32(0xA511E9B3))), _INV_2_32, out=out[:, 0])
        np.multiply(owen_scramble(y, hash_u32(key ^ _U32(0x63D83595))), _INV_2_32, out=out[:, 1])
        return out
