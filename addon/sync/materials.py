"""Blender materials -> core.Material, walking from the active output's Surface.

One small translator per shader node, so unsupported nodes are easy to see.
A shader evaluates to a ``Closure``: a diffuse albedo and an emitted radiance.
"""
import numpy as np

from ...core import Material


class Closure:
    """A diffuse albedo, an emitted radiance and other lobes: name -> params (with a "weight")."""

    def __init__(self, diffuse=(0.0, 0.0, 0.0), emission=(0.0, 0.0, 0.0), lobes=None):
        self.diffuse = np.array(diffuse, np.float64)
        self.emission = np.array(emission, np.float64)
        self.lobes = lobes or {}

    def __add__(self, other):
        lobes = dict(self.lobes)
        for name, p in other.lobes.items():
            lobes[name] = _merge_lobe(lobes[name], p) if name in lobes else p
        return Closure(self.diffuse + other.diffuse, self.emission + other.emission, lobes)

    def __mul__(self, k):
        lobes = {n: dict(p, weight=np.asarray(p["weight"], float) * k) for n, p in self.lobes.items()}
        return Closure(self.diffuse * k, self.emission * k, lobes)


def _merge_lobe(a, b):
    """Two lobes of one kind in one material: weights add, parameters average by weight."""
    wa, wb = float(np.sum(a["weight"])), float(np.sum(b["weight"]))
    t = wb / (wa + wb) if wa + wb > 0 else 0.5
    out = {k: (1 - t) * np.asarray(a[k], float) + t * np.asarray(b[k], float) for k in a if k != "weight"}
    out["weight"] = np.asarray(a["weight"], float) + np.asarray(b["weight"], float)
    return out


def _f0_from_ior(ior):
    return ((ior - 1.0) / (ior + 1.0)) ** 2


def _ior_from_f0(f0):
    s = np.sqrt(np.clip(f0, 0.0, 0.999))
    return (1.0 + s) / (1.0 - s)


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

    def _multiscatter(self, node):
        dist = getattr(node, "distribution", "MULTI_GGX")
        if dist not in ("GGX", "MULTI_GGX"):
            self.warn(node, f"distribution {dist} is not supported; using multiscatter GGX")
        return 0.0 if dist == "GGX" else 1.0

    def _ignored(self, node, inputs):
        present = [name for name, default in inputs
                   if name in node.inputs and self.value(node, name, color=False) != default]
        if present:
            self.warn(node, f"not supported yet, ignored: {', '.join(present)}")

    def node_ShaderNodeBsdfGlossy(self, node):
        self._ignored(node, (("Anisotropy", 0.0),))
        return Closure(lobes={"conductor": {"weight": np.ones(3), "f0": self.value(node, "Color"), "schlick": 0.0,
                                            "roughness": self.value(node, "Roughness", color=False),
                                            "multiscatter": self._multiscatter(node)}})

    node_ShaderNodeBsdfAnisotropic = node_ShaderNodeBsdfGlossy       # the Glossy BSDF's legacy idname

    def _glass(self, node, refract_only):
        dist = getattr(node, "distribution", "MULTI_GGX")
        if dist == "MULTI_GGX":
            self.warn(node, "multiscatter glass is rendered single-scatter: rough glass is slightly darker "
                            "than in Cycles")
        elif dist not in ("GGX", "SHARP"):
            self.warn(node, f"distribution {dist} is not supported; using GGX")
        return Closure(lobes={"glass": {"weight": self.value(node, "Color"),
                                        "roughness": self.value(node, "Roughness", color=False),
                                        "eta": max(self.value(node, "IOR", color=False), 1e-3),
                                        "refract_only": 1.0 if refract_only else 0.0}})

    def node_ShaderNodeBsdfGlass(self, node):
        return self._glass(node, refract_only=False)

    def node_ShaderNodeBsdfRefraction(self, node):
        return self._glass(node, refract_only=True)

    def node_ShaderNodeBsdfMetallic(self, node):
        if getattr(node, "fresnel_type", "F82") != "F82":
            self.warn(node, "physical conductor Fresnel is not supported yet; using Schlick with the base colour")
        edge = self.value(node, "Edge Tint") if "Edge Tint" in node.inputs else np.ones(3)
        self._ignored(node, (("Anisotropy", 0.0), ("Thin Film Thickness", 0.0)))
        return Closure(lobes={"conductor": {"weight": np.ones(3), "f0": self.value(node, "Base Color"), "f82": edge,
                                            "roughness": self.value(node, "Roughness", color=False),
                                            "multiscatter": self._multiscatter(node)}})

    def node_ShaderNodeBsdfPrincipled(self, node):
        base = self.value(node, "Base Color")
        metallic = float(np.clip(self.value(node, "Metallic", color=False), 0.0, 1.0))
        roughness = self.value(node, "Roughness", color=False)
        ior = max(self.value(node, "IOR", color=False), 1.0)
        level = self.value(node, "Specular IOR Level", color=False) if "Specular IOR Level" in node.inputs else 0.5
        tint = self.value(node, "Specular Tint") if "Specular Tint" in node.inputs else np.ones(3)
        emission = self.value(node, "Emission Color") * self.value(node, "Emission Strength", color=False)
        transmission = float(np.clip(self.value(node, "Transmission Weight", color=False), 0.0, 1.0))
        self._ignored(node, (("Coat Weight", 0.0), ("Sheen Weight", 0.0),
                             ("Subsurface Weight", 0.0), ("Anisotropic", 0.0), ("Alpha", 1.0),
                             ("Diffuse Roughness", 0.0), ("Thin Film Thickness", 0.0)))
        if np.any(np.abs(tint - 1.0) > 1e-6):
            self.warn(node, "specular tint is approximated: it scales the whole Fresnel term")
        ms = self._multiscatter(node)
        eta = float(_ior_from_f0(_f0_from_ior(ior) * 2.0 * level)) if level != 0.5 else ior
        lobes = {}
        if metallic > 0:
            lobes["conductor"] = {"weight": np.full(3, metallic), "f0": base, "roughness": roughness,
                                  "multiscatter": ms}
        dielectric = (1.0 - metallic) * (1.0 - transmission)
        if dielectric > 0 and level > 0 and eta > 1.0:
            lobes["specular"] = {"weight": np.full(3, dielectric), "eta": eta, "tint": tint,
                                 "roughness": roughness, "multiscatter": ms}
        if transmission > 0 and metallic < 1:
            # The base colour tints only the refracted light (Cycles' transmission tint).
            lobes["glass"] = {"weight": base * (1.0 - metallic) * transmission, "roughness": roughness,
                              "eta": ior, "refract_only": 0.0, "tint_reflection": 0.0}
            if roughness > 0.05:
                self.warn(node, "rough transmission is rendered single-scatter: slightly darker than Cycles")
        return Closure(diffuse=base * dielectric, emission=emission, lobes=lobes)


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
    lobes = {n: {k: np.asarray(v, float) for k, v in p.items()} for n, p in c.lobes.items()}
    return Material(material.name, diffuse=tuple(np.clip(c.diffuse, 0.0, 1.0)),
                    emission=tuple(np.maximum(c.emission, 0.0)), lobes=lobes)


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
