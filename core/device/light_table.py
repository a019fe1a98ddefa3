"""The light table the light kernels read (layout in core/kernel/light/layout.py), built host-side
from the scene's lamps, its emissive triangles and the world, with Blender's units converted to the
radiance (or intensity) each light emits, as Cycles reads them (see core/lights.py).

Rows, in this order: points and spots without soft falloff, soft points and spots, suns,
rectangles, ellipses, then one row for all emissive triangles and one for the world where they exist.
"""
from dataclasses import dataclass

import numpy as np

from ..kernel.light import layout as L
from ..kernel.ray_flags import ALL_RAYS, DIFFUSE, GLOSSY, TRANSMIT, lobes_seen, visibility_masks
from ..scene import AreaLight, PointLight, SunLight
from ..vecmath import LUMINANCE


@dataclass
class LightTable:
    tag: np.ndarray           # (L,) int64 type tags
    rows: np.ndarray          # (L, ROW_WIDTH) float64
    tris: np.ndarray          # (T, TRI_WIDTH) float64 emissive triangles
    prims: np.ndarray         # (F, PRIM_WIDTH) by scene triangle id: pick probability, area, light group
    names: list               # feature name of each row: point, disk, sun, rect, ellipse, triangles, world
    env_marginal: np.ndarray  # the world map's CDFs (kernel/light/world.py); empty: uniform
    env_conditional: np.ndarray

    @property
    def count(self):
        return len(self.tag)


def _unit(v):
    v = np.asarray(v, np.float64)
    return v / max(np.linalg.norm(v), 1e-300)


def _point_row(row, lamp, shift):
    r = float(lamp.radius)
    power = np.asarray(lamp.power, np.float64)
    soft = lamp.soft_falloff and r > 0
    row[L.POS:L.POS + 3] = np.asarray(lamp.position, np.float64) - shift
    row[L.RADIUS] = r
    row[L.SOFT] = 1.0 if soft else 0.0
    row[L.AREA] = np.pi * r * r if soft else 0.0
    # A sphere's (and the soft disk's) radiance, or a delta point's intensity.
    row[L.LE:L.LE + 3] = power / (4 * np.pi ** 2 * r * r) if r > 0 else power / (4 * np.pi)
    if lamp.spot_direction is None:
        return L.POINT
    cos_half = np.cos(lamp.spot_half_angle)
    row[L.DIR:L.DIR + 3] = _unit(lamp.spot_direction)
    row[L.SPOT_COS_HALF] = cos_half
    row[L.SPOT_SMOOTH] = lamp.spot_blend * (1.0 - cos_half)
    return L.SPOT


def _sun_row(row, lamp):
    half = 0.5 * lamp.angle
    e = np.asarray(lamp.irradiance, np.float64)
    row[L.DIR:L.DIR + 3] = -_unit(lamp.direction)
    row[L.SUN_ONE_MINUS_COS] = 2.0 * np.sin(0.5 * half) ** 2            # 1 - cos(half), stable
    row[L.LE:L.LE + 3] = e / (np.pi * max(np.sin(half) ** 2, 1e-300)) if half > 0 else e
    return L.SUN


def _rect_edges(lamp):
    m = np.asarray(lamp.matrix, np.float64)
    ax, ay = m[:3, 0], m[:3, 1]
    return _unit(ax) * lamp.size_x * np.linalg.norm(ax), _unit(ay) * lamp.size_y * np.linalg.norm(ay)


def _area_row(row, lamp, shift):
    """A rectangle's row (edges), or an ellipse's (diameters, area pi/4 of the rectangle's)."""
    m = np.asarray(lamp.matrix, np.float64)
    u, v = _rect_edges(lamp)
    # Along local -Z: -(u x v), turned round where the matrix mirrors (u x v is then +Z).
    n = -np.cross(u, v) * np.sign(np.linalg.det(m[:3, :3]))
    spanned = np.linalg.norm(n)
    area = spanned * (np.pi / 4 if lamp.shape == "ELLIPSE" else 1.0)
    row[L.POS:L.POS + 3] = m[:3, 3] - shift
    row[L.DIR:L.DIR + 3] = n / max(spanned, 1e-300)
    row[L.EDGE_U:L.EDGE_U + 3] = u
    row[L.EDGE_V:L.EDGE_V + 3] = v
    row[L.AREA] = area
    row[L.LE:L.LE + 3] = np.asarray(lamp.power, np.float64) / (np.pi * max(area, 1e-300))
    row[L.ORTHOGONAL] = float(abs(u @ v) <= 1e-6 * np.linalg.norm(u) * np.linalg.norm(v))
    if lamp.spread < np.pi:
        # Cycles' spread (scene/light.cpp): half angle a, at least 0.05 degrees; the attenuation
        # (tan a - tan theta) / (tan a - a) keeps the lamp's power.
        a = 0.5 * max(float(lamp.spread), np.radians(0.1))
        row[L.SPREAD_TAN] = np.tan(a)
        row[L.SPREAD_NORM] = 1.0 / (np.tan(a) - a)
    return L.ELLIPSE if lamp.shape == "ELLIPSE" else L.RECT


