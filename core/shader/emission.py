"""The estimates that weigh the light sampling of emitters whose emission varies: an emissive
triangle's mean radiance at four points, from its material's program (kernel/integrator/emission.py),
and a lamp's node graph's mean over the light it sends out (kernel/integrator/lamp_emission.py).
They only steer where light samples go; the radiance of a sample is evaluated at its point."""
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


def lamp_programs(lights):
    """The distinct programs of the lamps whose node graph varies (core/scene.py's ``emission``)."""
    return list({id(lamp.emission): lamp.emission for lamp in lights if lamp.emission is not None}.values())


def lamp_graphs(materials, shaders, programs, first):
    """LightSet's ``lamp_graphs`` for ``programs``, placed in the Shaders table from index ``first``
    on: {id of each program: its index}, and the estimator of their means."""
    return {id(g): first + i for i, g in enumerate(programs)}, lamp_estimator(materials, shaders)


def lamp_estimator(materials, shaders):
    """(tag, rows, ks) -> (K,) the mean of the node graph of each of lamps ks of a light table (its
    rows[k, SHADER] programs, in the kernels' Shaders table)."""
    def estimate(tag, rows, ks):
        from ..kernel.integrator.lamp_emission import estimates
        out = np.zeros(len(ks))
        with parallel_launch(1):
            estimates(tables.scratch(shaders, materials.closures), shaders, np.ascontiguousarray(tag, np.int64),
                      np.ascontiguousarray(rows, np.float64), np.ascontiguousarray(ks, np.int64), out)
        return np.nan_to_num(out, nan=0.0, posinf=0.0, neginf=0.0)

    return estimate
