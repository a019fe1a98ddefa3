"""Blender materials -> core.Material, compiled to a shader program from the active output's Surface.

One small translator per shader node, so unsupported nodes are easy to see. A shader node adds its
lobes (and emission) to the program with the weight the Mix Shaders above it give it; the values
that drive its inputs (textures, utility nodes) compile through shader_values.ValueCompiler.

Nothing the translation drops is silent. The walker notes each input a
translator reads or declares ignored; after each node it warns about every
other input that is linked (naming the texture or node found upstream, through
reroutes, mix/math/colour nodes and node groups) or whose value would matter.
Nodes are named as the node editor titles them (label, else the UI name).
"""
import numpy as np

from ...core import Material
from ...core.kernel.closure.layout import COLUMNS, LOBE_BITS, LOBE_PARAMS
from ...core.kernel.closure.thin_film import CUTOFF as FILM_CUTOFF
from ...core.kernel.shader import ops as O
from ...core.materials.microfacet import f0_from_ior, ior_from_f0
from ...core.shader import ProgramBuilder, ShaderLibrary
from .node_graph import (  # noqa: F401 (node_title: the tests' name for a node)
    GREY,
    active_output,
    available,
    describe_drivers,
    enum_name,
    link,
    node_title,
    shader_source,
    show,
    unsupported_link,
)
from .shader_values import ValueCompiler


