"""Texture, input, colour, vector and converter nodes -> values in a shader program.

``ValueCompiler`` is mixed into the material walker (materials.py): ``input_value(node, name, width)``
gives the register of an input's value, compiling what drives it once per output (and per bump tap).
Each node type has a ``val_<bl_idname>`` method returning its outputs by identifier; a node without
one is named in a warning and the input keeps its own value. Links convert between widths as in
Cycles: a colour becomes a float by its luminance, a vector by its average, a float a grey triple.
"""
import numpy as np

from ...core.kernel.shader import ops as O
from ...core.shader import sky, texture_mapping
from ...core.shader.library import ATTRIBUTE_SCOPES, OBJECT_COLOR, OBJECT_INDEX, OBJECT_LOCATION_RANDOM, OBJECT_MATRIX
from .node_graph import enum_name, link, muted_input, node_title, show

# Cycles' luminance for colour -> float links (Rec. 709, the scene's working space).
_LUMINANCE = (0.2126, 0.7152, 0.0722)
_LINEAR_SPACES = {"Linear Rec.709", "Non-Color", "Working Space", "Linear", "Raw", "scene_linear"}


def _width(sock):
    return 3 if sock.type in ("RGBA", "VECTOR") else 1


def _default(sock, width):
    v = getattr(sock, "default_value", 0.0)
    if np.ndim(v) == 0:
        v = float(v)
        return (v, v, v) if width == 3 else (v,)
    v = tuple(float(x) for x in v[:3])
    if width == 3:
        return v
    return (float(np.dot(v, _LUMINANCE)) if sock.type == "RGBA" else float(np.mean(v)),)


