"""Blender materials -> core.Material, walking from the active output's Surface.

One small translator per shader node, so unsupported nodes are easy to see.
A shader evaluates to a ``Closure``: a diffuse albedo and an emitted radiance.
"""
import numpy as np

from ...core import Material


class Closure:
    def __init__(self, diffuse=(0.0, 0.0, 0.0), emission=(0.0, 0.0, 0.0)):
        self.diffuse = np.array(diffuse, np.float64)
        self.emission = np.array(emission, np.float64)

    def __add__(self, other):
        return Closure(self.diffuse + other.diffuse, self.emission + other.emission)

    def __mul__(self, k):
        return Closure(self.diffuse * k, self.emission * k)


GREY = Closure(diffuse=(0.8, 0.8, 0.8))


class _Walker:
    def __init__(self, material, log):
        self.material, self.log = material, log

    def warn(self, node, message):
        self.log.warn(self.material.name, message, node=node.name)

    def value(self, node, name, *, color=True):
        """An input's unlinked value; a linked input gives a warning."""
        sock = node.inputs[name]
        if sock.is_linked:
            src = sock.links[0].from_node
            self.warn(node, f"input '{name}' is driven by {src.bl_idname}, which is not supported yet; "
                            "using the input's own value")
        v = sock.default_value
        return np.array(v[:3], np.float64) if color else float(v)

    def shader(self, sock):
        if not sock.is_linked:
            return Closure()
        link = sock.links[0]
        node = link.from_node
        if node.bl_idname == "NodeReroute":
            return self.shader(node.inputs[0])
        fn = getattr(self, "node_" + node.bl_idname, None)
        if fn is None:
            self.warn(node, f"{node.bl_idname} is not supported; rendering it as grey diffuse")
            return GREY
        return fn(node)

    def node_ShaderNodeBsdfDiffuse(self, node):
        if "Roughness" in node.inputs and self.value(node, "Roughness", color=False) > 0:
            self.warn(node, "Diffuse roughness (Oren-Nayar) is not supported yet; using Lambertian")
        return Closure(diffuse=self.value(node, "Color"))

    def node_ShaderNodeEmission(self, node):
        return Closure(emission=self.value(node, "Color") * self.value(node, "Strength", color=False))

    def node_ShaderNodeAddShader(self, node):
        return self.shader(node.inputs[0]) + self.shader(node.inputs[1])

    def node_ShaderNodeMixShader(self, node):
        f = float(np.clip(self.value(node, "Fac", color=False), 0.0, 1.0))
        return self.shader(node.inputs[1]) * (1.0 - f) + self.shader(node.inputs[2]) * f

    def node_ShaderNodeBsdfPrincipled(self, node):
        base = self.value(node, "Base Color")
        emission = self.value(node, "Emission Color") * self.value(node, "Emission Strength", color=False)
        ignored = [name for name, default in (("Metallic", 0.0), ("Transmission Weight", 0.0),
                                               ("Coat Weight", 0.0), ("Sheen Weight", 0.0),
                                               ("Subsurface Weight", 0.0))
                   if name in node.inputs and self.value(node, name, color=False) != default]
        ignored.append("specular layer")
        self.warn(node, "Principled BSDF is rendered as diffuse base colour plus emission until the materials "
                        f"work lands; ignored: {', '.join(ignored)}")
        return Closure(diffuse=base, emission=emission)


def _surface_socket(tree):
    outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
    active = [n for n in outputs if n.is_active_output and n.target in ("ALL", "CYCLES")] or outputs
    return active[0].inputs["Surface"] if active else None


def translate(material, log):
    if material is None:
        return Material("Default", diffuse=tuple(GREY.diffuse))
    tree = material.node_tree
    if tree is None:
        return Material(material.name, diffuse=tuple(material.diffuse_color[:3]))
    sock = _surface_socket(tree)
    if sock is None:
        log.warn(material.name, "no Material Output node; rendering black")
        return Material(material.name, diffuse=(0.0, 0.0, 0.0))
    c = _Walker(material, log).shader(sock)
    return Material(material.name, diffuse=tuple(np.clip(c.diffuse, 0.0, 1.0)),
                    emission=tuple(np.maximum(c.emission, 0.0)))


class MaterialCache:
    """Materials translated once each; ``index`` gives a material's table slot."""

    def __init__(self, log):
        self.log = log
        self.table = []
        self._index = {}

    def index(self, material):
        key = material.name_full if material is not None else None
        if key not in self._index:
            self._index[key] = len(self.table)
            self.table.append(translate(material, self.log))
        return self._index[key]