class _Walker(ValueCompiler):
    def __init__(self, material, log, library):
        self.material, self.log, self.library = material, log, library
        self.b = ProgramBuilder(library)
        self._read = {}          # node pointer -> identifiers of the inputs its translator accounted for
        self._checked = set()
        self._bsdfs = []         # (node, whether its Normal is linked), for the one-normal warning
        self._layers = []        # (Principled BSDF, "coat" or "sheen") of each layer, for the one-stack warning
        self._tangents = []      # the BSDFs that set the anisotropic lobes' tangent, for the one-tangent warning
        self._init_values()

    @staticmethod
    def title(node, groups=()):
        """``node`` as the warnings name it: its title, inside the node groups it was reached through."""
        return None if node is None else node_title(node) + "".join(f" in {node_title(g)}" for g in reversed(groups))

    def warn(self, node, message, groups=()):
        """A warning naming the material and ``node`` (inside ``groups``, node groups it was reached through)."""
        self.log.warn_material(self.material.name_full, self.material.name, message, node=self.title(node, groups))

    def _mark(self, sock):
        self._read.setdefault(sock.node.as_pointer(), set()).add(sock.identifier)

    def constant(self, node, name, *, color=True):
        """An input's unlinked value as a number; a linked input gives a warning (inputs the program
        does not vary yet: the IORs)."""
        sock = node.inputs[name]
        self._mark(sock)
        v = sock.default_value
        v = np.array(v[:3], np.float64) if color else float(v)
        if link(sock) is not None:
            self.warn(node, f"{unsupported_link(sock)}; using the input's own value {show(v)}")
        return v

    def value(self, node, name, *, color=True):
        """The register of an input's value (a texture, a utility node or a constant)."""
        return self.input_value(node, name, 3 if color else 1)

    # -- arithmetic on registers, folded where both sides are constants ---------------------------
    def _fold(self, name, fn, a, c=None):
        ka = self.b.constant_value(a)
        kc = None if c is None else self.b.constant_value(c)
        if ka is not None and (c is None or kc is not None):
            return self.b.const(fn(ka, kc))
        return self.b.math(name, a, c)

    def mul(self, a, c):
        for x, y in ((a, c), (c, a)):
            k = self.b.constant_value(x)
            if k == 0.0:
                return x                     # a weight of 0 stays a constant whatever it scales
            if k == 1.0:
                return y
        return self._fold("MULTIPLY", lambda x, y: x * y, a, c)

    def one_minus(self, a):
        return self._fold("SUBTRACT", lambda x, y: x - y, self.b.const(1.0), a)

    def clamp01(self, a):
        k = self.b.constant_value(a)
        return self.b.const(min(max(k, 0.0), 1.0)) if k is not None else self.b.math("ADD", a, clamp=True)

    def each(self, fn, v, *args):
        """fn applied to each channel of the width-3 register v, as a new width-3 register."""
        return self.b.block([(fn(v + k, *args), 1) for k in range(3)])

    def grey(self, a):
        return self.b.block([(a, 1)] * 3)

    # -- closures ------------------------------------------------------------------------------
    def lobe(self, name, mix_weight, **params):
        """Add lobe ``name`` with the Mix Shaders' weight ``mix_weight``; ``params`` are registers (or
        numbers) for its columns, its colour weight included; the rest take the lobe's defaults."""
        parts = []
        for key, default in LOBE_PARAMS[name].items():
            reg = params.get(key)
            if reg is None:
                reg = self.b.const(*default)
            elif np.ndim(reg) or isinstance(reg, float):
                reg = self.b.const(*np.broadcast_to(np.asarray(reg, float), (len(default),)))
            parts.append((reg, len(default)))
        self.b.lobe(LOBE_BITS[name], COLUMNS[name]["weight"], parts, mix_weight)

    def normal(self, node):
        """The node's Normal input, where it is linked, sets the shading normal."""
        if "Normal" not in node.inputs:
            return
        linked = self.is_linked(node, "Normal")
        self._bsdfs.append((node, linked))
        if linked:
            self.b.set_normal(self.value(node, "Normal"))
        else:
            self._mark(node.inputs["Normal"])

    def shader(self, sock, weight):
        self._mark(sock)
        node = shader_source(sock)
        if node is None:
            return
        fn = getattr(self, "node_" + node.bl_idname, None)
        if fn is None:
            if node.bl_idname == "ShaderNodeGroup":
                self.warn(node, "node groups are not supported yet; rendering it as grey diffuse "
                                "(Ungroup it to render the nodes inside)")
            else:
                self.warn(node, "this node is not supported yet; rendering it as grey diffuse")
            self.lobe("diffuse", weight, weight=self.b.const(*GREY))
            return
        fn(node, weight)
        self.check_inputs(node)

    def check_inputs(self, node):
        """Warn about each input of ``node`` its translator did not account for."""
        if node.as_pointer() in self._checked:
            return
        self._checked.add(node.as_pointer())
        read = self._read.get(node.as_pointer(), set())
        for sock in node.inputs:
            if sock.identifier in read or not available(sock):
                continue
            if link(sock) is not None:
                effect = "using the mesh's shading normal" if sock.name.endswith("Normal") else "the link is ignored"
                self.warn(node, f"{unsupported_link(sock)}; {effect}")
            elif not sock.hide_value and hasattr(sock, "default_value"):
                self.warn(node, f"{sock.name} is not supported yet; its value is ignored")

    def ignored(self, node, inputs):
        """Inputs read only to warn when they are set: (name, default, *inputs that only matter when it is
        set). An input left at its default, unlinked, is what we render; its dependents are then moot."""
        used = []
        for name, default, *dependents in inputs:
            if name not in node.inputs:
                continue
            sock = node.inputs[name]
            self._mark(sock)
            linked = link(sock) is not None
            if linked:
                used.append(f"{sock.name} driven by {describe_drivers(sock)[0]}")
            elif sock.default_value != default:
                used.append(f"{sock.name} = {show(sock.default_value)}")
            active = linked or sock.default_value != default
            for dep in dependents:
                # A linked dependent of a set input gets its own warning, naming what drives it.
                if dep in node.inputs and not (active and link(node.inputs[dep]) is not None):
                    self._mark(node.inputs[dep])
        if used:
            self.warn(node, f"not supported yet, ignored: {', '.join(used)}")

    def node_ShaderNodeBsdfDiffuse(self, node, weight):
        color = self.value(node, "Color")
        roughness = self.value(node, "Roughness", color=False) if "Roughness" in node.inputs else 0.0
        self.lobe("diffuse", weight, weight=color, roughness=roughness, color=color)
        self.normal(node)

    def emission(self, node, color, strength, weight):
        """Emission of colour x strength (registers), unless it is 0 wherever it is evaluated."""
        if 0.0 in (self.b.constant_value(strength), self.b.constant_value(weight)):
            return
        k = self.b.constant_value(color, 3)
        if k is not None and not np.max(k) > 0.0:
            return
        self.b.emission(color, strength, weight)

    def node_ShaderNodeEmission(self, node, weight):
        self.emission(node, self.value(node, "Color"), self.value(node, "Strength", color=False), weight)

    def node_ShaderNodeHoldout(self, node, weight):
        self.lobe("holdout", weight, weight=1.0)

    def node_ShaderNodeBsdfTranslucent(self, node, weight):
        self.lobe("translucent", weight, weight=self.value(node, "Color"))
        self.normal(node)

    def node_ShaderNodeBsdfTransparent(self, node, weight):
        self.lobe("transparent", weight, weight=self.value(node, "Color"))

    def transparency(self, node, weight):
        """Principled Alpha, as Cycles applies it before any layer: a transparent closure of weight
        1 - alpha, and what the node adds after it (its emission too) weighted by alpha."""
        alpha = self.clamp01(self.value(node, "Alpha", color=False))
        if self.b.constant_value(alpha) == 1.0:
            return weight
        self.lobe("transparent", weight, weight=self.grey(self.one_minus(alpha)))
        return self.mul(weight, alpha)

    def node_ShaderNodeAddShader(self, node, weight):
        self.shader(node.inputs[0], weight)
        self.shader(node.inputs[1], weight)

    def node_ShaderNodeMixShader(self, node, weight):
        f = self.clamp01(self.value(node, "Fac", color=False))
        self.shader(node.inputs[1], self.mul(weight, self.one_minus(f)))
        self.shader(node.inputs[2], self.mul(weight, f))

    def _multiscatter(self, node, beckmann=False):
        """1 for multiscatter GGX, 0 for GGX (and, where ``beckmann`` is supported, Beckmann)."""
        dist = getattr(node, "distribution", "MULTI_GGX")
        single = dist == "GGX" or (beckmann and dist == "BECKMANN")
        if not single and dist != "MULTI_GGX":
            self.warn(node, f"distribution {enum_name(node, 'distribution')} is not supported; "
                            "using multiscatter GGX")
        return 0.0 if single else 1.0

    @staticmethod
    def _beckmann(node):
        return 1.0 if getattr(node, "distribution", "") == "BECKMANN" else 0.0

    _ANISOTROPY = ("Anisotropy", 0.0, "Rotation", "Tangent")

    def thin_film(self, node):
        """The node's thin film as lobe parameters (closure/thin_film.py), {} where there is none
        (a thickness of at most 0.1 nm that nothing drives)."""
        if "Thin Film Thickness" not in node.inputs:
            return {}
        thickness = self.value(node, "Thin Film Thickness", color=False)
        k = self.b.constant_value(thickness)
        if k is not None and k <= FILM_CUTOFF:
            if self.is_linked(node, "Thin Film Thickness"):
                self.value(node, "Thin Film IOR", color=False)      # what drives it is still named
            else:
                self._mark(node.inputs["Thin Film IOR"])
            return {}
        ior = self._fold("MAXIMUM", max, self.value(node, "Thin Film IOR", color=False), self.b.const(1e-5))
        return {"film_thickness": thickness, "film_ior": ior}

    def aspect(self, node, name, rotation, signed):
        """The alpha aspect of the node's anisotropic lobes (closure/layout.py: 1 is isotropic) from
        its anisotropy input ``name``, as Cycles stretches alpha: the Glossy BSDF's (``signed``, in
        [-0.99, 0.99]: 1 - A along the tangent and 1 / (1 - A) across it, the other way round below
        0) or the Principled and Metallic BSDFs' (in [0, 1]: 1 / sqrt(1 - 0.9 A)). Where it is not
        isotropic, the node's Tangent (or the default radial one), turned about its normal by
        ``rotation`` turns, becomes the material's tangent."""
        b = self.b
        a = self.value(node, name, color=False)
        k = b.constant_value(a)
        if k is not None and (abs(k) <= 1e-4 if signed else k <= 0.0):
            if not self.is_linked(node, name):       # a linked one's dependents are named where linked
                self._mark(node.inputs[rotation])
                self._mark(node.inputs["Tangent"])
            return 1.0
        if signed:
            a = self._fold("MINIMUM", min, self._fold("MAXIMUM", max, a, b.const(-0.99)), b.const(0.99))
            along = self.one_minus(self._fold("MAXIMUM", max, a, b.const(0.0)))
            across = self._fold("ADD", lambda x, y: x + y, b.const(1.0), self._fold("MINIMUM", min, a, b.const(0.0)))
            aspect = self._fold("DIVIDE", lambda x, y: x / y, along, across)
        else:
            shrink = self.one_minus(self.mul(self.clamp01(a), b.const(0.9)))
            aspect = self._fold("DIVIDE", lambda x, y: x / y, b.const(1.0),
                                self._fold("SQRT", lambda x, _: x ** 0.5, shrink))
        tangent = self.value(node, "Tangent") if self.is_linked(node, "Tangent") else self._geometry_tangent()[0]
        turns = self.value(node, rotation, color=False)
        if b.constant_value(turns) != 0.0:
            normal = self.value(node, "Normal") if self.is_linked(node, "Normal") else b.context(O.CTX_N, 3)
            tangent = self.rotate("AXIS_ANGLE", tangent, b.const(0.0, 0.0, 0.0), normal,
                                  self.mul(turns, b.const(2.0 * np.pi)), b.const(0.0, 0.0, 0.0))
        b.set_tangent(tangent)
        self._tangents.append(node)
        return aspect

    def node_ShaderNodeBsdfGlossy(self, node, weight):
        aspect = self.aspect(node, "Anisotropy", "Rotation", signed=True)
        self.lobe("conductor", weight, weight=1.0, f0=self.value(node, "Color"), schlick=0.0,
                  roughness=self.value(node, "Roughness", color=False), aspect=aspect,
                  multiscatter=self._multiscatter(node, beckmann=True), beckmann=self._beckmann(node))
        self.normal(node)

    node_ShaderNodeBsdfAnisotropic = node_ShaderNodeBsdfGlossy       # the Glossy BSDF's legacy idname

    def _glass(self, node, weight, refract_only):
        dist = getattr(node, "distribution", "MULTI_GGX")
        if dist not in ("GGX", "MULTI_GGX", "SHARP", "BECKMANN"):
            self.warn(node, f"distribution {enum_name(node, 'distribution')} is not supported; using GGX")
        self.ignored(node, (self._ANISOTROPY,))
        color = self.value(node, "Color")
        self.lobe("glass", weight, weight=color, roughness=self.value(node, "Roughness", color=False),
                  eta=max(self.constant(node, "IOR", color=False), 1e-3), refract_only=1.0 if refract_only else 0.0,
                  multiscatter=1.0 if dist == "MULTI_GGX" else 0.0, multiscatter_color=self.each(self.clamp01, color),
                  beckmann=self._beckmann(node), **self.thin_film(node))
        self.normal(node)

    def node_ShaderNodeBsdfGlass(self, node, weight):
        self._glass(node, weight, refract_only=False)

    def node_ShaderNodeBsdfRefraction(self, node, weight):
        self._glass(node, weight, refract_only=True)

    def node_ShaderNodeBsdfMetallic(self, node, weight):
        if getattr(node, "fresnel_type", "F82") != "F82":
            self.warn(node, "physical conductor Fresnel is not supported yet; using Schlick with the base colour")
            for name in ("IOR", "Extinction"):      # what that Fresnel reads: the warning covers them
                if name in node.inputs:
                    self._mark(node.inputs[name])
        edge = self.value(node, "Edge Tint") if "Edge Tint" in node.inputs else None
        aspect = self.aspect(node, "Anisotropy", "Rotation", signed=False)
        self.lobe("conductor", weight, weight=1.0, f0=self.value(node, "Base Color"), f82=edge, aspect=aspect,
                  roughness=self.value(node, "Roughness", color=False),
                  multiscatter=self._multiscatter(node, beckmann=True), beckmann=self._beckmann(node),
                  **self.thin_film(node))
        self.normal(node)

    def node_ShaderNodeBsdfPrincipled(self, node, weight):
        weight = self.transparency(node, weight)
        base = self.value(node, "Base Color")
        metallic = self.clamp01(self.value(node, "Metallic", color=False))
        roughness = self.value(node, "Roughness", color=False)
        ior = max(self.constant(node, "IOR", color=False), 1.0)
        level = self.constant(node, "Specular IOR Level", color=False) if "Specular IOR Level" in node.inputs else 0.5
        tint = self.value(node, "Specular Tint") if "Specular Tint" in node.inputs else None
        transmission = self.clamp01(self.value(node, "Transmission Weight", color=False))
        self.ignored(node, (("Subsurface Weight", 0.0, "Subsurface Radius", "Subsurface Scale", "Subsurface IOR",
                             "Subsurface Anisotropy"),
                            ("Thin Wall", False),
                            ("Transmission Dispersion Scale", 0.0, "Transmission Dispersion Abbe Number")))
        ms = self._multiscatter(node)
        eta = float(ior_from_f0(f0_from_ior(ior) * 2.0 * level)) if level != 0.5 else ior
        aspect = self.aspect(node, "Anisotropic", "Anisotropic Rotation", signed=False)
        film = self.thin_film(node)
        # Cycles' metal takes the Specular Tint as its F82 edge tint.
        edge = None if tint is None else self.each(self.clamp01, tint)
        self.lobe("conductor", weight, weight=self.grey(metallic), f0=base, f82=edge, roughness=roughness,
                  aspect=aspect, multiscatter=ms, **film)
        not_metal = self.one_minus(metallic)
        dielectric = self.mul(not_metal, self.one_minus(transmission))
        if (level > 0 and eta > 1.0) or film:      # a film reflects even where the surface's IOR is 1
            self.lobe("specular", weight, weight=self.grey(dielectric), eta=max(eta, 1.0), tint=tint,
                      roughness=roughness, aspect=aspect, multiscatter=ms, **film)
        # The refracted light is tinted by the square root of the base colour at each crossing, so a
        # pass in and out gives the base colour (Cycles' transmission tint); reflection is untinted.
        t = self.each(lambda r: self._fold("SQRT", lambda x, _: max(x, 0.0) ** 0.5, self.clamp01(r)), base)
        glass_weight = self.mul(not_metal, transmission)
        self.lobe("glass", weight, weight=self.each(self.mul, t, glass_weight), roughness=roughness, eta=ior,
                  refract_only=0.0, tint_reflection=0.0, multiscatter=ms, multiscatter_color=t, f0_tint=tint, **film)
        roughness_d = self.value(node, "Diffuse Roughness", color=False) if "Diffuse Roughness" in node.inputs else 0.0
        self.lobe("diffuse", weight, weight=self.each(self.mul, base, dielectric), roughness=roughness_d, color=base)
        self.coat(node, weight)
        self.sheen(node, weight)
        color, strength = self.value(node, "Emission Color"), self.value(node, "Emission Strength", color=False)
        self.emission(node, color, strength, weight)
        self.normal(node)

    def coat(self, node, weight):
        """The Principled coat, as Cycles layers it over the node's other closures (closure/coat.py)."""
        if "Coat Weight" not in node.inputs:
            return
        amount = self.clamp01(self.value(node, "Coat Weight", color=False))
        if self.b.constant_value(amount) == 0.0 and not self.is_linked(node, "Coat Weight"):
            for name in ("Coat Roughness", "Coat IOR", "Coat Tint", "Coat Normal"):
                self._mark(node.inputs[name])
            return
        roughness = self.clamp01(self.value(node, "Coat Roughness", color=False))
        tint = self.each(lambda r: self._fold("MAXIMUM", max, r, self.b.const(0.0)), self.value(node, "Coat Tint"))
        self.lobe("coat", weight, weight=self.grey(amount), amount=amount, roughness=roughness, tint=tint,
                  eta=max(self.constant(node, "Coat IOR", color=False), 1.0))
        # Unlinked, Cycles' Coat Normal is the smooth surface's, whatever drives the Normal below it.
        if self.is_linked(node, "Coat Normal"):
            self.b.set_normal(self.value(node, "Coat Normal"), coat=True)
        else:
            self._mark(node.inputs["Coat Normal"])
            if self.is_linked(node, "Normal"):
                self.b.set_normal(self.b.context(O.CTX_N, 3), coat=True)
        self._layers.append((node, "coat"))

    def sheen(self, node, weight):
        """The Principled sheen, as Cycles layers it over the node's other closures and its emission
        (closure/sheen.py)."""
        if "Sheen Weight" not in node.inputs:
            return
        amount = self._fold("MAXIMUM", max, self.value(node, "Sheen Weight", color=False), self.b.const(0.0))
        if self.b.constant_value(amount) == 0.0 and not self.is_linked(node, "Sheen Weight"):
            for name in ("Sheen Roughness", "Sheen Tint"):
                self._mark(node.inputs[name])
            return
        tint = self.each(lambda r: self._fold("MAXIMUM", max, r, self.b.const(0.0)), self.value(node, "Sheen Tint"))
        cover = self.each(self.mul, tint, amount)
        self.lobe("sheen", weight, weight=cover, cover=cover,
                  roughness=self.clamp01(self.value(node, "Sheen Roughness", color=False)))
        self._layers.append((node, "sheen"))

    def node_ShaderNodeBsdfSheen(self, node, weight):
        if getattr(node, "distribution", "MICROFIBER") != "MICROFIBER":
            self.warn(node, f"distribution {enum_name(node, 'distribution')} is not supported yet; using Microfiber")
        self.lobe("sheen", weight, weight=self.value(node, "Color"),
                  roughness=self.clamp01(self.value(node, "Roughness", color=False)))
        self.normal(node)

    def output(self, node):
        """The Material Output: its Surface, and a warning for a linked Volume or Displacement."""
        self.shader(node.inputs["Surface"], self.b.const(1.0))
        normals = [n for n, linked in self._bsdfs if linked]
        if normals and len(self._bsdfs) > 1:
            self.warn(normals[-1], "its Normal applies to every BSDF of the material (only one shading normal "
                                   "per material is supported yet)")
        if len(self._tangents) > 1:
            self.warn(self._tangents[-1], "its tangent applies to every anisotropic BSDF of the material (only one "
                                          "tangent per material is supported yet)")
        if self._layers and len(self._bsdfs) > 1:
            top = self._layers[-1][0]
            layers = " and ".join(name for n, name in self._layers if n == top)
            self.warn(top, f"its {layers} {'lie' if ' and ' in layers else 'lies'} over every BSDF of the material "
                           "(one layer stack per material is supported yet)")
        if "Thickness" in node.inputs:          # read by EEVEE only, not by Cycles
            self._mark(node.inputs["Thickness"])
        self.check_inputs(node)


