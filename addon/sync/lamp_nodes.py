"""A lamp's node graph -> the colour its emission multiplies the lamp's Color x Power by, as Cycles
multiplies a lamp's strength by its shader's emission.

The graph compiles like a world's (Emission, Mix and Add Shader over any value nodes), then is
evaluated once: a graph that folds to a constant (a Blackbody, an RGB, Math on values, Light
Falloff's Quadratic output without smoothing) is exact. One that varies over the lamp or with the
distance to it (a texture, Light Falloff's Linear or Constant output) is not supported yet: it is
warned and rendered at its value for a ray of length 1."""
import numpy as np

from ...core.shader import ShaderLibrary
from ...core.shader.tables import evaluate
from .node_graph import active_output
from .world import _WorldWalker


class _LampWalker(_WorldWalker):
    background = False

    def __init__(self, obj, log, library):
        super().__init__(obj.data, log, library)
        self.obj = obj

    def warn(self, node, message, groups=()):
        self.log.warn(self.obj.name, message, node=self.title(node, groups))


def lamp_emission(obj, log):
    """The RGB factor of lamp ``obj``'s node graph (1 without one that uses nodes)."""
    light = obj.data
    tree = light.node_tree if getattr(light, "use_nodes", False) else None
    out = None if tree is None else active_output(tree, "ShaderNodeOutputLight")
    if out is None:
        return np.ones(3)
    walker = _LampWalker(obj, log, ShaderLibrary())
    walker.output(out)
    program = walker.b.build()
    ctx = None
    if program.varying or program.emission_varying:
        log.warn(obj.name, "a lamp node graph that varies over the lamp or with distance (a texture, Light "
                           "Falloff's Linear or Constant output) is not supported yet; using its value at distance 1")
        from ...core.kernel.shader import ops as O
        from ...core.shader.tables import neutral_context
        ctx = neutral_context()
        ctx[O.CTX_RAY_LENGTH] = 1.0
    return np.maximum(evaluate(program, ctx)[2], 0.0)
