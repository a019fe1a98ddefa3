"""Blender's world -> core.World: its node graph compiled to a shader program as a material's is
(materials.py), with Background and Emission as the closures and Cycles' background conventions for
the coordinates; World > Settings > Sampling read from Cycles' properties."""
from ...core.kernel.ray_flags import RAY_VISIBILITY
from ...core.shader import ShaderLibrary
from ...core.world import World
from .materials import _Walker
from .node_graph import active_output, shader_source
from .object_attributes import view_layer_value

_SHADERS = {"ShaderNodeBackground", "ShaderNodeEmission", "ShaderNodeMixShader", "ShaderNodeAddShader"}


class _WorldWalker(_Walker):
    background = True

    def __init__(self, world, log, library, view_layer=None, scene=None):
        super().__init__(world, log, library)
        self.environment_sizes = []
        self.view_layer, self.scene = view_layer, scene

    def warn(self, node, message, groups=()):
        self.log.warn(_owner(self.material), message, node=self.title(node, groups))

    def shader(self, sock, weight):
        node = shader_source(sock)
        if node is not None and node.bl_idname not in _SHADERS and node.bl_idname != "ShaderNodeGroup":
            self._mark(sock)
            self.warn(node, "a BSDF in the world emits nothing (Cycles renders it black); ignored")
            return
        super().shader(sock, weight)

    def node_ShaderNodeBackground(self, node, weight):
        self.b.emission(self.value(node, "Color"), self.value(node, "Strength", color=False), weight)

    node_ShaderNodeEmission = node_ShaderNodeBackground

    def environment_image(self, node, image):
        self.environment_sizes.append(tuple(image.size[:]))

    def view_layer_value(self, name):
        return view_layer_value(self.view_layer, self.scene, name)

    def output(self, node):
        self.shader(node.inputs["Surface"], self.b.const(1.0))
        self.check_inputs(node)


def _owner(world):
    return f"World '{world.name}'"


def _sampling(world, log):
    cycles = getattr(world, "cycles", None)
    method = getattr(cycles, "sampling_method", "AUTOMATIC")
    resolution = int(getattr(cycles, "sample_map_resolution", 1024))
    return method, resolution


def _visible_to(world):
    """The rays World > Settings > Ray Visibility lets see the world (Volume Scatter has no volumes
    to act on here)."""
    visibility = getattr(world, "cycles_visibility", None)
    return tuple(name for name in RAY_VISIBILITY if getattr(visibility, name, True))


def sync_world(world, log, library=None, groups=None, view_layer=None, scene=None):
    """The scene's world as a core.World (black where there is none); ``groups``: {light group name:
    index} of the view layer; ``view_layer`` and ``scene`` what its View Layer attributes read."""
    if world is None:
        return World()
    visible_to = _visible_to(world)
    group = (groups or {}).get(getattr(world, "lightgroup", ""), -1)
    tree = getattr(world, "node_tree", None)
    if tree is None:
        return World(tuple(world.color[:3]), visible_to=visible_to, light_group=group)
    out = active_output(tree, "ShaderNodeOutputWorld")
    if out is None:
        log.warn(_owner(world), "no World Output node; the world is black")
        return World()
    walker = _WorldWalker(world, log, library if library is not None else ShaderLibrary(), view_layer, scene)
    walker.output(out)
    method, resolution = _sampling(world, log)
    sizes = walker.environment_sizes
    size = max(sizes, key=lambda s: s[0] * s[1]) if sizes else None
    world_out = World(program=walker.b.build(), sampling=method, map_resolution=resolution, environment_size=size,
                      visible_to=visible_to, light_group=group)
    if world_out.problem:
        log.warn(_owner(world), world_out.problem)
    return world_out
