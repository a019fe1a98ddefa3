"""The radiosity system of a scene and its solution: patches, form factors and lamp light, solved by
Gauss-Seidel and cached per scene and settings; ``PatchRadiance`` is what the integrator reads."""
import hashlib
import time

import numpy as np

from ..accel import offset_origin, shadow_rays
from ..lights import LightSet
from ..materials import MaterialTable, as_diffuse
from ..settings import MAX_FORM_FACTOR_RAYS
from ..shader import emission as emission_estimates
from ..vecmath import dot
from . import form_factors
from .interpolate import SmoothRadiance
from .patches import Patches
from .solver import gather, gauss_seidel

_CACHE = {}
_CACHE_SIZE = 2
_DIRECT_CHUNK = 1 << 18


class RadiosityTooLarge(ValueError):
    """The scene needs more patch sides than the budget allows."""


class RadiosityCancelled(Exception):
    """should_stop() asked for the solve to end."""


_STAGES = (("form factors", 0.0, 0.5), ("lamps", 0.5, 0.9), ("solve", 0.9, 1.0))


def _ticker(stage, should_stop, progress):
    name, lo, hi = next(s for s in _STAGES if s[0] == stage)

    def tick(fraction):
        if should_stop is not None and should_stop():
            raise RadiosityCancelled(f"radiosity cancelled during {name}")
        if progress is not None:
            progress(lo + (hi - lo) * fraction, name)
    return tick


class PatchRadiance:
    """The solved system: L = Le + R on every side, R = Ld + rho F L the reflected part."""

    def __init__(self, patches, form_factors, albedo, emission, lamp, radiance, stats):
        self.patches = patches
        self.form_factors = form_factors
        self.albedo, self.emission, self.lamp = albedo, emission, lamp
        self.total = radiance                 # (sides, 3) radiance leaving each side
        self.reflected = radiance - emission  # what the integrator adds: emission it finds itself
        self.stats = stats
        self._lookups = {}

    def with_stats(self, **changes):
        """The same solution (sharing its lookups) with other stats."""
        copy = PatchRadiance(self.patches, self.form_factors, self.albedo, self.emission, self.lamp,
                             self.total, dict(self.stats, **changes))
        copy._lookups = self._lookups
        return copy

    def bounce_terms(self, k):
        """(k+2, sides, 3): R split by how often its light scattered, the scattering at the side
        included: term n = (rho F)^n Le + (rho F)^(n-1) Ld for n = 1..k (term 0 is empty) and
        term k+1 the rest, R minus the others (so they sum to R exactly)."""
        rows = self.form_factors.row_of_entries
        n_sides = self.patches.sides

        def bounce(x):
            return self.albedo * gather(self.form_factors, rows, 0, n_sides, x)
        out = np.zeros((k + 2, n_sides, 3))
        from_emission, from_lamps = self.emission, self.lamp
        for n in range(1, k + 1):
            from_emission = bounce(from_emission)
            out[n] = from_emission + from_lamps
            from_lamps = bounce(from_lamps)
        out[k + 1] = self.reflected - out[:k + 1].sum(axis=0)
        return out

    def lookup(self, display, bounce_passes=-1):
        """What the integrator reads at its last vertex: flat (PATCHES, GATHER) or interpolated
        (SMOOTH) reflected radiance, split into bounce terms when ``bounce_passes`` K >= 0."""
        key = (display, bounce_passes)
        if key not in self._lookups:
            values = self.reflected if bounce_passes < 0 else \
                self.bounce_terms(bounce_passes).transpose(1, 0, 2).reshape(self.patches.sides, -1)
            field = SmoothRadiance(self.patches, values) if display == "SMOOTH" else _Flat(self.patches, values)
            self._lookups[key] = PatchLookup(field, bounce_passes)
        return self._lookups[key]


class _Flat:
    def __init__(self, patches, values):
        self.patches, self.values = patches, values

    def values_at(self, prim, u, v, back):
        return self.values[self.patches.side_index(prim, u, v, back)]


class PatchLookup:
    """``radiance`` (N, 3) at ray hits, and with bounce passes ``terms`` (K+2, N, 3) summing to it."""

    def __init__(self, field, bounce_passes):
        self.field, self.k = field, bounce_passes

    def radiance(self, prim, u, v, back):
        vals = self.field.values_at(prim, u, v, back)
        return vals if self.k < 0 else vals.reshape(len(vals), self.k + 2, 3).sum(axis=1)

    def terms(self, prim, u, v, back):
        vals = self.field.values_at(prim, u, v, back)
        return vals.reshape(len(vals), self.k + 2, 3).transpose(1, 0, 2)


def non_diffuse_materials(materials):
    """Names of materials that radiosity flattens to a Lambertian of their albedo."""
    return [m.name for m in materials if not m.is_lambertian]


