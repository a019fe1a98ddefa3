"""A lamp's node graph -> what its emission multiplies the lamp's Color x Power by, as Cycles
multiplies a lamp's strength by its shader's emission.

The graph compiles like a world's (Emission, Mix and Add Shader over any value nodes). One that folds
to a constant (a Blackbody, an RGB, Math on values, Light Falloff's Quadratic output without
smoothing) is evaluated once, here. One that varies over the lamp or with the distance to it (a
texture, Light Falloff's Linear or Constant output) is compiled for the kernels, which evaluate it
where a ray reaches the lamp (core/kernel/integrator/lamp_emission.py), with Cycles' lamp
coordinates: the lamp's UV, its normal, the ray's length; Object and Generated are the position in
the lamp's own space, as Cycles has them for lamps."""
import numpy as np

from ...core.kernel.shader import ops as O
from ...core.shader import ShaderLibrary
from ...core.shader.tables import evaluate
from .node_graph import active_output
from .world import _WorldWalker


class _LampWalker(_WorldWalker):
    background = False

    def __init__(self, obj, matrix_world, log, library):
        super().__init__(obj.data, log, library)
        self.obj = obj
        self.rows = np.asarray(matrix_world, np.float64)[:3].ravel()

    def warn(self, node, message, groups=()):
        self.log.warn(self.obj.name, message, node=self.title(node, groups))

    @property
    def infinite_rays(self):
        return self.obj.data.type == "SUN"

    def object_rows(self, node=None):
        """The lamp's transform, a constant of its own program."""
        return self.b.const(*self.rows)

    def coordinate(self, slot):
        """Generated and Object: the position in the lamp's space (a texture's default Vector too)."""
        if slot in (O.CTX_GENERATED, O.CTX_OBJECT):
            return self.transform("WORLD", "OBJECT", "POINT", self.b.context(O.CTX_P, 3))
        return super().coordinate(slot)


def lamp_emission(obj, matrix_world, log, library=None):
    """(RGB factor, Program or None) of lamp ``obj``'s node graph: the constant factor of a graph
    that does not vary (1 without one that uses nodes), else 1 and the graph's Program (compiled into
    ``library``, the scene's)."""
    light = obj.data
    tree = light.node_tree if getattr(light, "use_nodes", False) else None
    out = None if tree is None else active_output(tree, "ShaderNodeOutputLight")
    if out is None:
        return np.ones(3), None
    walker = _LampWalker(obj, matrix_world, log, library if library is not None else ShaderLibrary())
    walker.output(out)
    program = walker.b.build()
    if program.varying or program.emission_varying:
        return np.ones(3), program
    return np.maximum(evaluate(program)[2], 0.0), None
