"""Objects that evaluate to meshes (modifiers, curves, text, instances) -> triangle arrays.

Everything is read with ``foreach_get`` into numpy. Each evaluated object is
exported once; its instances reuse the local arrays with their own matrix.
"""
import numpy as np

from ...core.kernel.ray_flags import CAMERA, DIFFUSE, GLOSSY, SHADOW, TRANSMIT
from ...core.shader.library import OBJECT_COLOR, OBJECT_INDEX, OBJECT_MATRIX, per_instance
from .object_attributes import instance_values


def _get(collection, attr, count, width, dtype):
    out = np.empty(count * width, dtype)
    if count:
        collection.foreach_get(attr, out)
    return out.reshape(count, width) if width > 1 else out


def _texspace(mesh, vertices):
    """(location, half size) of the mesh's texture space (Generated coordinates span it as 0..1)."""
    if getattr(mesh, "use_auto_texspace", True) or not hasattr(mesh, "texspace_location"):
        lo, hi = (vertices.min(axis=0), vertices.max(axis=0)) if len(vertices) else (np.zeros(3), np.zeros(3))
        loc, size = (lo + hi) / 2, (hi - lo) / 2
    else:
        loc, size = np.array(mesh.texspace_location, float), np.array(mesh.texspace_size, float)
    size = np.where(size == 0.0, 1.0, np.where(np.abs(size) < 1e-5, 1e-5, size))    # as Blender's flat axes
    return loc, size


_VALUE = {"FLOAT_COLOR": ("color", 4), "BYTE_COLOR": ("color", 4), "FLOAT_VECTOR": ("vector", 3),
          "FLOAT2": ("vector", 2), "FLOAT": ("value", 1), "INT": ("value", 1), "INT8": ("value", 1),
          "BOOLEAN": ("value", 1)}


def _mesh_attribute(mesh, name, triangles, loops, polygons):
    """Mesh attribute ``name`` ("" the render colour attribute) at each triangle corner as RGBA
    (scene-linear colours; vectors and values with alpha 1), or None where the mesh has none that
    can be read so (Cycles then reads 0)."""
    if name == "":
        colors = mesh.color_attributes
        index = getattr(colors, "render_color_index", -1)
        attr = colors[index] if 0 <= index < len(colors) else None
    else:
        attr = mesh.attributes.get(name)
    if attr is None or attr.data_type not in _VALUE or attr.domain not in ("POINT", "CORNER", "FACE"):
        return None
    key, width = _VALUE[attr.data_type]
    values = _get(attr.data, key, len(attr.data), width, np.float32).reshape(len(attr.data), width)
    rgba = np.ones((len(values), 4), np.float32)
    rgba[:, :width] = values
    if width == 1:
        rgba[:, 1:3] = values
    elif width == 2:
        rgba[:, 2] = 0.0
    if attr.domain == "POINT":
        return rgba[triangles]
    if attr.domain == "CORNER":
        return rgba[loops]
    return np.repeat(rgba[polygons][:, None], 3, axis=1)


def _radial(generated):
    """(F, 3, 9): per corner, the vectors about the X, Y and Z axes whose normal transform Cycles'
    radial tangents start from (core/kernel/shader/ops.CTX_RADIAL), in generated space."""
    x, y, z = (generated[..., k] - 0.5 for k in range(3))
    zero = np.zeros_like(x)
    return np.stack([zero, -z, y, -z, zero, x, -y, x, zero], axis=2)


class _LocalMesh:
    def __init__(self, mesh, slots, needs=frozenset(), attribute_names=()):
        mesh.calc_loop_triangles()
        tris = mesh.loop_triangles
        n_t = len(tris)
        self.vertices = _get(mesh.vertices, "co", len(mesh.vertices), 3, np.float32).astype(np.float64)
        self.triangles = _get(tris, "vertices", n_t, 3, np.int32).astype(np.int64)
        loops = _get(tris, "loops", n_t, 3, np.int32)
        slot = _get(tris, "material_index", n_t, 1, np.int32)
        corner = _get(mesh.corner_normals, "vector", len(mesh.corner_normals), 3, np.float32)
        self.normals = corner[loops].astype(np.float64) if len(corner) else None
        uv_layer = mesh.uv_layers.active
        self.uvs = None
        if uv_layer is not None:
            uv = _get(uv_layer.uv, "vector", len(uv_layer.uv), 2, np.float32)
            self.uvs = uv[loops].astype(np.float64)
        self.material_ids = np.asarray(slots, np.int64)[np.clip(slot, 0, len(slots) - 1)] if n_t else \
            np.zeros(0, np.int64)
        # Per-corner attributes for shader programs, only those its materials read (object space).
        self.attributes = {}
        corners = self.vertices[self.triangles] if needs & {"object", "generated", "radial"} else None
        if "object" in needs:
            self.attributes["object"] = corners
        if needs & {"generated", "radial"}:
            loc, size = _texspace(mesh, self.vertices)
            generated = (corners - loc) / size * 0.5 + 0.5
            if "generated" in needs:
                self.attributes["generated"] = generated
            if "radial" in needs:
                self.attributes["radial"] = _radial(generated)
        if "attributes" in needs and n_t:
            polygons = _get(tris, "polygon_index", n_t, 1, np.int32)
            table = np.zeros((n_t, 3, 4 * len(attribute_names)), np.float32)
            for k, name in enumerate(attribute_names):
                a = _mesh_attribute(mesh, name, self.triangles, loops, polygons)
                if a is not None:
                    table[:, :, 4 * k:4 * k + 4] = a
            self.attributes["attributes"] = table
        if "tangent" in needs and uv_layer is not None and n_t:
            try:
                mesh.calc_tangents(uvmap=uv_layer.name)
                t = _get(mesh.loops, "tangent", len(mesh.loops), 3, np.float32).astype(np.float64)
                sign = _get(mesh.loops, "bitangent_sign", len(mesh.loops), 1, np.float32).astype(np.float64)
                self.attributes["tangent"] = np.concatenate([t[loops], sign[loops][..., None]], axis=2)
            except RuntimeError:
                pass                   # n-gons MikkTSpace refuses: the normal map reads zero tangents