def translate(material, log, library=None):
    if material is None:
        return Material("Default", diffuse=GREY)
    tree = material.node_tree
    if tree is None:
        return Material(material.name, diffuse=tuple(material.diffuse_color[:3]))
    walker = _Walker(material, log, library or ShaderLibrary())
    out = active_output(tree, "ShaderNodeOutputMaterial")
    if out is None:
        walker.warn(None, "no Material Output node; rendering black")
        return Material(material.name, diffuse=(0.0, 0.0, 0.0))
    walker.output(out)
    return Material.from_program(material.name, walker.b.build())


class MaterialCache:
    """Materials translated once each; ``index`` gives a material's table slot. Their programs
    share one ShaderLibrary (``library``: the scene's textures)."""

    def __init__(self, log):
        self.log = log
        self.table = []
        self._index = {}
        self.library = ShaderLibrary()

    def needs(self, slots):
        """The per-corner attributes the materials in these table slots read."""
        programs = [self.table[i].program for i in slots]
        return frozenset().union(*(p.needs for p in programs if p is not None))

    @property
    def names(self):
        """The translated materials' name_full (None: the default material)."""
        return [k for k in self._index if k is not None]

    def retranslate(self, key, material):
        """Translate material ``key`` (its name_full) again into its slot, from ``material``; False
        where it is not in the table."""
        slot = self._index.get(key)
        if slot is None or material is None:
            return False
        self.table[slot] = translate(material, self.log, self.library)
        return True

    def index(self, material, user=None):
        """The table slot of ``material``; ``user``, the object that uses it, is named in its warnings."""
        key = material.name_full if material is not None else None
        if key is not None and user is not None:
            self.log.add_material_user(key, user.name)
        if key not in self._index:
            self._index[key] = len(self.table)
            self.table.append(translate(material, self.log, self.library))
        return self._index[key]
