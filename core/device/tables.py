"""Scene -> the flat arrays the megakernel reads (core/kernel/integrator/megakernel.py), as named
tuples: numba compiles attribute reads of a named tuple into plain loads.

Everything is camera-relative (positions minus ``origin_shift``), like the Embree scene.
"""
from collections import namedtuple

import numpy as np

from ..kernel.integrator import params as P

# The per-corner attributes shader programs read are empty (0, 3, k) where no program needs them.
# object_attributes: the object-space position (3 columns), then the mesh attributes the programs
# read, RGBA each. One field for both: each field of this tuple costs every kernel speed (the
# megakernel lost a third of its samples/s to an eleventh field).
Geometry = namedtuple("Geometry", "scene corners ng normals material_ids visibility uvs generated "
                                  "object_attributes tangents")
# world_row: the world's row in the table (-1: not sampled); world_shader: its program's index in the
# Shaders table (-1: a constant world, radiance ``world``).
Lights = namedtuple("Lights", "tag rows tris prims hit_rows escape_rows world world_row world_shader "
                              "env_marginal env_conditional tree_nodes tree_links tree_leaf tree_distant")
RadianceCache = namedtuple("RadianceCache", "m offset values vertex_offset vertex value")
FilmTarget = namedtuple("FilmTarget",
                        "sum sum_sq count pass_sum depth normal albedo aov_count alpha nonfinite negative rays")

_I64 = np.zeros(0, np.int64)


def _f64(a, shape=None):
    a = np.ascontiguousarray(a, np.float64)
    return a if shape is None else a.reshape(shape)


def _object_attributes(scene, needs):
    """Geometry.object_attributes: the object position (zeros where only attributes are read), then
    the mesh attributes."""
    position = _attribute(scene, "object", needs, 3, np.float32)
    a = scene.attributes.get("attributes")
    if "attributes" not in needs or a is None or a.shape[2] == 0:
        return position
    if position.shape[0] == 0:
        position = np.zeros((scene.triangle_count, 3, 3), np.float32)
    return np.ascontiguousarray(np.concatenate([position, a.reshape(scene.triangle_count, 3, -1)], axis=2),
                                np.float32)


def _attribute(scene, name, needs, width, dtype):
    a = scene.uvs if name == "uv" else scene.attributes.get(name)
    if name not in needs or a is None:
        return np.zeros((0, 3, width), dtype)
    return np.ascontiguousarray(a, dtype).reshape(scene.triangle_count, 3, width)


def _tangents(scene, needs):
    """Geometry.tangents: the UV map's tangent and sign (zeros where only the radial ones are
    read), then the radial tangents' vectors (core/kernel/shader/ops.CTX_RADIAL)."""
    uv = _attribute(scene, "tangent", needs, 4, np.float32)
    radial = _attribute(scene, "radial", needs, 9, np.float32)
    if radial.shape[0] == 0:
        return uv
    if uv.shape[0] == 0:
        uv = np.zeros((scene.triangle_count, 3, 4), np.float32)
    return np.ascontiguousarray(np.concatenate([uv, radial], axis=2), np.float32)


def geometry(scene, embree_scene, origin_shift, needs=frozenset()):
    """``needs``: the per-corner attributes the shader programs read (uv, generated, object, tangent, radial,
    and "attributes": the mesh attributes of Attribute and Color Attribute nodes, RGBA each)."""
    n = scene.triangle_count
    corners = np.ascontiguousarray(scene.corners - origin_shift, np.float32).reshape(n, 3, 3)
    normals = np.zeros((0, 3, 3)) if scene.normals is None else _f64(scene.normals, (n, 3, 3))
    visible = np.zeros(0, np.int64) if scene.ray_visibility is None else np.ascontiguousarray(scene.ray_visibility,
                                                                                            np.int64)
    return Geometry(np.uint64(embree_scene.handle or 0), corners, _f64(scene.geometric_normals, (n, 3)), normals,
                    np.ascontiguousarray(scene.material_ids, np.int64), visible,
                    _attribute(scene, "uv", needs, 2, np.float64),
                    _attribute(scene, "generated", needs, 3, np.float32),
                    _object_attributes(scene, needs),
                    _tangents(scene, needs))


