"""The core scene: flat arrays of triangles, a material table, lights, world, camera.

Coordinates are Blender's: metres, right-handed, +Z up. Colours are linear
Rec.709. Radiometric quantities follow Cycles' reading of Blender's units
(see lights.py).
"""
from dataclasses import dataclass, field

import numpy as np

from .camera import Camera
from .kernel.ray_flags import ALL_RAYS, CAMERA, RAY_VISIBILITY, SHADOW
from .materials import DEFAULT_MATERIAL
from .world import World

LAMP_VISIBILITY = RAY_VISIBILITY[1:]     # a lamp the camera does not see unless asked, as Blender's default


@dataclass
class PointLight:
    """A point (radius 0) or a Lambertian sphere light of total power ``power`` W. With
    ``soft_falloff`` (Blender's default) a radius gives Cycles' soft point light instead: a disk
    of that radius facing the shading point, radiance P / (4 pi^2 r^2)."""
    position: tuple
    power: tuple                  # RGB watts (colour x energy)
    radius: float = 0.0
    name: str = "Point"
    soft_falloff: bool = False
    # A spot: the cone's axis (the direction light travels), half-angle and blend, as Blender's.
    # Intensity as a point light of equal power, times smoothstep((cos - cos_half) / (blend (1 - cos_half))).
    spot_direction: tuple = None
    spot_half_angle: float = np.pi
    spot_blend: float = 0.0
    cast_shadow: bool = True      # False: its light passes through everything (Blender's Cast Shadow)
    use_mis: bool = True          # False: reached by light samples only (Cycles' Multiple Importance)
    visible_to: tuple = LAMP_VISIBILITY  # the Ray Visibility that is on (kernel/ray_flags.py)
    light_group: int = -1         # its index in Scene.light_groups (-1: none)
    # A node graph that varies over the lamp or with distance: its Program, whose emission multiplies
    # ``power`` where a ray reaches the lamp (None: power is all), and the lamp's 4x4 light-to-world
    # transform, whose axes its UV is taken in (None: the world's).
    emission: object = None
    matrix: np.ndarray = None


@dataclass
class SunLight:
    """A distant light; ``direction`` is the direction light travels in."""
    direction: tuple
    irradiance: tuple             # RGB W/m^2 (colour x strength)
    angle: float = 0.0            # full apparent diameter, radians
    name: str = "Sun"
    cast_shadow: bool = True
    use_mis: bool = True
    visible_to: tuple = LAMP_VISIBILITY
    light_group: int = -1
    emission: object = None       # as PointLight's
    matrix: np.ndarray = None


@dataclass
class AreaLight:
    """A one-sided rectangle, or an ellipse with diameters size_x and size_y (``shape`` "ELLIPSE"; a
    disk where they are equal), emitting along the local -Z axis of ``matrix``."""
    matrix: np.ndarray            # 4x4 light-to-world
    size_x: float
    size_y: float
    power: tuple                  # RGB watts
    name: str = "Area"
    shape: str = "RECTANGLE"      # RECTANGLE | ELLIPSE
    spread: float = np.pi         # Blender's Spread: the beam's full angle, radians (pi: Lambertian)
    cast_shadow: bool = True
    use_mis: bool = True
    visible_to: tuple = LAMP_VISIBILITY
    light_group: int = -1
    emission: object = None       # as PointLight's


@dataclass
class ValidationReport:
    nonfinite_vertices: int = 0
    degenerate_triangles: int = 0
    bad_indices: int = 0
    bad_material_ids: int = 0
    bad_normals: int = 0
    duplicate_triangles: int = 0
    bad_lights: int = 0
    messages: list = field(default_factory=list)

    @property
    def dropped_triangles(self):
        return self.nonfinite_vertices + self.degenerate_triangles + self.bad_indices + self.duplicate_triangles

    def __str__(self):
        return "; ".join(self.messages) if self.messages else "scene valid"