# A varying emitter's triangle is picked with at least this fraction of its material's mean weight,
# so no part of it that emits goes unsampled where the estimate's four points miss it.
_VARYING_FLOOR = 0.05


def _emitted(scene, materials, emissive, estimate):
    """(Le (E, 3), pick weight (E,)) of the emissive triangles: the radiance, or where it varies the
    estimate's (``estimate``: prims -> their mean Le; None: the material's constant value)."""
    mids = scene.material_ids[emissive]
    Le = materials.emission[mids].astype(np.float64)
    varying = materials.emission_varying[mids]
    if varying.any() and estimate is not None:
        Le[varying] = estimate(emissive[varying])
    w = scene.areas[emissive] * (Le @ LUMINANCE)
    for m in np.unique(mids[varying]):
        own = mids == m
        w[own] = np.maximum(w[own], _VARYING_FLOOR * w[own].mean() + 1e-300)
    return Le, w


def _triangle_table(scene, shift, materials, emissive, Le, w):
    """(tris, prims): the emissive triangles' rows, and what a hit on each scene triangle reads."""
    tris = np.zeros((len(emissive), L.TRI_WIDTH))
    prims = np.zeros((scene.triangle_count, L.PRIM_WIDTH))
    prims[:, L.PRIM_AREA] = scene.areas
    prims[:, L.PRIM_GROUP] = scene.triangle_groups
    if len(emissive) == 0:
        return tris, prims
    area = scene.areas[emissive]
    prob = w / w.sum()
    mids = scene.material_ids[emissive]
    tris[:, L.CORNER0:L.CORNER2 + 3] = (scene.corners[emissive] - shift).reshape(-1, 9)
    tris[:, L.TRI_NORMAL:L.TRI_NORMAL + 3] = scene.geometric_normals[emissive]
    tris[:, L.TRI_LE:L.TRI_LE + 3] = Le
    tris[:, L.TRI_AREA] = area
    tris[:, L.TRI_PROB] = prob
    tris[:, L.TRI_CDF] = np.cumsum(w) / w.sum()
    tris[:, L.TRI_PRIM] = emissive
    tris[:, L.TRI_SHADER] = np.where(materials.emission_varying[mids], mids, -1)
    tris[:, L.TRI_GROUP] = scene.triangle_groups[emissive]
    tris[:, L.TRI_LOBES_SEEN] = -1 if scene.ray_visibility is None else lobes_seen(scene.ray_visibility[emissive])
    prims[emissive, L.PRIM_PROB] = prob
    return tris, prims


def _triangles_row(row, scene, shift, emissive, Le, w):
    """What the light pick's importance reads of the emissive triangles as one light: their
    power-weighted centre, their mean radiance and their total area."""
    area = scene.areas[emissive]
    centre = scene.corners[emissive].mean(axis=1)
    row[L.POS:L.POS + 3] = (w[:, None] * centre).sum(axis=0) / w.sum() - shift
    row[L.LE:L.LE + 3] = (area[:, None] * Le).sum(axis=0) / area.sum()
    row[L.AREA] = area.sum()


def _lamp_axes(row, lamp):
    """The rows of the inverse of the lamp's 3x3 transform (the identity without one): the axes a
    varying node graph's UV is taken in (kernel/light/surface.py)."""
    m = getattr(lamp, "matrix", None)
    # The pseudo-inverse: a lamp scaled to 0 on an axis reads 0 along it.
    row[L.LOCAL:L.LOCAL + 9] = np.linalg.pinv(np.eye(3) if m is None else np.asarray(m, np.float64)[:3, :3]).ravel()


