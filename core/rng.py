"""Reproducible random streams keyed by (seed, pixel, sample, dimension).

Two generators share one interface, ``Sampler.get2d(dim, pixel, sample)``:

* ``sobol``: the (0,2)-sequence with hash-based Owen scrambling and index shuffling
  (Burley 2020), one independent scramble per pixel and per dimension pair ("padded" Sobol).
* ``random``: a counter-based hash, uniform and independent per dimension.

The numbers come from the scalar kernels in ``kernel/sample`` (``sample_2d``), which a kernel calls
directly; this class is their batch form for host code and tests. Both are pure functions of their key,
so an image is bit-identical for a seed whatever the wave size or thread count.
"""
import numpy as np


class Sampler:
    KINDS = ("sobol", "random")

    def __init__(self, seed=0, kind="sobol"):
        if kind not in self.KINDS:
            raise ValueError(f"unknown sampler {kind!r}; expected one of {self.KINDS}")
        # Kernel modules (and numba) load at the first render, not when ovtigre.core is imported.
        from .kernel.sample.sampler import KINDS
        self.seed = int(seed) & 0xFFFFFFFF
        self.kind = kind
        self.kind_id = KINDS[kind]          # the tag kernels take

    def get2d(self, dim, pixel, sample):
        """(N, 2) uniform numbers in [0, 1) for dimension pair ``dim``."""
        from .kernel.sample.sampler import sample_2d_batch
        pixel, sample = np.broadcast_arrays(_u32(pixel), _u32(sample))
        pixel, sample = np.ascontiguousarray(pixel.ravel()), np.ascontiguousarray(sample.ravel())
        out = np.empty((len(pixel), 2))
        sample_2d_batch(self.kind_id, self.seed, int(dim), pixel, sample, out)
        return out


def _u32(x):
    return np.asarray(x).astype(np.uint32, copy=False)