class MeshCollector:
    TYPES = {"MESH", "CURVE", "SURFACE", "FONT", "META", "CURVES", "POINTCLOUD"}

    def __init__(self, materials, log):
        self.materials = materials
        self.log = log
        self._local = {}
        self._parts = []
        self._view_layer_values = {}
        self.conversions = 0         # objects converted to a mesh (each once until forgotten)
        self.view_layer = self.scene = None     # where View Layer attributes are looked up
        self.light_groups = {}                  # the view layer's light groups: name -> index

    def begin(self):
        """Start placing instances again; the converted meshes are kept."""
        self._parts = []
        self._view_layer_values = {}

    def forget(self, name):
        """Convert object ``name`` again at its next instance (its geometry changed)."""
        self._local.pop(name, None)

    def forget_all(self):
        self._local.clear()

    def _export(self, obj):
        key = obj.name_full
        if key in self._local:
            return self._local[key]
        self.conversions += 1
        local = None
        try:
            mesh = obj.to_mesh()
        except RuntimeError as e:
            self.log.warn(obj.name, f"could not be converted to a mesh ({e}); skipped")
            mesh = None
        if mesh is not None:
            mats = [s.material for s in obj.material_slots] or list(mesh.materials) or [None]
            slots = [self.materials.index(m, obj) for m in mats]
            local = _LocalMesh(mesh, slots, self.materials.needs(slots), list(self.materials.library.attributes))
            obj.to_mesh_clear()
            if len(local.triangles) == 0:
                local = None
        self._local[key] = local
        return local

    def add(self, inst):
        obj = inst.object
        local = self._export(obj)
        if local is None:
            return
        if getattr(obj, "is_holdout", False):
            self.log.warn(obj.name, "the object's Holdout is not supported yet; give it a Holdout shader instead")
        scoped = instance_values(inst, self.materials.library.attributes, self.view_layer, self.scene,
                                 self._view_layer_values)
        self._parts.append((local, np.array(inst.matrix_world, np.float64), _ray_visibility(obj),
                            (*_object_info(inst), scoped), self.light_groups.get(getattr(obj, "lightgroup", ""), -1)))

    def arrays(self):
        verts, tris, normals, uvs, mids, rays, groups = [], [], [], [], [], [], []
        base = 0
        any_uv = any(p.uvs is not None for p, *_ in self._parts)
        for local, m, visibility, _, group in self._parts:
            rays.append(np.full(len(local.triangles), visibility, np.int64))
            groups.append(np.full(len(local.triangles), group, np.int64))
            r, t = m[:3, :3], m[:3, 3]
            identity = np.array_equal(r, np.eye(3))          # 1M-triangle meshes: skip whole-array passes
            verts.append(local.vertices + t if identity else local.vertices @ r.T + t)
            # A mirroring matrix (negative determinant) turns the winding inside out: reverse it, with
            # the corners' normals and uvs, so the geometric normal keeps facing out of the object.
            mirrored = np.linalg.det(r) < 0
            corners = [0, 2, 1] if mirrored else slice(None)
            tris.append(local.triangles[:, corners] + base)
            base += len(local.vertices)
            if local.normals is None:
                n = np.zeros((len(local.triangles), 3, 3))
            else:
                n = local.normals if identity else local.normals @ _normal_matrix(r)
            normals.append(n[:, corners] if mirrored else n)
            if local.uvs is None:
                uvs.append(np.zeros((len(local.triangles), 3, 2)) if any_uv else None)
            else:
                uvs.append(local.uvs[:, corners] if mirrored else local.uvs)
            mids.append(local.material_ids)
        if not self._parts:
            return {"vertices": None, "triangles": None, "material_ids": None, "normals": None, "uvs": None,
                    "ray_visibility": None, "attributes": {}, "triangle_groups": None}

        def joined(parts):
            return parts[0] if len(parts) == 1 else np.concatenate(parts)
        return {"vertices": joined(verts), "triangles": joined(tris), "material_ids": joined(mids),
                "normals": joined(normals), "uvs": joined(uvs) if any_uv else None, "ray_visibility": joined(rays),
                "attributes": self._attributes(), "triangle_groups": joined(groups)}

    def _attributes(self):
        """The per-corner attributes in world space where they are directions (tangents), zeros
        for the objects that lack one another object has."""
        names = {name for local, *_ in self._parts for name in local.attributes}
        out = {}
        for name in sorted(names):
            parts = []
            width = max(local.attributes[name].shape[2] for local, *_ in self._parts if name in local.attributes)
            for local, m, _, info, _ in self._parts:
                a = local.attributes.get(name)
                if a is None:
                    a = np.zeros((len(local.triangles), 3, width))
                elif a.shape[2] < width:           # exported before a later material named more attributes
                    a = np.concatenate([a, np.zeros(a.shape[:2] + (width - a.shape[2],), a.dtype)], axis=2)
                if name == "attributes":
                    a = self._with_object_info(a, info, m)
                elif name == "radial":          # normals' transform, n' = inv(R)^T n, left unnormalised
                    a = (a.reshape(-1, 3, 3, 3) @ _normal_matrix(m[:3, :3])).reshape(a.shape)
                elif name == "tangent":
                    r = m[:3, :3]
                    t = a[..., :3] @ r.T
                    length = np.linalg.norm(t, axis=2, keepdims=True)
                    sign = a[..., 3:] * (-1.0 if np.linalg.det(r) < 0 else 1.0)
                    a = np.concatenate([np.divide(t, length, out=np.zeros_like(t), where=length > 0), sign], axis=2)
                if np.linalg.det(m[:3, :3]) < 0:
                    a = a[:, [0, 2, 1]]
                parts.append(a)
            out[name] = np.concatenate(parts) if len(parts) > 1 else parts[0]
        return out

    def _with_object_info(self, table, info, matrix):
        """The attribute table of one instance with the per-instance slots the programs read filled."""
        names = self.materials.library.attributes
        slots = [(k, name) for k, name in enumerate(names) if per_instance(name) and 4 * k + 4 <= table.shape[2]]
        if not slots:
            return table
        table = table.copy()
        for k, name in slots:
            table[:, :, 4 * k:4 * k + 4] = object_info_values(info, matrix, name)
        return table