class Scene:
    """Triangles (with optional per-corner normals and UVs), materials, lights, world, camera.

    Invalid input is repaired or dropped on construction, never raised; what was
    done is in ``self.report``. ``light_groups`` names Blender's light groups (a pass each); the
    lights, the world and ``triangle_groups`` (per triangle: its object's) index them, -1 for none.
    ``ray_visibility`` (per triangle: its object's Object > Visibility, kernel/ray_flags.py bits of
    ALL_RAYS | SHADOW; None: seen by all) hides triangles from kinds of ray; ``camera_visible`` (bool
    per triangle) is its camera bit alone.
    """

    def __init__(self, vertices=None, triangles=None, material_ids=None, materials=None,
                 normals=None, uvs=None, lights=(), world=(0.0, 0.0, 0.0), camera=None,
                 camera_visible=None, attributes=None, light_groups=(), triangle_groups=None, ray_visibility=None):
        self.report = ValidationReport()
        self.light_groups = tuple(light_groups)
        self.materials = list(materials) if materials else [DEFAULT_MATERIAL]
        self._table_size = len(self.materials)      # the caller's table, without a default appended below
        verts = np.zeros((0, 3)) if vertices is None else np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        tris = np.zeros((0, 3), np.int64) if triangles is None else np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        n_tri = len(tris)
        mids = np.zeros(n_tri, np.int64) if material_ids is None else np.asarray(material_ids, np.int64).reshape(-1)
        if len(mids) != n_tri:
            raise ValueError(f"material_ids has {len(mids)} entries for {n_tri} triangles")
        self._set_geometry(verts, tris, mids, normals, uvs, camera_visible, attributes, triangle_groups,
                           ray_visibility)
        self.lights = self._validate_lights(lights)
        self.background = world if isinstance(world, World) else World(world)
        if self.background.problem:
            self.report.messages.append(self.background.problem)
        self.camera = camera if camera is not None else Camera()
        self.geometry_revision = 0

    # -- geometry -----------------------------------------------------------------
    def _set_geometry(self, verts, tris, mids, normals, uvs, camera_visible, attributes=None, triangle_groups=None,
                      ray_visibility=None):
        from .kernel import geometry as g  # numba loads with the first scene, not with core
        r = self.report
        verts = np.ascontiguousarray(verts, np.float64)
        tris = np.ascontiguousarray(tris, np.int64)
        status, corners, cross, area2 = g.empty(len(tris))
        g.check_triangles(verts, tris, status, corners, cross, area2)
        r.bad_indices = int((status == g.TRI_BAD_INDEX).sum())
        r.nonfinite_vertices = int((status == g.TRI_NONFINITE).sum())
        r.degenerate_triangles = int((status == g.TRI_DEGENERATE).sum())
        keep = status == g.TRI_OK
        # Faces on the same three vertices (either winding) z-fight; the first one is kept.
        kept = np.flatnonzero(keep)
        if len(kept):
            tri = np.sort(tris[kept], axis=1).astype(np.int64)
            width = max(int(tri.max()).bit_length(), 1)
            if 3 * width <= 63:
                key = (tri[:, 0] << (2 * width)) | (tri[:, 1] << width) | tri[:, 2]
                _, first = np.unique(key, return_index=True)
            else:
                _, first = np.unique(tri, axis=0, return_index=True)
            dup = np.ones(len(kept), bool)
            dup[first] = False
            r.duplicate_triangles = int(dup.sum())
            keep[kept[dup]] = False
        for count, what in ((r.bad_indices, "with out-of-range vertex indices"),
                            (r.nonfinite_vertices, "with NaN/Inf vertices"),
                            (r.degenerate_triangles, "with zero area"),
                            (r.duplicate_triangles, "duplicating another triangle")):
            if count:
                r.messages.append(f"dropped {count} triangle(s) {what}")

        self.corners = corners[keep]                       # (F, 3, 3) float64
        self.triangles = tris[keep]
        self.vertices = verts
        ng = cross[keep] / area2[keep, None]
        self.geometric_normals = ng
        self.areas = 0.5 * area2[keep]
        self.materials = self.materials[:self._table_size]
        bad_mid = (mids[keep] < 0) | (mids[keep] >= len(self.materials))
        r.bad_material_ids = int(bad_mid.sum())
        if r.bad_material_ids:
            r.messages.append(f"{r.bad_material_ids} triangle(s) had an invalid material index; "
                              "using the default material")
            self.materials.append(DEFAULT_MATERIAL)
        self.material_ids = np.where(bad_mid, len(self.materials) - 1, mids[keep]).astype(np.int32)
        # Per-triangle ray visibility (Blender's Object > Visibility), None where every ray sees all.
        vis = np.full(len(tris), ALL_RAYS | SHADOW, np.int64) if ray_visibility is None else \
            np.asarray(ray_visibility, np.int64).reshape(-1).copy()
        if camera_visible is not None:
            vis[~np.asarray(camera_visible, bool).reshape(-1)] &= ~CAMERA
        vis = vis[keep]
        self.ray_visibility = None if (vis == ALL_RAYS | SHADOW).all() else vis
        groups = np.full(len(tris), -1, np.int64) if triangle_groups is None else \
            np.asarray(triangle_groups, np.int64).reshape(-1)
        self.triangle_groups = np.where(groups < len(self.light_groups), groups, -1)[keep]

        self.normals = None
        if normals is not None:
            n = np.empty((len(ng), 3, 3))
            r.bad_normals = g.unit_corner_normals(np.ascontiguousarray(normals, np.float64).reshape(len(tris), 3, 3),
                                                  keep, ng, n)
            if r.bad_normals:
                r.messages.append(f"{r.bad_normals} shading normal(s) were invalid; using the face normal")
            self.normals = n
        self.uvs = None
        if uvs is not None:
            uv = np.asarray(uvs, np.float64).reshape(len(tris), 3, 2)[keep]
            self.uvs = np.where(np.isfinite(uv), uv, 0.0)
        # Per-corner attributes for shader programs: "generated" and "object" (F, 3, 3) texture
        # coordinates, "tangent" (F, 3, 4) the UV map's tangent (world) and bitangent sign, "radial"
        # (F, 3, 9) the radial tangents' vectors (world; core/kernel/shader/ops.CTX_RADIAL).
        self.attributes = {}
        for name, a in (attributes or {}).items():
            a = np.asarray(a, np.float64)
            a = a.reshape(len(tris), 3, -1)[keep]
            self.attributes[name] = np.where(np.isfinite(a), a, 0.0)

    def set_geometry(self, vertices, triangles, material_ids=None, normals=None, uvs=None, camera_visible=None,
                     attributes=None, triangle_groups=None, ray_visibility=None):
        """Replace the triangles; renderers rebuild their accelerator on the next render."""
        verts = np.zeros((0, 3)) if vertices is None else np.asarray(vertices, np.float64).reshape(-1, 3)
        tris = np.zeros((0, 3), np.int64) if triangles is None else np.asarray(triangles, np.int64).reshape(-1, 3)
        mids = np.zeros(len(tris), np.int64) if material_ids is None else np.asarray(material_ids, np.int64)
        self.report = ValidationReport()
        self._set_geometry(verts, tris, mids, normals, uvs, camera_visible, attributes, triangle_groups,
                           ray_visibility)
        self.geometry_revision += 1

    def set_materials(self, materials):
        """Replace the material table, slot for slot: the triangles' material ids stay (those beyond
        it take the default material)."""
        self.materials = list(materials) if materials else [DEFAULT_MATERIAL]
        self._table_size = len(self.materials)
        beyond = self.material_ids >= self._table_size
        if beyond.any():
            self.materials.append(DEFAULT_MATERIAL)
            self.material_ids = np.where(beyond, self._table_size, self.material_ids).astype(np.int32)

    def set_lights(self, lights):
        self.lights = self._validate_lights(lights)

    def set_world(self, world):
        self.background = world if isinstance(world, World) else World(world)

    # -- lights -------------------------------------------------------------------
    def _validate_lights(self, lights):
        good = []
        for light in lights:
            problem = _light_problem(light)
            if problem:
                self.report.bad_lights += 1
                self.report.messages.append(f"light '{light.name}' ignored: {problem}")
            else:
                good.append(light)
        return good

    @property
    def world(self):
        """The world's radiance as one colour: a constant world's, or a world shader's mean
        (``background`` is the World itself)."""
        return self.background.color

    @property
    def triangle_count(self):
        return len(self.corners)

    def emissive_triangles(self, materials=None):
        """The triangles whose material emits: a constant emission above 0 or one that varies
        (``materials``: the MaterialTable that renders them, the scene's own by default)."""
        if materials is None:
            from .materials import MaterialTable
            materials = MaterialTable(self.materials)
        emits = (materials.emission.max(axis=1) > 0) | materials.emission_varying
        return np.flatnonzero(emits[self.material_ids]) if len(emits) else np.zeros(0, np.int64)


def _light_problem(light):
    power = np.asarray(getattr(light, "power", getattr(light, "irradiance", 0.0)), np.float64)
    if not np.all(np.isfinite(power)) or np.any(power < 0):
        return "its power is not finite and non-negative"
    if np.all(power == 0):
        return "its power is zero"
    if isinstance(light, AreaLight):
        m = np.asarray(light.matrix, np.float64)
        if not np.all(np.isfinite(m)):
            return "its transform is invalid"
        if not (light.size_x > 0 and light.size_y > 0) or np.linalg.norm(np.cross(m[:3, 0], m[:3, 1])) == 0:
            return "it has zero size (its size or its object's scale)"
    elif isinstance(light, PointLight):
        if not np.all(np.isfinite(light.position)) or not np.isfinite(light.radius) or light.radius < 0:
            return "its position or radius is invalid"
    elif isinstance(light, SunLight):
        d = np.asarray(light.direction, np.float64)
        if not np.all(np.isfinite(d)) or np.linalg.norm(d) == 0 or not (0 <= light.angle < np.pi):
            return "its direction or angle is invalid"
    return None