def lights(light_set, world_shader=-1):
    """A LightSet's table with the rows a ray can hit (spheres, disks, rectangles) and the sun discs
    it meets on leaving; ``world_shader`` is the world program's index in the Shaders table."""
    t = light_set.table
    return Lights(np.ascontiguousarray(t.tag, np.int64), _f64(t.rows), _f64(t.tris), _f64(t.prims),
                  np.ascontiguousarray(light_set.hit_rows, np.int64),
                  np.ascontiguousarray(light_set.escape_rows, np.int64), _f64(light_set.world, (3,)),
                  int(light_set.world_row), int(world_shader), _f64(t.env_marginal), _f64(t.env_conditional),
                  _f64(light_set.tree.nodes), np.ascontiguousarray(light_set.tree.links, np.int64),
                  # An empty leaf map says the tree does not pick (it still finds the lamps rays cross). Not
                  # a flag of its own: one more field in this tuple cost the megakernel a quarter of its speed.
                  np.ascontiguousarray(light_set.tree.leaf if light_set.tree_pick else _I64, np.int64),
                  np.ascontiguousarray(light_set.tree.distant, np.int64))


def radiance_cache(lookup):
    """A radiosity PatchLookup as flat arrays, and its kind (params.TERMINAL_*)."""
    if lookup is None:
        return RadianceCache(_I64, _I64, np.zeros((0, 3)), _I64, _I64, np.zeros((0, 2, 3))), P.TERMINAL_NONE
    field = lookup.field
    patches = field.patches
    m, offset = np.ascontiguousarray(patches.m, np.int64), np.ascontiguousarray(patches.offset, np.int64)
    if hasattr(field, "vertex"):         # interpolated (SMOOTH)
        c = field.value.shape[2]
        return (RadianceCache(m, offset, np.zeros((0, c)), np.ascontiguousarray(field.offset, np.int64),
                              np.ascontiguousarray(field.vertex, np.int64), _f64(field.value)), P.TERMINAL_SMOOTH)
    c = field.values.shape[1]
    return (RadianceCache(m, offset, _f64(field.values), _I64, _I64, np.zeros((0, 2, c))), P.TERMINAL_FLAT)


def camera(cam, width, height, origin_shift):
    """The camera's parameters in params.CAM_* slots."""
    out = np.zeros(P.N_CAMERA)
    out[P.CAM_ROT:P.CAM_ROT + 9] = cam.matrix[:3, :3].ravel()
    out[P.CAM_POS:P.CAM_POS + 3] = cam.matrix[:3, 3] - origin_shift
    out[P.CAM_FORWARD:P.CAM_FORWARD + 3] = cam.forward
    out[P.CAM_ORTHO] = 1.0 if cam.projection == "ORTHO" else 0.0
    out[P.CAM_TAN_HALF_FOV] = np.tan(0.5 * cam.fov)
    out[P.CAM_ORTHO_HALF] = 0.5 * cam.ortho_scale
    out[P.CAM_PLANE:P.CAM_PLANE + 2] = cam.plane_scale(width, height)
    out[P.CAM_SHIFT:P.CAM_SHIFT + 2] = cam.shift
    out[P.CAM_CLIP:P.CAM_CLIP + 2] = cam.clip_start, cam.clip_end
    out[P.CAM_APERTURE] = cam.aperture_radius
    out[P.CAM_FOCUS] = cam.focus_distance
    out[P.CAM_BLADES] = cam.blades
    out[P.CAM_BLADE_ROTATION] = cam.blade_rotation
    return out


def film_target(film, nonfinite, negative, rays):
    """The film's arrays, written in place by the kernel; ``nonfinite`` and ``negative`` (pixels,)
    and ``rays`` (pixels, 2) int64 count the samples dropped for not being finite, the samples with a
    negative component, and the closest-hit and shadow rays cast."""
    bounce = film.pass_sum if film.pass_sum is not None else np.zeros((0, film.pixel_count, 3))
    a = film.aov_sum
    return FilmTarget(film.sum, film.sum_sq, film.count, bounce, a["depth"], a["normal"], a["albedo"],
                      film.aov_count, film.alpha_sum, nonfinite, negative, rays)