def _ray_visibility(obj):
    """The object's Object > Visibility as kernel/ray_flags.py bits (Volume Scatter has no volume to
    act on)."""
    bits = 0
    for name, bit in (("camera", CAMERA), ("diffuse", DIFFUSE), ("glossy", GLOSSY), ("transmission", TRANSMIT),
                      ("shadow", SHADOW)):
        if getattr(obj, f"visible_{name}", True):
            bits |= bit
    return bits


def _normal_matrix(r):
    """inv(R), which takes row-vector normals n to n' = inv(R)^T n (the identity for a singular R)."""
    try:
        return np.linalg.inv(r)
    except np.linalg.LinAlgError:
        return np.eye(3)


def _name_hash(name):
    """Cycles' hash_string: i = 37 i + c over the name's bytes, modulo 2^32."""
    h = 0
    for c in name.encode("utf-8"):
        h = (h * 37 + c) & 0xFFFFFFFF
    return h


def _object_info(inst):
    """What Object Info reads of one instance, kept raw: (random id or None for an object that is
    no instance, its name, colour, pass index). The values are made only where a program reads them
    (object_info_values)."""
    obj = inst.object
    return (inst.random_id & 0xFFFFFFFF if inst.is_instance else None, obj.name,
            tuple(getattr(obj, "color", (1.0, 1.0, 1.0, 1.0))), float(getattr(obj, "pass_index", 0)))


def object_info_values(info, matrix, name):
    """The RGBA of reserved attribute ``name`` (core/shader/library.OBJECT_INFO) for an instance, as
    Cycles sets Object Info: Random is the instance's random id, or for an object that is no instance
    the lookup3 hash of its name's hash and 0, over 2^32 - 1 (measured against Cycles 5.3)."""
    rid, obj_name, color, pass_index, scoped = info
    if name in scoped:
        return scoped[name]
    if name == OBJECT_COLOR:
        return color
    if name in OBJECT_MATRIX:
        return tuple(matrix[OBJECT_MATRIX.index(name), :4])
    if name == OBJECT_INDEX:
        return (pass_index, 0.0, 0.0, 0.0)
    if rid is None:
        from ...core.kernel.shader.noise import hash_uint
        rid = int(hash_uint(2, _name_hash(obj_name), 0, 0, 0))
    return (*matrix[:3, 3], rid / 0xFFFFFFFF)
