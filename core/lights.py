"""Emitters Le and their sampling, in Blender's units as Cycles reads them.

* point, radius 0: intensity I = P / (4 pi) W/sr (a delta light);
* point, radius r: a Lambertian sphere of power P, radiance P / (4 pi^2 r^2),
  sampled by the cone it subtends; with soft falloff (Blender's default) Cycles'
  model instead: a disk of radius r facing the shading point, same radiance;
* sun: irradiance E at normal incidence; angle a > 0 gives a disc of radiance
  E / (pi sin^2(a/2)), sampled as a cone;
* area (rectangle): one-sided, radiance P / (pi A), sampled uniformly in the solid angle
  it subtends (spherical rectangles), by area where it looks tiny or edge-on;
* emissive triangles: their material's radiance on both sides, chosen in
  proportion to area x luminance;
* world: uniform radiance, sampled over the sphere; or a world shader, sampled from its luminance
  map (core/world.py).

One light "entry" (an analytic light, all emissive triangles, or the world) is
picked for next-event estimation by its estimated irradiance (kernel/light/importance.py).
``sample`` returns solid-angle densities that include that choice, and the ``*_pdf``
functions give the same density for a ray found by BSDF sampling, for MIS.

Lights are not geometry: they cast no shadows, and rays pass through them
(Cycles does the same), collecting their emission on the way.

The math of each light lives in one kernel module of core/kernel/light/ (sample, hit and pdf
together); core/device/light_table.py builds the table they read; this module runs them over
batches of points for host code (radiosity's lamp term, tests); the megakernel calls them directly.
"""
import numpy as np

from .device import light_table, light_tree
from .kernel.light.layout import (
    DIR,
    ELLIPSE,
    LE,
    POINT,
    RADIUS,
    RAYS_SEEN,
    RECT,
    SHADER,
    SHADER_SCALE,
    SPOT,
    SUN,
    SUN_ONE_MINUS_COS,
    TREE_MIN_LIGHTS,
    WORLD,
)
from .kernel.ray_flags import CAMERA

INF = np.inf


def _batch():
    """The batch kernels, imported at the first call: importing them loads numba (and compiles or
    loads the kernels), which registering the add-on must not wait for."""
    from .kernel.light import batch
    return batch


def _f64(a, shape=None):
    a = np.ascontiguousarray(a, np.float64)
    return a if shape is None else a.reshape(shape)


def _normals(normal, n):
    """The points' orientations for the light pick as the batch kernels take them: zeros for None."""
    return np.zeros((n, 3)) if normal is None else _f64(normal, (n, 3))


class LightSample:
    """Direction wi and distance to the sampled point (inf for distant lights), and that point with
    its surface normal (zero for points without a surface) for the shadow ray's far end."""
    __slots__ = ("wi", "dist", "point", "normal", "radiance", "pdf", "delta")

    def __init__(self, n):
        self.wi = np.zeros((n, 3))
        self.dist = np.full(n, INF)
        self.point = np.zeros((n, 3))
        self.normal = np.zeros((n, 3))
        self.radiance = np.zeros((n, 3))
        self.pdf = np.zeros(n)
        self.delta = np.zeros(n, bool)