def build(scene, origin_shift, materials, lamps=None, triangles=True, estimate=None, constant_world=True,
          lamp_shaders=None):
    """The table of ``lamps`` (default the scene's), the emissive triangles (unless ``triangles`` is
    False) and the world, positions relative to ``origin_shift``. ``estimate``: prims -> the mean
    radiance of those of them whose emission varies (core/shader/emission.py), their pick weight.
    ``constant_world`` False leaves a world that does not vary out (World.sampled). ``lamp_shaders``:
    {id of a lamp's emission Program: its index in the Shaders table}; a lamp whose graph is not in it
    emits its power alone."""
    shift = np.asarray(origin_shift, np.float64)
    lamps = scene.lights if lamps is None else lamps
    points = [lamp for lamp in lamps if isinstance(lamp, PointLight)]
    ordered = ([(lamp, "point") for lamp in points if not (lamp.soft_falloff and lamp.radius > 0)]
               + [(lamp, "disk") for lamp in points if lamp.soft_falloff and lamp.radius > 0]
               + [(lamp, "sun") for lamp in lamps if isinstance(lamp, SunLight)]
               + [(lamp, "rect") for lamp in lamps if isinstance(lamp, AreaLight) and lamp.shape != "ELLIPSE"
                  and np.linalg.norm(np.cross(*_rect_edges(lamp))) > 0]    # a transform scaled to 0: no light
               + [(lamp, "ellipse") for lamp in lamps if isinstance(lamp, AreaLight) and lamp.shape == "ELLIPSE"
                  and np.linalg.norm(np.cross(*_rect_edges(lamp))) > 0])
    emissive = scene.emissive_triangles(materials) if triangles else np.zeros(0, np.int64)
    if scene.ray_visibility is not None:     # an object no BSDF ray sees is no light (as in Cycles)
        emissive = emissive[scene.ray_visibility[emissive] & (DIFFUSE | GLOSSY | TRANSMIT) != 0]
    Le, w = _emitted(scene, materials, emissive, estimate)
    if not w.sum() > 0:                      # nothing emits after all: no triangle light
        emissive, Le, w = emissive[:0], Le[:0], w[:0]
    background = scene.background
    world = np.asarray(background.color, np.float64)
    names = [name for _, name in ordered] + (["triangles"] if len(emissive) else []) \
        + (["world"] if background.sampled(constant_world) else [])

    rows = np.zeros((len(names), L.ROW_WIDTH))
    rows[:, L.RAYS_SEEN], rows[:, L.LOBES_SEEN], rows[:, L.GROUP] = ALL_RAYS, -1, -1
    rows[:, L.SHADER], rows[:, L.SHADER_SCALE] = -1, 1
    tag = np.zeros(len(names), np.int64)
    for k, (lamp, name) in enumerate(ordered):
        rows[k, L.GROUP] = lamp.light_group
        rows[k, L.SHADER] = (lamp_shaders or {}).get(id(lamp.emission), -1)
        _lamp_axes(rows[k], lamp)
        rows[k, L.NO_SHADOW] = 0.0 if lamp.cast_shadow else 1.0
        rows[k, L.NO_MIS] = 0.0 if lamp.use_mis else 1.0
        rows[k, L.RAYS_SEEN], rows[k, L.LOBES_SEEN] = visibility_masks(lamp.visible_to)
        if name == "sun":
            tag[k] = _sun_row(rows[k], lamp)
        elif name in ("rect", "ellipse"):
            tag[k] = _area_row(rows[k], lamp, shift)
        else:
            tag[k] = _point_row(rows[k], lamp, shift)
    k = len(ordered)
    if len(emissive):
        tag[k] = L.TRIANGLES
        _triangles_row(rows[k], scene, shift, emissive, Le, w)
        k += 1
    marginal, conditional = np.zeros(0), np.zeros((0, 1))
    if background.sampled(constant_world):
        tag[k] = L.WORLD
        rows[k, L.GROUP] = background.light_group
        rows[k, L.LE:L.LE + 3] = world
        rows[k, L.RAYS_SEEN], rows[k, L.LOBES_SEEN] = visibility_masks(background.visible_to)
        m = background.importance_map()
        if m is not None:
            marginal, conditional = m.marginal, m.conditional
    tris, prims = _triangle_table(scene, shift, materials, emissive, Le, w)
    return LightTable(tag, rows, tris, prims, names, marginal, conditional)
