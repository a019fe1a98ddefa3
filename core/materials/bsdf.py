"""The BSDF at N shading points, for host code (radiosity's albedos, tests): a thin object over the
closure kernels (core/kernel/closure/bsdf.py), which hold the lobe mixture and all the math.

Directions are in the local shading frame (normal +z), wo.z > 0:
* ``eval(wo, wi)`` -> (f_r(wi -> wo) |cos theta_i| (N, 3), mixture pdf (N,)); 0 for delta lobes
* ``sample(wo, u)`` -> (wi, f cos / pdf, pdf, delta); u is (N, 3): u[:, :2] the direction (u[:, 0]
  also picks the lobe), u[:, 2] a lobe's own discrete choice; pdf 0 marks a failed sample
* ``eval_lobes(wo, wi, names)`` -> f_r |cos theta_i| of the named lobes only
"""
import numpy as np

from ..kernel import jit
from ..kernel.closure.layout import LOBE_BITS, OP_EVAL, OP_EVAL_LOBES, OP_LOBE_WEIGHT, OP_SAMPLE

_NO_DIRECTIONS = np.zeros((0, 3))
_NO_U = np.zeros((0, 3))


def launch(op, closures, mid, entering, wo=_NO_DIRECTIONS, wi=_NO_DIRECTIONS, u=_NO_U, lobes=0, threads=0):
    """Run the batch kernel: (f or weight (N, 3), pdf (N,), wi (N, 3), delta (N,))."""
    from ..kernel.closure.bsdf import bsdf_batch  # numba is imported at the first shading, not with core
    n = len(mid)
    out_f, out_pdf = np.zeros((n, 3)), np.zeros(n)
    sampling = op == OP_SAMPLE
    out_wi = np.zeros((n, 3)) if sampling else _NO_DIRECTIONS
    out_delta = np.zeros(n if sampling else 0, np.bool_)
    if n:
        with jit.parallel_launch(threads):
            bsdf_batch(op, closures, mid, entering, _f64(wo), _f64(wi), _f64(u), int(lobes),
                               out_f, out_pdf, out_wi, out_delta)
    return out_f, out_pdf, out_wi, out_delta


def _f64(a):
    return np.ascontiguousarray(a, np.float64)


def lobe_mask(names):
    mask = 0
    for name in names:
        mask |= LOBE_BITS.get(name, 0)
    return mask


class BSDF:
    def __init__(self, closures, material_ids, wo, entering, threads=0):
        self.closures = closures
        self.mid = np.ascontiguousarray(material_ids, np.int64)
        self.wo = wo
        self.entering = entering
        self.threads = threads

    def _launch(self, op, **kw):
        return launch(op, self.closures, self.mid, self.entering, threads=self.threads, **kw)

    def eval(self, wo, wi):
        """f*|cos| summed over lobes and the mixture pdf (0 and 0 where no lobe reflects: emitters only)."""
        f, pdf, _, _ = self._launch(OP_EVAL, wo=wo, wi=wi)
        return f, pdf

    def eval_lobes(self, wo, wi, names):
        """f*|cos| of the named lobes only (the others are left out of the sum)."""
        return self._launch(OP_EVAL_LOBES, wo=wo, wi=wi, lobes=lobe_mask(names))[0]

    def sample(self, wo, u):
        """wi, weight f*cos/pdf, pdf, is_delta (pdf 0, a failed sample, where no lobe reflects)."""
        weight, pdf, wi, delta = self._launch(OP_SAMPLE, wo=wo, u=u)
        return wi, weight, pdf, delta

    def lobe_weight(self, name):
        """(N, 3) colour weight of one lobe at these points (the diffuse's after its layer's albedo)."""
        return self._launch(OP_LOBE_WEIGHT, wo=self.wo, lobes=LOBE_BITS[name])[0]

