"""The estimate that weighs the light sampling of emissive triangles whose emission varies over the
surface: each one's mean radiance at four points, from its material's program
(kernel/integrator/emission.py). It only steers where light samples go; the radiance of a sample is
evaluated at its point."""
import numpy as np

from ..kernel.integrator.params import N_FLOAT
from ..kernel.jit import parallel_launch
from . import tables


def estimator(materials, shaders, geometry):
    """prims -> (N, 3) mean radiance of those scene triangles (a MaterialTable's materials, the
    kernels' Shaders and Geometry tables); None where no material's emission varies."""
    if not materials.emission_varying.any():
        return None

    def estimate(prims):
        from ..kernel.integrator.emission import estimates
        out = np.zeros((len(prims), 3))
        with parallel_launch(1):
            estimates(tables.scratch(shaders, materials.closures), shaders, geometry, np.zeros(N_FLOAT),
                      np.ascontiguousarray(prims, np.int64), out)
        return np.nan_to_num(out, nan=0.0, posinf=0.0, neginf=0.0)

    return estimate