class LightSet:
    """The scene's emitters as a light table (core/device/light_table.py), sampled and evaluated by
    the light kernels (core/kernel/light/) over batches of points."""

    def __init__(self, scene, origin_shift, materials, lamps=None, triangles=True, tree=True, estimate=None,
                 constant_world=True, lamp_graphs=None):
        """``lamps`` replaces the scene's lamp list; ``triangles`` False leaves emissive triangles out;
        ``tree`` False picks many lights uniformly instead of by the light tree (which still finds the
        lamps a ray crosses); ``estimate`` weighs the triangles of a varying emission and
        ``constant_world`` False leaves out a world that does not vary (light_table.build).
        ``lamp_graphs``: (the lamp_shaders of light_table.build, and (tag, rows, lamp rows) -> the
        mean of each one's graph, core/shader/emission.lamp_estimator), for lamps whose node graph
        varies; without it they emit their power alone."""
        lamp_shaders, lamp_estimate = lamp_graphs or (None, None)
        self.table = t = light_table.build(scene, origin_shift, materials, lamps, triangles, estimate,
                                           constant_world, lamp_shaders)
        graphs = np.flatnonzero(t.rows[:, SHADER] >= 0)
        if len(graphs):
            # The pick weighs such a lamp by its graph's mean (kernel/integrator/lamp_emission.py).
            mean = lamp_estimate(t.tag, t.rows, graphs)
            mean = np.where(mean > 0, mean, 1.0)
            t.rows[graphs, LE:LE + 3] *= mean[:, None]
            t.rows[graphs, SHADER_SCALE] = 1.0 / mean
        self.tree = light_tree.build(t) if t.count >= TREE_MIN_LIGHTS else light_tree.LightTree.empty(t.count)
        self.tree_pick = bool(tree) and len(self.tree.nodes) > 0
        self.world = np.asarray(scene.world, np.float64)
        self.kinds = sorted(set(t.names))
        radius = t.rows[:, RADIUS]
        spheres = np.isin(t.tag, (POINT, SPOT)) & (radius > 0)
        self.hit_rows = np.flatnonzero(spheres | np.isin(t.tag, (RECT, ELLIPSE)))
        omc = t.rows[:, SUN_ONE_MINUS_COS]
        self.escape_rows = np.flatnonzero((t.tag == SUN) & (omc > 0))
        seen = t.rows[np.concatenate([self.hit_rows, self.escape_rows]), RAYS_SEEN].astype(np.int64)
        self.camera_visible = bool((seen & CAMERA).any())
        world = np.flatnonzero(t.tag == WORLD)
        self.world_row = int(world[0]) if len(world) else -1
        self._kernel = None

    @property
    def kernel(self):
        """The table as the kernels read it (core/device/tables.Lights), constant world."""
        if self._kernel is None:
            from .device import tables
            self._kernel = tables.lights(self)
        return self._kernel

    @property
    def count(self):
        return self.table.count

    @property
    def features(self):
        return [f"light:{k}" for k in self.kinds] + ([f"light tree ({self.count} lights)"]
                                                     if self.tree_pick else [])

    @property
    def rect_normal(self):
        """Emitting normals of the area lights (rectangles and ellipses), (R, 3)."""
        return self.table.rows[np.isin(self.table.tag, (RECT, ELLIPSE)), DIR:DIR + 3]

    # -- next-event estimation --------------------------------------------------------
    def sample(self, p, u, normal=None):
        """One light sample per shading point p (camera-relative); u (N, 2) picks the light (its first
        coordinate, rescaled after the pick) and the point on it; ``normal`` (N, 3) orients each point
        for the pick (kernel/light/importance.py; None or rows of zeros: no orientation)."""
        n = len(p)
        s = LightSample(n)
        if self.count == 0 or n == 0:
            return s
        _batch().sample_batch(self.kernel, _f64(p, (n, 3)), _normals(normal, n), _f64(u, (n, 2)),
                              s.wi, s.dist, s.point, s.normal, s.radiance, s.pdf, s.delta)
        return s

    # -- emission found by BSDF sampling ------------------------------------------------
    def triangle_pdf(self, prim, o, t, d, ng, normal=None):
        """Solid-angle NEE density, for rays (o, d), of reaching emissive triangle ``prim`` at t (the
        light pick's probability taken at o, oriented by ``normal`` as in sample)."""
        n = len(prim)
        pdf = np.zeros(n)
        if n and self.count:
            _batch().triangle_pdf_batch(self.kernel, np.ascontiguousarray(prim, np.int64), _f64(o, (n, 3)),
                                        _normals(normal, n), _f64(t, n), _f64(d, (n, 3)), _f64(ng, (n, 3)), pdf)
        return pdf

    def escaped(self, o, d, normal=None):
        """Radiance and NEE pdf for rays (o, d) leaving the scene, one (radiance, pdf) term per distant
        light seen there: the world (its constant colour; a world shader's mean), then each sun disc.
        ``normal``: the orientation of each ray's origin for the pick, as in sample."""
        n = len(d)
        o, d, normal = _f64(o, (n, 3)), _f64(d, (n, 3)), _normals(normal, n)
        pdf = np.zeros(n)
        if n and self.count:
            _batch().world_pdf_batch(self.kernel, o, normal, d, pdf)
        return [(np.broadcast_to(self.world, (n, 3)).copy(), pdf)] + self._terms(_batch().escaped_batch,
                                                                                 self.escape_rows, o, normal, d)

    def analytic_hits(self, o, d, tmax, normal=None):
        """Emission of sphere and rectangle lights crossed before tmax: [(radiance, pdf)]; ``normal`` as
        in escaped."""
        n = len(o)
        return self._terms(_batch().hit_batch, self.hit_rows, _f64(o, (n, 3)), _normals(normal, n), _f64(d, (n, 3)),
                           _f64(tmax, n))

    def _terms(self, kernel, lights, *rays):
        n = len(rays[0])
        Le = np.zeros((len(lights), n, 3))
        pdf = np.zeros((len(lights), n))
        if len(lights) and n:
            kernel(self.kernel, lights, *rays, Le, pdf)
        return list(zip(Le, pdf, strict=True))