class ValueCompiler:
    """Needs: self.b (ProgramBuilder), self.library, self.warn(node, text, groups), self._mark(sock)
    and self.check_inputs(node). ``background``: the graph is the world's (Cycles' background
    coordinates: Generated and Object are the ray's direction, Normal and Reflection its opposite)."""

    background = False

    @property
    def infinite_rays(self):
        """The rays that reach this graph are of infinite length (Cycles' FLT_MAX: the world's)."""
        return self.background

    def _init_values(self):
        self._outputs = {}                  # (node, groups, tap) -> {identifier: (register, width)}
        self._tap = 0
        self._matrix = None                 # the object's transform rows, once read

    # -- inputs ------------------------------------------------------------------------------
    def input_value(self, node, name, width=None, groups=(), default=None):
        """The register holding input ``name`` of ``node`` (an index, a name or an identifier)."""
        sock = self._socket(node, name)
        self._mark(sock)
        width = _width(sock) if width is None else width
        src = self._source(sock, groups)
        if src is not None:
            reg = self._output(*src, sock, groups)
            if reg is not None:
                return self._convert(reg, src[1], width)
        if default is not None and not src:
            return default()
        return self.b.const(*_default(sock, width))

    @staticmethod
    def _socket(node, name):
        if not isinstance(name, str):
            return node.inputs[name]
        for sock in node.inputs:
            if sock.identifier == name and sock.enabled:
                return sock
        found = next((s for s in node.inputs if s.name == name and s.enabled), None)
        # An unavailable socket (a Noise Texture's W in 3D): Blender's lookup by name skips it.
        return found or next(s for s in node.inputs if name in (s.identifier, s.name))

    def is_linked(self, node, name, groups=()):
        return self._source(self._socket(node, name), groups) is not None

    def _source(self, sock, groups):
        """(node, output socket, groups) that drives ``sock``, past reroutes, muted nodes and group
        boundaries; None where nothing does."""
        lk = link(sock)
        while lk is not None:
            node, out = lk.from_node, lk.from_socket
            if node.bl_idname == "NodeReroute":
                lk = link(node.inputs[0])
            elif node.mute:
                inner = muted_input(node, out)
                lk = link(inner) if inner is not None else None
            elif node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None:
                outputs = [n for n in node.node_tree.nodes if n.bl_idname == "NodeGroupOutput"]
                active = [n for n in outputs if n.is_active_output] or outputs
                inner = next((s for s in active[0].inputs if s.identifier == out.identifier), None) if active else None
                if inner is None:
                    return None
                groups = groups + (node,)
                lk = link(inner)
            elif node.bl_idname == "NodeGroupInput":
                if not groups:
                    return None
                outer = next((s for s in groups[-1].inputs if s.identifier == out.identifier), None)
                groups = groups[:-1]
                lk = link(outer) if outer is not None else None
            else:
                return node, out, groups
        return None

    def _output(self, node, out, groups, sock, consumer_groups):
        """The (register, width) of output ``out`` of ``node`` (inside ``groups``), which drives
        ``sock``; None, with a warning naming both, where it is not supported."""
        key = (node.as_pointer(), tuple(g.as_pointer() for g in groups), self._tap)
        if key not in self._outputs:
            fn = getattr(self, "val_" + node.bl_idname, None)
            if fn is None:
                self._outputs[key] = None
            else:
                self._outputs[key] = fn(node, groups)
                self.check_inputs(node)
        outs = self._outputs[key]
        if outs is not None and callable(outs.get(out.identifier)):
            outs[out.identifier] = outs[out.identifier]()
        if outs is None or out.identifier not in outs:
            v = _default(sock, _width(sock))
            source = node_title(node) + "".join(f" in {node_title(g)}" for g in reversed(groups))
            if outs is not None:
                source = f"{out.name} of {source}"
            self.warn(sock.node, f"{sock.name} is driven by {source}, which is not supported yet; using the "
                                 f"input's own value {show(v if len(v) > 1 else v[0])}",
                      groups=consumer_groups)
            return None
        return outs[out.identifier]

    def _convert(self, reg_width, out_sock, width):
        reg, w = reg_width
        if w == width:
            return reg
        b = self.b
        if w == 1:
            return b.block([(reg, 1)] * 3)
        if out_sock.type == "RGBA":
            return b.scalar_op(O.OP_RGB_TO_BW, (reg,), ins=[(reg, 3)], out_width=1)
        s = b.math("ADD", reg, reg + 1)
        s = b.math("ADD", s, reg + 2)
        return b.math("MULTIPLY", s, b.const(1.0 / 3.0))

    # -- helpers -----------------------------------------------------------------------------
    def _in(self, node, groups, name, width=None, default=None):
        return self.input_value(node, name, width, groups, default)

    def _vector_or(self, node, groups, slot, name="Vector"):
        """A texture's Vector input, or the context coordinate Cycles uses when it is unlinked, through
        the node's own Texture Mapping."""
        return self._texture_mapping(node, self._in(node, groups, name, 3, default=lambda: self.coordinate(slot)))

    def coordinate(self, slot):
        """The register of the shading point's texture coordinate at context ``slot`` (3 wide)."""
        return self.b.context(slot, 3)

    def _texture_mapping(self, node, vec):
        """Cycles' TextureMapping of a texture node (its sidebar's Texture Mapping): the matrix, and a
        normal's normalisation; nothing where it is the identity. Its Min and Max are not read (Cycles'
        Blender sync copies them only for the old Mapping node)."""
        tm = getattr(node, "texture_mapping", None)
        if tm is None:
            return vec
        parts = (tm.vector_type, np.array(tm.translation), np.array(tm.rotation), np.array(tm.scale),
                 (tm.mapping_x, tm.mapping_y, tm.mapping_z))
        if texture_mapping.is_identity(*parts):
            return vec
        b = self.b
        out = self.transform("OBJECT", "WORLD", "POINT", vec, rows=b.const(*texture_mapping.matrix(*parts).reshape(-1)))
        return b.vector_math("NORMALIZE", out)[0] if tm.vector_type == "NORMAL" else out

    def _normal_in(self, node, groups, name="Normal"):
        return self._in(node, groups, name, 3, default=lambda: self.b.context(O.CTX_N, 3))

    # -- input nodes -------------------------------------------------------------------------
    def val_ShaderNodeValue(self, node, groups):
        return {node.outputs[0].identifier: (self.b.const(float(node.outputs[0].default_value)), 1)}

    def val_ShaderNodeRGB(self, node, groups):
        return {node.outputs[0].identifier: (self.b.const(*node.outputs[0].default_value[:3]), 3)}

    def _context(self, slot, width=3):
        return lambda: (self.b.context(slot, width), width)

    def val_ShaderNodeTexCoord(self, node, groups):
        """Outputs are compiled when first read (a dict of callables). Object with an object set is
        the position in that object's space (its transform at sync); the world's Camera and Window
        are those of its direction, seen from the camera."""
        b = self.b
        world = self.background
        other = getattr(node, "object", None)
        out = {"Generated": lambda: (self.coordinate(O.CTX_GENERATED), 3), "UV": self._context(O.CTX_UV),
               "Reflection": self._reflection,
               "Normal": self._context(O.CTX_N) if world else
               lambda: (self.transform("WORLD", "OBJECT", "NORMAL", b.context(O.CTX_N, 3)), 3),
               "Camera": lambda: (self.transform("WORLD", "CAMERA", "VECTOR" if world else "POINT",
                                                 b.context(O.CTX_P, 3)), 3),
               "Window": lambda: (self.transform("WORLD", O.SPACE_WINDOW, "VECTOR" if world else "POINT",
                                                 b.context(O.CTX_P, 3)), 3)}
        if other is None:
            out["Object"] = lambda: (self.coordinate(O.CTX_OBJECT), 3)
        elif not world:
            rows = b.const(*np.asarray(other.matrix_world, np.float64)[:3].ravel())
            out["Object"] = lambda: (self.transform("WORLD", "OBJECT", "POINT", b.context(O.CTX_P, 3), rows), 3)
        return out

    def object_rows(self, node=None):
        """The registers of the shading point's object transform, rows of [M | t] (object to world):
        the identity for the world, which has no object."""
        b = self.b
        if self._matrix is None:
            slots = [None if self.background else self.library.attribute(name) for name in OBJECT_MATRIX]
            if None in slots:
                if not self.background:
                    self.warn(node, f"more than {O.MAX_ATTRIBUTES} mesh attributes and object values in one scene "
                                    "are not supported; the object's transform reads as the identity")
                self._matrix = b.const(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)
            else:
                b.needs.add("attributes")
                self._matrix = b.block([(b.context(O.CTX_ATTRIBUTES + 4 * k, 4), 4) for k in slots])
        return self._matrix

    def transform(self, frm, to, kind, vec, rows=None, node=None):
        """Vector Transform of register ``vec`` (spaces by name, or ops.SPACE_WINDOW), through the
        shading point's object (or the transform ``rows``) where object space is involved."""
        b = self.b
        space = [s if isinstance(s, int) else O.SPACE[s] for s in (frm, to)]
        if rows is None:
            rows = self.object_rows(node) if O.SPACE["OBJECT"] in space else b.const(*([0.0] * 12))
        return b.scalar_op(O.OP_TRANSFORM, (*space, O.XFORM[kind], vec, rows), ins=[(vec, 3), (rows, 12)],
                           reads_context=space != [O.SPACE["WORLD"]] * 2)

    def val_ShaderNodeVectorTransform(self, node, groups):
        vec = self._in(node, groups, "Vector", 3)
        return {"Vector": (self.transform(node.convert_from, node.convert_to, node.vector_type, vec, node=node), 3)}

    def val_ShaderNodeNormal(self, node, groups):
        """Cycles' Normal node: its direction (normalised), and the dot product with the Normal input's."""
        b = self.b
        d = np.asarray(node.outputs["Normal"].default_value, np.float64)
        d = d / max(np.linalg.norm(d), 1e-300)
        direction = b.const(*d)
        n = self._in(node, groups, "Normal", 3)
        dot = b.vector_math("DOT_PRODUCT", direction, b.vector_math("NORMALIZE", n)[0])[1]
        return {"Normal": (direction, 3), "Dot": (dot, 1)}

    def val_ShaderNodeCameraData(self, node, groups):
        """Cycles' Camera Data: the shading point in camera space (z forward), normalised, its z, its
        length (for the world, whose point is the direction, Cycles' own: that direction taken as a point)."""
        b = self.b
        point = []                  # compiled once, for whichever outputs are read

        def camera_point():
            if not point:
                point.append(self.transform("WORLD", "CAMERA", "POINT", b.context(O.CTX_P, 3)))
            return point[0]
        return {"View Vector": lambda: (b.vector_math("NORMALIZE", camera_point())[0], 3),
                "View Z Depth": lambda: (camera_point() + 2, 1),
                "View Distance": lambda: (b.vector_math("LENGTH", camera_point())[1], 1)}

    def _reflection(self):
        """The view direction mirrored about the shading normal (world space); for the world, the
        direction towards the viewer itself, as Cycles has it."""
        b = self.b
        if self.background:
            return b.context(O.CTX_I, 3), 3
        i, n = b.context(O.CTX_I, 3), b.context(O.CTX_N, 3)
        minus_i = b.vector_math("SCALE", i, scale=b.const(-1.0))[0]
        return b.vector_math("REFLECT", minus_i, n)[0], 3

    def val_ShaderNodeUVMap(self, node, groups):
        if getattr(node, "uv_map", ""):
            self.warn(node, f"UV map '{node.uv_map}': only the active UV map is exported; using it")
        return {"UV": self._context(O.CTX_UV)}

    def val_ShaderNodeLightPath(self, node, groups):
        """The outputs a path's state gives here (kernel/ray_flags.py: the last scattering's kind and
        the bounces of each kind; Is Shadow Ray where a shadow ray crosses a transparent surface).
        There are no volumes: Is Volume Scatter Ray is 0."""
        outputs = {"Is Volume Scatter Ray": (self.b.const(0.0), 1)}
        for name, slot in (("Is Camera Ray", O.CTX_IS_CAMERA), ("Is Shadow Ray", O.CTX_IS_SHADOW),
                           ("Is Diffuse Ray", O.CTX_IS_DIFFUSE),
                           ("Is Glossy Ray", O.CTX_IS_GLOSSY), ("Is Singular Ray", O.CTX_IS_SINGULAR),
                           ("Is Reflection Ray", O.CTX_IS_REFLECTION), ("Is Transmission Ray", O.CTX_IS_TRANSMISSION),
                           ("Ray Length", O.CTX_RAY_LENGTH), ("Ray Depth", O.CTX_RAY_DEPTH),
                           ("Diffuse Depth", O.CTX_DIFFUSE_DEPTH), ("Glossy Depth", O.CTX_GLOSSY_DEPTH),
                           ("Transmission Depth", O.CTX_TRANSMISSION_DEPTH),
                           ("Transparent Depth", O.CTX_TRANSPARENT_DEPTH)):
            outputs[name] = self._context(slot, 1)
        return outputs

    def _mesh_attribute(self, node, name, label=None):
        """(colour, alpha) registers of mesh attribute ``name`` (warnings call it ``label``) at the hit
        (zero where a mesh lacks it, as in Cycles); None, with a warning, past the scene's attribute budget."""
        k = self.library.attribute(name)
        if k is None:
            self.warn(node, f"more than {O.MAX_ATTRIBUTES} mesh attributes in one scene are not supported; "
                            f"'{label or name}' reads as 0")
            return None
        self.b.needs.add("attributes")
        slot = O.CTX_ATTRIBUTES + 4 * k
        return self.b.context(slot, 3), self.b.context(slot + 3, 1)

    def val_ShaderNodeVertexColor(self, node, groups):
        """Color Attribute: the named colour attribute, or with no name the mesh's render colour attribute."""
        found = self._mesh_attribute(node, node.layer_name)
        if found is None:
            return {}
        return {"Color": (found[0], 3), "Alpha": (found[1], 1)}

    def val_ShaderNodeAttribute(self, node, groups):
        """Attribute: Geometry, a mesh attribute by name; Object, Instancer and View Layer, a value per
        instance (addon/sync/object_attributes.py) in a slot of its own. Fac is the mean of its
        channels (a float attribute's own value), Alpha a colour's alpha and 1 for the others (as Cycles)."""
        kind = node.attribute_type
        if kind != "GEOMETRY" and self.background:
            # The world has no object: Object and Instancer find nothing (0); View Layer is one value a render.
            rgba = self.view_layer_value(node.attribute_name) if kind == "VIEW_LAYER" else (0.0, 0.0, 0.0, 0.0)
            found = self.b.const(*rgba[:3]), self.b.const(rgba[3])
        else:
            found = self._mesh_attribute(node, node.attribute_name if kind == "GEOMETRY" else
                                         ATTRIBUTE_SCOPES[kind] + node.attribute_name, node.attribute_name)
        if found is None:
            return {}
        color, alpha = found
        fac = self.b.math("MULTIPLY", self.b.math("ADD", self.b.math("ADD", color, color + 1), color + 2),
                          self.b.const(1.0 / 3.0))
        return {"Color": (color, 3), "Vector": (color, 3), "Fac": (fac, 1), "Alpha": (alpha, 1)}

    def val_ShaderNodeObjectInfo(self, node, groups):
        """Object Info, as Cycles: the instance's location, Random (a hash of the object's name, or the
        instance's own random id), the object's colour and alpha, its pass index; the material's
        pass index. Outputs are compiled when first read; the world has no object (0)."""
        def attribute(name, first, width):
            def compile_output():
                if self.background:
                    return self.b.const(*([0.0] * width)), width
                k = self.library.attribute(name)
                if k is None:
                    self.warn(node, f"more than {O.MAX_ATTRIBUTES} mesh attributes and Object Info values in one "
                                    "scene are not supported; it reads as 0")
                    return self.b.const(*([0.0] * width)), width
                self.b.needs.add("attributes")
                return self.b.context(O.CTX_ATTRIBUTES + 4 * k + first, width), width
            return compile_output
        material = getattr(self, "material", None)
        index = float(getattr(material, "pass_index", 0)) if not self.background else 0.0
        return {"Location": attribute(OBJECT_LOCATION_RANDOM, 0, 3), "Random": attribute(OBJECT_LOCATION_RANDOM, 3, 1),
                "Color": attribute(OBJECT_COLOR, 0, 3), "Alpha": attribute(OBJECT_COLOR, 3, 1),
                "Object Index": attribute(OBJECT_INDEX, 0, 1), "Material Index": (self.b.const(index), 1)}

    def val_ShaderNodeNewGeometry(self, node, groups):
        return {"Position": self._context(O.CTX_P), "Normal": self._context(O.CTX_N),
                "True Normal": self._context(O.CTX_NG), "Incoming": self._context(O.CTX_I),
                "Backfacing": self._context(O.CTX_BACKFACING, 1), "Tangent": self._geometry_tangent}

    def _geometry_tangent(self):
        """Cycles' default tangent (Geometry's Tangent, and a BSDF's unlinked Tangent): radial about
        the object's Z axis."""
        return self.b.tangent(O.TANGENT_RADIAL["Z"]), 3

    def val_ShaderNodeTangent(self, node, groups):
        if node.direction_type == "UV_MAP":
            if node.uv_map:
                self.warn(node, f"UV map '{node.uv_map}': only the active UV map's tangents are exported; using them")
            kind = O.TANGENT_UV
        else:
            kind = O.TANGENT_RADIAL[node.axis]
        return {"Tangent": (self.b.tangent(kind), 3)}

    # -- textures ----------------------------------------------------------------------------
    def val_ShaderNodeTexImage(self, node, groups):
        """Flat, Sphere and Tube projections; Box blends the image on three faces by the normal in
        the object's space (the world's normal: the world has no object), as Cycles does."""
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_UV)
        tex = self.image_texture(node)
        if tex is None:
            return {"Color": (b.const(1.0, 0.0, 1.0), 3), "Alpha": (b.const(1.0), 1)}
        modes = (O.INTERP.get(node.interpolation, 1), O.EXTEND.get(node.extension, 0))
        if node.projection == "BOX":
            normal = self.transform("WORLD", "OBJECT", "NORMAL", b.context(O.CTX_N, 3), node=node)
            block = b.block([(normal, 3), (b.const(float(node.projection_blend)), 1)])
            color, alpha = b.scalar_op(O.OP_IMAGE_BOX, (tex, vec, block), ins=[(vec, 3), (block, 4)], n_out=2,
                                       after=modes)
        else:
            color, alpha = b.scalar_op(O.OP_IMAGE, (tex, vec), ins=[(vec, 3)], n_out=2,
                                       after=(*modes, O.PROJECT[node.projection]))
        return {"Color": (color, 3), "Alpha": (alpha, 1)}

    def val_ShaderNodeTexEnvironment(self, node, groups):
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_P)
        tex = self.image_texture(node)
        if tex is None:
            return {"Color": (b.const(1.0, 0.0, 1.0), 3), "Alpha": (b.const(1.0), 1)}
        self.environment_image(node, node.image)
        color, alpha = b.scalar_op(O.OP_ENVIRONMENT, (tex, vec), ins=[(vec, 3)], n_out=2,
                                   after=(O.INTERP.get(node.interpolation, 1), O.ENV[node.projection]))
        return {"Color": (color, 3), "Alpha": (alpha, 1)}

    def val_ShaderNodeTexSky(self, node, groups):
        """Blender's four sky models (core/shader/sky.py): their parameters are worked out here, a
        physical atmosphere's radiance table precomputed and stored as a float texture."""
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        kind = sky.SKY_TYPES.get(node.sky_type)
        if kind is None:
            self.warn(node, f"sky type {enum_name(node, 'sky_type')} is not supported")
            return {}
        table = -1
        if kind in (O.SKY_PREETHAM, O.SKY_HOSEK):
            direction = np.array(node.sun_direction[:], float)
            length = float(np.linalg.norm(direction))
            direction = direction / length if length > 0.0 and np.isfinite(length) else np.array([0.0, 0.0, 1.0])
            block = (sky.preetham(direction, node.turbidity) if kind == O.SKY_PREETHAM
                     else sky.hosek(direction, node.turbidity, node.ground_albedo))
        else:
            aerosol = node.aerosol_density if hasattr(node, "aerosol_density") else node.dust_density   # 4.x: Dust
            settings = (kind, bool(node.sun_disc), float(node.sun_size), float(node.sun_intensity),
                        float(node.sun_elevation), float(node.sun_rotation), float(node.altitude),
                        float(node.air_density), float(aerosol), float(node.ozone_density))
            block, rgb = sky.atmosphere(*settings)
            pixels = np.ones(rgb.shape[:2] + (4,), np.float32)
            pixels[..., :3] = rgb
            table = self.library.image(("\x00sky",) + settings, pixels, name=f"{node.name} (sky table)")
        color = b.scalar_op(O.OP_SKY, (kind, vec, b.const(*block), table), ins=[(vec, 3)])
        return {"Color": (color, 3)}

    def environment_image(self, node, image):
        """Told of each environment image (the world's sampling map takes its resolution)."""

    def view_layer_value(self, name):
        """The world's View Layer attribute ``name`` (RGBA); the world's walker knows the view layer."""
        return (0.0, 0.0, 0.0, 0.0)

    def image_texture(self, node):
        """The library id of the node's image, or None (magenta, as Cycles renders a missing image)."""
        image = node.image
        if image is None:
            self.warn(node, "no image is set; rendering magenta")
            return None
        space = image.colorspace_settings.name
        key = (image.name_full, space)
        stored = self.library.find(key)
        if stored is not None:
            return stored
        w, h = image.size[:]
        if w == 0 or h == 0 or not image.has_data and not image.pixels:
            self.warn(node, f"image '{image.name}' could not be loaded ({image.filepath or 'no file'}); "
                            "rendering magenta")
            return None
        pixels = np.empty(w * h * 4, np.float32)
        image.pixels.foreach_get(pixels)
        pixels = pixels.reshape(h, w, 4)
        srgb = space == "sRGB"
        if space not in _LINEAR_SPACES and not srgb:
            self.warn(node, f"colour space '{space}' of image '{image.name}' is not supported yet; "
                            "reading it as linear")
        if not image.is_float:
            pixels = np.clip(np.rint(pixels * 255.0), 0, 255).astype(np.uint8)
        return self.library.image(key, pixels, srgb=srgb and not image.is_float, name=image.name)

    def val_ShaderNodeTexChecker(self, node, groups):
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        c1, c2 = self._in(node, groups, "Color1", 3), self._in(node, groups, "Color2", 3)
        scale = self._in(node, groups, "Scale", 1)
        color, fac = self.b.scalar_op(O.OP_CHECKER, (vec, c1, c2, scale),
                                      ins=[(vec, 3), (c1, 3), (c2, 3), (scale, 1)], n_out=2)
        return {"Color": (color, 3), "Fac": (fac, 1)}

    def val_ShaderNodeTexNoise(self, node, groups):
        """Fac and Color each compile when first read (Color costs two more fractal sums)."""
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        names = ("W", "Scale", "Detail", "Roughness", "Lacunarity", "Offset", "Gain", "Distortion")
        block = b.block([(vec, 3)] + [(self._in(node, groups, name, 1), 1) for name in names])
        normalize = 1 if getattr(node, "normalize", True) else 0

        def output(color):
            out = b.scalar_op(O.OP_NOISE, (block, O.DIMENSIONS[node.noise_dimensions], O.NOISE[node.noise_type],
                                           normalize | (2 if color else 0)), ins=[(block, 11)], n_out=2)
            return (out[0], 3) if color else (out[1], 1)
        return {"Fac": lambda: output(False), "Color": lambda: output(True)}

    def val_ShaderNodeTexWhiteNoise(self, node, groups):
        b = self.b
        vec, w = self._in(node, groups, "Vector", 3), self._in(node, groups, "W", 1)
        color, value = b.scalar_op(O.OP_WHITE_NOISE, (vec, w, O.DIMENSIONS[node.noise_dimensions]),
                                   ins=[(vec, 3), (w, 1)], n_out=2)
        return {"Value": (value, 1), "Color": (color, 3)}

    def val_ShaderNodeTexVoronoi(self, node, groups):
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        names = ("W", "Scale", "Detail", "Roughness", "Lacunarity", "Smoothness", "Exponent", "Randomness")
        block = b.block([(vec, 3)] + [(self._in(node, groups, name, 1), 1) for name in names])
        flags = O.METRIC[node.distance] | (8 if getattr(node, "normalize", False) else 0)
        out = b.scalar_op(O.OP_VORONOI, (block, O.DIMENSIONS[node.voronoi_dimensions], O.VORONOI[node.feature], flags),
                          ins=[(block, 11)], out_width=9)
        return {"Distance": (out, 1), "Color": (out + 1, 3), "Position": (out + 4, 3), "W": (out + 7, 1),
                "Radius": (out + 8, 1)}

    def val_ShaderNodeTexWave(self, node, groups):
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        names = ("Scale", "Distortion", "Detail", "Detail Scale", "Detail Roughness", "Phase Offset")
        block = b.block([(vec, 3)] + [(self._in(node, groups, name, 1), 1) for name in names])
        rings = node.wave_type == "RINGS"
        direction = O.WAVE_DIRECTION[node.rings_direction if rings else node.bands_direction]
        color, fac = b.scalar_op(O.OP_WAVE, (block, O.WAVE[node.wave_type], direction, O.PROFILE[node.wave_profile]),
                                 ins=[(block, 9)], n_out=2)
        return {"Color": (color, 3), "Fac": (fac, 1)}

    def val_ShaderNodeTexMagic(self, node, groups):
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        block = b.block([(self._in(node, groups, "Scale", 1), 1), (self._in(node, groups, "Distortion", 1), 1)])
        color, fac = b.scalar_op(O.OP_MAGIC, (vec, block, int(node.turbulence_depth)), ins=[(vec, 3), (block, 2)],
                                 n_out=2)
        return {"Color": (color, 3), "Fac": (fac, 1)}

    def val_ShaderNodeTexGabor(self, node, groups):
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        parts = [(vec, 3)] + [(self._in(node, groups, name, 1), 1)
                              for name in ("Scale", "Frequency", "Anisotropy", "Orientation 2D")]
        block = b.block(parts + [(self._in(node, groups, "Orientation 3D", 3), 3)])
        value, phase, intensity = b.scalar_op(O.OP_GABOR, (block, 3 if node.gabor_type == "3D" else 2),
                                              ins=[(block, 10)], out_width=1, n_out=3)
        return {"Value": (value, 1), "Phase": (phase, 1), "Intensity": (intensity, 1)}

    def val_ShaderNodeTexBrick(self, node, groups):
        b = self.b
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        parts = [(vec, 3)] + [(self._in(node, groups, name, 3), 3) for name in ("Color1", "Color2", "Mortar")]
        parts += [(self._in(node, groups, name, 1), 1)
                  for name in ("Scale", "Mortar Size", "Mortar Smooth", "Bias", "Brick Width", "Row Height")]
        parts += [(b.const(float(node.offset)), 1), (b.const(float(node.squash)), 1)]
        block = b.block(parts)
        color, fac = b.scalar_op(O.OP_BRICK, (block, int(node.offset_frequency), int(node.squash_frequency)),
                                 ins=[(block, 20)], n_out=2)
        return {"Color": (color, 3), "Fac": (fac, 1)}

    def val_ShaderNodeTexGradient(self, node, groups):
        vec = self._vector_or(node, groups, O.CTX_GENERATED)
        color, fac = self.b.scalar_op(O.OP_GRADIENT, (O.GRADIENT[node.gradient_type], vec), ins=[(vec, 3)], n_out=2)
        return {"Color": (color, 3), "Fac": (fac, 1)}

    # -- colour ------------------------------------------------------------------------------
    def val_ShaderNodeMix(self, node, groups):
        b = self.b
        kind = node.data_type
        if kind == "RGBA":
            fac = self._in(node, groups, "Factor_Float", 1)
            a, c = self._in(node, groups, "A_Color", 3), self._in(node, groups, "B_Color", 3)
            return {"Result_Color": (self._blend(node.blend_type, fac, a, c, node.clamp_factor, node.clamp_result),
                                     3)}
        if kind == "VECTOR":
            uniform = node.factor_mode == "UNIFORM"
            fac = self._in(node, groups, "Factor_Float" if uniform else "Factor_Vector", 1 if uniform else 3)
            if node.clamp_factor:
                fac = b.block([(b.math("ADD", fac + k, clamp=True), 1) for k in range(1 if uniform else 3)])
            a, c = self._in(node, groups, "A_Vector", 3), self._in(node, groups, "B_Vector", 3)
            out = b.scalar_op(O.OP_MIX_VECTOR, (fac, a, c), ins=[(fac, 1 if uniform else 3), (a, 3), (c, 3)],
                              after=(1 if uniform else 3,))
            return {"Result_Vector": (out, 3)}
        if kind == "FLOAT":
            fac = self._in(node, groups, "Factor_Float", 1)
            if node.clamp_factor:
                fac = b.math("ADD", fac, clamp=True)
            a, c = self._in(node, groups, "A_Float", 1), self._in(node, groups, "B_Float", 1)
            return {"Result_Float": (b.math("MULTIPLY_ADD", b.math("SUBTRACT", c, a), fac, a), 1)}
        self.warn(node, f"data type {kind.title()} is not supported")
        return {}

    def val_ShaderNodeMixRGB(self, node, groups):
        fac = self._in(node, groups, "Fac", 1)
        a, c = self._in(node, groups, "Color1", 3), self._in(node, groups, "Color2", 3)
        return {"Color": (self._blend(node.blend_type, fac, a, c, True, node.use_clamp), 3)}

    def _blend(self, mode, fac, a, c, clamp_factor, clamp_result):
        flags = (1 if clamp_factor else 0) | (2 if clamp_result else 0)
        return self.b.scalar_op(O.OP_MIX_COLOR, (O.BLEND[mode], fac, a, c), ins=[(fac, 1), (a, 3), (c, 3)],
                                after=(flags,))

    def val_ShaderNodeInvert(self, node, groups):
        fac, col = self._in(node, groups, "Fac", 1), self._in(node, groups, "Color", 3)
        return {"Color": (self.b.scalar_op(O.OP_INVERT, (fac, col), ins=[(fac, 1), (col, 3)]), 3)}

    def val_ShaderNodeGamma(self, node, groups):
        col, g = self._in(node, groups, "Color", 3), self._in(node, groups, "Gamma", 1)
        return {"Color": (self.b.scalar_op(O.OP_GAMMA, (col, g), ins=[(col, 3), (g, 1)]), 3)}

    def val_ShaderNodeBrightContrast(self, node, groups):
        col = self._in(node, groups, "Color", 3)
        br, co = self._in(node, groups, "Bright", 1), self._in(node, groups, "Contrast", 1)
        return {"Color": (self.b.scalar_op(O.OP_BRIGHT_CONTRAST, (col, br, co),
                                           ins=[(col, 3), (br, 1), (co, 1)]), 3)}

    def val_ShaderNodeHueSaturation(self, node, groups):
        block = self.b.block([(self._in(node, groups, n, 1), 1) for n in ("Hue", "Saturation", "Value", "Fac")])
        col = self._in(node, groups, "Color", 3)
        return {"Color": (self.b.scalar_op(O.OP_HUE_SAT, (block, col), ins=[(block, 4), (col, 3)]), 3)}

    def val_ShaderNodeLightFalloff(self, node, groups):
        """Cycles' Light Falloff: Strength times 1, the ray's length or its square, then times
        r^2 / (Smooth + r^2); rays of infinite length (the world's, a sun's) leave Strength as it is."""
        b = self.b
        strength = self._in(node, groups, "Strength", 1)
        smooth = self._in(node, groups, "Smooth", 1)        # read either way: it is handled, not ignored
        if self.infinite_rays:
            return {name: (strength, 1) for name in ("Quadratic", "Linear", "Constant")}

        def output(power):
            def compile_output():
                smoothed = b.constant_value(smooth) != 0.0
                if power == 0 and not smoothed:
                    return strength, 1
                r = b.context(O.CTX_RAY_LENGTH, 1)
                value = strength
                for _ in range(power):
                    value = b.math("MULTIPLY", value, r)
                if smoothed:
                    r2 = b.math("MULTIPLY", r, r)
                    value = b.math("MULTIPLY", value, b.math("DIVIDE", r2, b.math("ADD", smooth, r2)))
                return value, 1
            return compile_output
        return {"Quadratic": output(0), "Linear": output(1), "Constant": output(2)}

    def val_ShaderNodeBlackbody(self, node, groups):
        t = self._in(node, groups, "Temperature", 1)
        return {"Color": (self.b.scalar_op(O.OP_BLACKBODY, (t,), ins=[(t, 1)]), 3)}

    def val_ShaderNodeWavelength(self, node, groups):
        nm = self._in(node, groups, "Wavelength", 1)
        return {"Color": (self.b.scalar_op(O.OP_WAVELENGTH, (nm,), ins=[(nm, 1)]), 3)}

    def val_ShaderNodeRGBToBW(self, node, groups):
        col = self._in(node, groups, "Color", 3)
        return {"Val": (self.b.scalar_op(O.OP_RGB_TO_BW, (col,), ins=[(col, 3)], out_width=1), 1)}

    def val_ShaderNodeValToRGB(self, node, groups):
        ramp = node.color_ramp
        if ramp.color_mode != "RGB":
            self.warn(node, f"colour mode {ramp.color_mode} is not supported yet; blending in RGB")
        xs = np.linspace(0.0, 1.0, O.TABLE_SIZE)
        offset = self.library.ramp([ramp.evaluate(float(x))[:] for x in xs])
        fac = self._in(node, groups, "Fac", 1)
        kind = O.TABLE_RAMP_CONSTANT if ramp.interpolation == "CONSTANT" else O.TABLE_RAMP
        color, alpha = self.b.scalar_op(O.OP_TABLE, (offset, fac), ins=[(fac, 1)], n_out=2, after=(kind,))
        return {"Color": (color, 3), "Alpha": (alpha, 1)}

    def _curve_block(self, mapping, count):
        """The curves block (ops.CURVE_BLOCK_*): the mapping's first ``count`` curves baked over the
        range of their points and [0, 1], the others the identity; past the range a curve goes on
        along its end segments where the mapping extrapolates, else flat."""
        mapping.initialize()
        xs_all = [p.location[0] for c in list(mapping.curves)[:count] for p in c.points] + [0.0, 1.0]
        lo, hi = min(xs_all), max(xs_all)
        xs = np.linspace(lo, hi, O.TABLE_SIZE)
        tables = [[mapping.evaluate(mapping.curves[k], float(x)) for x in xs] if k < count else xs
                  for k in range(4)]
        header = [lo, hi, 1.0 if mapping.extend == "EXTRAPOLATED" else 0.0]
        return self.library.table(np.concatenate([header] + [np.asarray(t, float) for t in tables]))

    def val_ShaderNodeRGBCurve(self, node, groups):
        block = self._curve_block(node.mapping, 4)       # R, G, B, then the combined curve C
        fac, col = self._in(node, groups, "Fac", 1), self._in(node, groups, "Color", 3)
        out = self.b.scalar_op(O.OP_CURVES, (block, fac, col), ins=[(fac, 1), (col, 3)], after=(O.CURVE_RGB,))
        return {"Color": (out, 3)}

    def val_ShaderNodeVectorCurve(self, node, groups):
        block = self._curve_block(node.mapping, 3)
        fac, vec = self._in(node, groups, "Fac", 1), self._in(node, groups, "Vector", 3)
        out = self.b.scalar_op(O.OP_CURVES, (block, fac, vec), ins=[(fac, 1), (vec, 3)], after=(O.CURVE_VECTOR,))
        return {"Vector": (out, 3)}

    def val_ShaderNodeFloatCurve(self, node, groups):
        block = self._curve_block(node.mapping, 1)
        fac, x = self._in(node, groups, "Factor", 1), self._in(node, groups, "Value", 1)
        vec = self.b.block([(x, 1)] * 3)
        out = self.b.scalar_op(O.OP_CURVES, (block, fac, vec), ins=[(fac, 1), (vec, 3)], after=(O.CURVE_FLOAT,))
        return {"Value": (out, 1)}

    # -- vector ------------------------------------------------------------------------------
    def val_ShaderNodeMapping(self, node, groups):
        kind = node.vector_type
        vec = self._in(node, groups, "Vector", 3)
        loc = self._in(node, groups, "Location", 3) if kind in ("POINT", "TEXTURE") else self.b.const(0, 0, 0)
        rot, size = self._in(node, groups, "Rotation", 3), self._in(node, groups, "Scale", 3)
        out = self.b.scalar_op(O.OP_MAPPING, (O.MAPPING[kind], vec, loc, rot, size),
                               ins=[(vec, 3), (loc, 3), (rot, 3), (size, 3)])
        return {"Vector": (out, 3)}

    def val_ShaderNodeVectorMath(self, node, groups):
        b = self.b
        ins = [s for s in node.inputs]
        a, c, d = (self.input_value(node, k, 3, groups) if ins[k].enabled else b.const(0, 0, 0) for k in range(3))
        s = self.input_value(node, 3, 1, groups) if ins[3].enabled else b.const(1.0)
        vec, val = b.vector_math(node.operation, a, c, d, s)
        return {"Vector": (vec, 3), "Value": (val, 1)}

    def val_ShaderNodeBump(self, node, groups):
        b = self.b
        strength, distance = self._in(node, groups, "Strength", 1), self._in(node, groups, "Distance", 1)
        width = self._in(node, groups, "Filter Width", 1) if "Filter Width" in node.inputs else b.const(1.0)
        normal = self._normal_in(node, groups)
        heights = []
        outer = self._tap
        for tap in (0, 1, 2):
            if tap:
                b.emit(O.OP_OFFSET, (tap, width), ins=[(width, 1)])
            self._tap = tap
            heights.append(self._in(node, groups, "Height", 1))
        self._tap = outer
        b.emit(O.OP_OFFSET, (outer, width), ins=[(width, 1)])
        block = b.block([(strength, 1), (distance, 1)] + [(h, 1) for h in heights] + [(width, 1)])
        out = b.scalar_op(O.OP_BUMP, (block, normal), ins=[(block, 6), (normal, 3)], reads_context=True,
                          after=(1 if node.invert else 0,))
        return {"Normal": (out, 3)}

    def val_ShaderNodeNormalMap(self, node, groups):
        """Tangent and world space in the kernel; object space (and Blender's object and world
        spaces, y and z flipped) as the world-space map of the colour turned to world space first,
        as Cycles turns it (its normal transform)."""
        b = self.b
        space = node.space
        if space == "TANGENT" and node.uv_map:
            self.warn(node, f"UV map '{node.uv_map}': only the active UV map's tangents are exported; using them")
        strength, color = self._in(node, groups, "Strength", 1), self._in(node, groups, "Color", 3)
        if space == "TANGENT":
            b.needs.add("tangent")
        elif space != "WORLD":
            flip = -1.0 if space.startswith("BLENDER") else 1.0
            n = b.vector_math("MULTIPLY_ADD", color, b.const(2.0, 2.0 * flip, 2.0 * flip),
                              b.const(-1.0, -flip, -flip))[0]
            if space != "BLENDER_WORLD":
                n = self.transform("OBJECT", "WORLD", "NORMAL", n, node=node)
            color = b.vector_math("MULTIPLY_ADD", n, b.const(0.5, 0.5, 0.5), b.const(0.5, 0.5, 0.5))[0]
        out = b.scalar_op(O.OP_NORMAL_MAP, (O.NMAP["TANGENT" if space == "TANGENT" else "WORLD"], strength, color),
                          ins=[(strength, 1), (color, 3)], reads_context=True)
        return {"Normal": (out, 3)}

    # -- converter ---------------------------------------------------------------------------
    def val_ShaderNodeMath(self, node, groups):
        ins = node.inputs
        a = self.input_value(node, 0, 1, groups)
        c = self.input_value(node, 1, 1, groups) if ins[1].enabled else None
        d = self.input_value(node, 2, 1, groups) if ins[2].enabled else None
        return {"Value": (self.b.math(node.operation, a, c, d, clamp=node.use_clamp), 1)}

    def _map_range(self, kind, value, lo, hi, to_lo, to_hi, steps, flags):
        block = self.b.block([(hi, 1), (to_lo, 1), (to_hi, 1), (steps, 1)])
        return self.b.scalar_op(O.OP_MAP_RANGE, (kind, value, lo, block), ins=[(value, 1), (lo, 1), (block, 4)],
                                out_width=1, after=(flags,))

    def val_ShaderNodeMapRange(self, node, groups):
        """Float: inputs 0-5 (Value, From Min, From Max, To Min, To Max, Steps). Vector: inputs 6-11,
        each channel mapped on its own, as Cycles' vector node (an empty range gives To Min)."""
        kind, clamp = O.RANGE[node.interpolation_type], 1 if node.clamp else 0
        if node.data_type == "FLOAT_VECTOR":
            ins = [self.input_value(node, k, 3, groups) for k in range(6, 12)]
            return {"Vector": (self.b.block([(self._map_range(kind, *(r + c for r in ins), clamp | 2), 1)
                                             for c in range(3)]), 3)}
        ins = [self.input_value(node, k, 1, groups) for k in range(5)]
        steps = self.input_value(node, 5, 1, groups) if node.inputs[5].enabled else self.b.const(4.0)
        return {"Result": (self._map_range(kind, *ins, steps, clamp), 1)}

    def val_ShaderNodeVectorRotate(self, node, groups):
        b = self.b
        kind = node.rotation_type
        vec, centre = self._in(node, groups, "Vector", 3), self._in(node, groups, "Center", 3)
        axis = self._in(node, groups, "Axis", 3) if kind == "AXIS_ANGLE" else b.const(0.0, 0.0, 1.0)
        angle = self._in(node, groups, "Angle", 1) if kind != "EULER_XYZ" else b.const(0.0)
        rotation = self._in(node, groups, "Rotation", 3) if kind == "EULER_XYZ" else b.const(0.0, 0.0, 0.0)
        return {"Vector": (self.rotate(kind, vec, centre, axis, angle, rotation, node.invert), 3)}

    def rotate(self, kind, vec, centre, axis, angle, rotation, invert=False):
        """The Vector Rotate node's operation ``kind`` on registers."""
        b = self.b
        block = b.block([(axis, 3), (angle, 1), (rotation, 3)])
        return b.scalar_op(O.OP_VECTOR_ROTATE, (O.ROTATE[kind], vec, centre, block),
                           ins=[(vec, 3), (centre, 3), (block, 7)], after=(1 if invert else 0,))

    def val_ShaderNodeClamp(self, node, groups):
        b = self.b
        v, lo, hi = (self._in(node, groups, n, 1) for n in ("Value", "Min", "Max"))
        if node.clamp_type == "RANGE":
            lo, hi = b.math("MINIMUM", lo, hi), b.math("MAXIMUM", lo, hi)
        return {"Result": (b.math("MINIMUM", b.math("MAXIMUM", v, lo), hi), 1)}

    def _separate(self, vec, names):
        return {n: (vec + k, 1) for k, n in enumerate(names)}

    def _combine(self, node, groups, names):
        return self.b.block([(self._in(node, groups, n, 1), 1) for n in names])

    def val_ShaderNodeSeparateXYZ(self, node, groups):
        return self._separate(self._in(node, groups, "Vector", 3), ("X", "Y", "Z"))

    def val_ShaderNodeCombineXYZ(self, node, groups):
        return {"Vector": (self._combine(node, groups, ("X", "Y", "Z")), 3)}

    def val_ShaderNodeSeparateColor(self, node, groups):
        col = self._in(node, groups, "Color", 3)
        mode = getattr(node, "mode", "RGB")
        if mode != "RGB":
            col = self.b.scalar_op(O.OP_SEPARATE_HSV, (col,), ins=[(col, 3)], after=(1 if mode == "HSL" else 0,))
        return self._separate(col, ("Red", "Green", "Blue"))

    def val_ShaderNodeCombineColor(self, node, groups):
        col = self._combine(node, groups, ("Red", "Green", "Blue"))
        mode = getattr(node, "mode", "RGB")
        if mode != "RGB":
            col = self.b.scalar_op(O.OP_COMBINE_HSV, (col,), ins=[(col, 3)], after=(1 if mode == "HSL" else 0,))
        return {"Color": (col, 3)}

    def val_ShaderNodeSeparateRGB(self, node, groups):
        return self._separate(self._in(node, groups, "Image", 3), ("R", "G", "B"))

    def val_ShaderNodeCombineRGB(self, node, groups):
        return {"Image": (self._combine(node, groups, ("R", "G", "B")), 3)}

    def val_ShaderNodeSeparateHSV(self, node, groups):
        col = self._in(node, groups, "Color", 3)
        return self._separate(self.b.scalar_op(O.OP_SEPARATE_HSV, (col,), ins=[(col, 3)]), ("H", "S", "V"))

    def val_ShaderNodeCombineHSV(self, node, groups):
        hsv = self._combine(node, groups, ("H", "S", "V"))
        return {"Color": (self.b.scalar_op(O.OP_COMBINE_HSV, (hsv,), ins=[(hsv, 3)]), 3)}

    def val_ShaderNodeFresnel(self, node, groups):
        ior, n = self._in(node, groups, "IOR", 1), self._normal_in(node, groups)
        out = self.b.scalar_op(O.OP_FRESNEL, (ior, n), ins=[(ior, 1), (n, 3)], out_width=1, reads_context=True)
        return {"Fac": (out, 1)}

    def val_ShaderNodeLayerWeight(self, node, groups):
        blend, n = self._in(node, groups, "Blend", 1), self._normal_in(node, groups)
        fres, facing = self.b.scalar_op(O.OP_LAYER_WEIGHT, (blend, n), ins=[(blend, 1), (n, 3)],
                                        out_width=1, n_out=2, reads_context=True)
        return {"Fresnel": (fres, 1), "Facing": (facing, 1)}