def _key(scene, settings):
    h = hashlib.sha1()
    for a in (scene.corners, scene.material_ids):
        h.update(np.ascontiguousarray(a).tobytes())
    h.update(repr([(m.diffuse, m.emission, m.lobes) for m in scene.materials]).encode())
    h.update(repr(scene.lights).encode())
    h.update(repr((tuple(np.asarray(scene.world).tolist()), settings.radiosity_patch_size,
                   settings.radiosity_rays, settings.radiosity_tolerance, settings.seed)).encode())
    return h.hexdigest()


def lamp_irradiance(patches, lights, accel, rays, rng, tick=None):
    """Mean irradiance on each side from lamps and the world (one light sample per point)."""
    n_sides = patches.sides
    total = n_sides * rays
    e = np.zeros((n_sides, 3))
    if lights.count == 0:
        return e
    for first in range(0, total, _DIRECT_CHUNK):
        if tick is not None:
            tick(first / total)
        ray = np.arange(first, min(first + _DIRECT_CHUNK, total))
        src = ray // rays
        p, n = form_factors.side_points(patches, src, rng.random((len(ray), 2)))
        ls = lights.sample(p, rng.random((len(ray), 2)))
        cos = dot(ls.wi, n)
        ok = (ls.pdf > 0) & (cos > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(ok[:, None], ls.radiance * (cos / np.where(ok, ls.pdf, 1.0))[:, None], 0.0)
        s = np.flatnonzero(c.max(axis=1) > 0)
        if len(s):
            o = offset_origin(p[s].astype(np.float32), n[s].astype(np.float32))
            direction, length = shadow_rays(o, ls.wi[s], ls.dist[s], ls.point[s], ls.normal[s])
            c[s[accel.occluded(o, direction, length)]] = 0.0
        for ch in range(3):
            e[:, ch] += np.bincount(src, weights=c[:, ch], minlength=n_sides)
    return e / rays


def solve(scene, settings, accel, origin_shift, should_stop=None, progress=None):
    """The patch radiances of ``scene`` (cached per scene and settings). ``progress(fraction, stage)``
    is told how far it got; ``should_stop()`` True ends it with RadiosityCancelled."""
    key = _key(scene, settings)
    if key in _CACHE:
        return _CACHE[key].with_stats(cached=True)
    size = settings.radiosity_patch_size
    corners = scene.corners - origin_shift
    sides = 2 * int((Patches.subdivisions(corners, size) ** 2).sum())
    if sides > settings.radiosity_max_patches:
        raise RadiosityTooLarge(
            f"radiosity needs {sides} patch sides at a patch size of {size:g} m, more than the "
            f"budget of {settings.radiosity_max_patches}; raise the patch size or the budget")
    if sides * settings.radiosity_rays > MAX_FORM_FACTOR_RAYS:
        raise RadiosityTooLarge(
            f"radiosity would cast {sides * settings.radiosity_rays:,} form-factor rays ({sides} patch sides x "
            f"{settings.radiosity_rays}), more than {MAX_FORM_FACTOR_RAYS:,}; lower the rays or raise the patch size")
    patches = Patches(corners, scene.geometric_normals, size)
    rng = np.random.default_rng(settings.seed)
    materials = MaterialTable(as_diffuse(scene.materials))
    side_material = scene.material_ids[patches.triangle].repeat(2)
    albedo = materials.albedo(side_material)
    emission = materials.emission[side_material] if len(materials.emission) else np.zeros((patches.sides, 3))

    t0 = time.perf_counter()
    ff = form_factors.estimate(patches, accel, settings.radiosity_rays, rng,
                               _ticker("form factors", should_stop, progress))
    t1 = time.perf_counter()
    # A lamp whose node graph varies lights the patches at the graph's mean.
    graphs = emission_estimates.lamp_programs(scene.lights)
    lamp_graphs = (emission_estimates.lamp_graphs(materials, materials.shaders(origin_shift, None, graphs), graphs,
                                                  len(materials.materials)) if graphs else None)
    lamps = LightSet(scene, origin_shift, materials, triangles=False, lamp_graphs=lamp_graphs)
    direct = albedo / np.pi * lamp_irradiance(patches, lamps, accel, settings.radiosity_rays, rng,
                                              _ticker("lamps", should_stop, progress))
    t2 = time.perf_counter()
    sol = gauss_seidel(ff, emission + direct, albedo, settings.radiosity_tolerance,
                       tick=_ticker("solve", should_stop, progress))
    t3 = time.perf_counter()
    stats = {"patches": patches.count, "sides": patches.sides, "form_factor_seconds": t1 - t0,
             "lamp_seconds": t2 - t1, "solve_seconds": t3 - t2, "iterations": sol.iterations,
             "residual": sol.residual, "converged": sol.converged, "form_factor_entries": len(ff.data),
             "cached": False}
    result = PatchRadiance(patches, ff, albedo, emission, direct, sol.radiance, stats)
    while len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = result
    return result

