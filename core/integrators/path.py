"""The path tracer's host side: it turns a scene and a method into the megakernel's tables
(core/device/tables.py) and launches core/kernel/integrator/megakernel.py over pixel batches.

The estimator itself, L = Le + T L with next-event estimation and MIS, lives in the kernel. The
solution methods (methods.py) are parameters of it: the depth, the lobes a path may recurse
through, the lamps NEE sees, and a radiance cache read beyond the last vertex.

Launches: the kernel releases the GIL, and ``threads`` host threads each run one launch, a batch of
pixels, at a time, from one pool of threads kept for the process (a pool a call cost about 1 ms,
and adaptive sampling makes a call per round). The window's pixels are visited in a scattered order
(a stride coprime with the pixel count), so every batch spreads over the whole image: the batches
cost alike and the image fills in evenly. A launch traces all the samples of its batch, at most
about ``wave_size / (2 threads)`` paths, and the batches shrink towards the end of a call, so the
threads finish it together; two launches a thread wait in the pool's queue, so no thread waits for
the host to hand it the next. ``should_stop`` is asked as each one ends, once every pixel has a
sample; a stop cancels the queued launches, but a thread may have taken its next one already, so a
launch holds half a wave at most and a stop still waits no longer than a wave. Each pixel's samples are
summed in sample order by one thread and added to the film once a call, so the image does not
depend on the launch size or the thread count, and films of consecutive sample ranges merge to the
same numbers.
"""
import math
import os
import threading
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

import numpy as np

from ..device import tables
from ..film import PixelFilter
from ..kernel.closure.layout import LOBE_BITS
from ..kernel.integrator import params as P
from ..kernel.ray_flags import SHADOW, visibility_masks
from ..lights import LightSet
from ..materials import MaterialTable, as_diffuse
from ..rng import Sampler
from ..shader import emission
from .methods import RECURSE_ALL, RECURSE_DELTA, hard_lamps, method_for

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
MIN_LAUNCH_PATHS = 1024
_POOLS, _POOLS_LOCK = {}, threading.Lock()


def _forget_pools():
    """A forked child has none of its parent's threads: its pools start afresh."""
    global _POOLS_LOCK
    _POOLS.clear()
    _POOLS_LOCK = threading.Lock()


os.register_at_fork(after_in_child=_forget_pools)


def launch_pool(threads):
    """The process's pool of ``threads`` launch threads (made at its first use)."""
    with _POOLS_LOCK:
        pool = _POOLS.get(threads)
        if pool is None:
            pool = _POOLS[threads] = ThreadPoolExecutor(threads, thread_name_prefix="ovtigre-launch")
        return pool


def guided_sizes(n, threads, cap, floor):
    """Batch sizes that cover n pixels: each a 2 * threads-th of the pixels left, at most cap and at
    least floor (floor wins), so the last batches of a call are small and the threads end it together.
    The last ``threads`` batches share their pixels equally: a remainder left by the floor would
    otherwise keep one thread busy while the others wait for the call to end."""
    sizes, left = [], n
    while left > 0:
        size = min(max(min(-(-left // (2 * threads)), cap), floor), left)
        sizes.append(size)
        left -= size
    k = min(threads, len(sizes))
    tail = sum(sizes[len(sizes) - k:])
    sizes[len(sizes) - k:] = [tail // k + (i < tail % k) for i in range(k)]
    return sizes


def scattered_order(n):
    """A permutation of range(n) that visits it with a stride near n / golden ratio."""
    if n <= 2:
        return np.arange(n, dtype=np.int64)
    stride = max(int(n * _GOLDEN), 1)
    while math.gcd(stride, n) != 1:
        stride += 1
    return (np.arange(n, dtype=np.int64) * stride) % n


def _recurse_mask(recursive):
    if recursive == RECURSE_ALL:
        return P.RECURSE_ALL
    if recursive == RECURSE_DELTA:
        return 0
    mask = 0
    for name in recursive:
        mask |= LOBE_BITS.get(name, 0)
    return mask


class PathTracer:
    def __init__(self, scene, settings, embree_scene, origin_shift, method=None):
        self.scene = scene
        self.settings = settings
        self.method = method or method_for(settings)
        self.shift = np.asarray(origin_shift, np.float64)
        self.materials = MaterialTable(as_diffuse(scene.materials) if self.method.diffuse_only else scene.materials,
                                       threads=settings.threads)
        world = scene.background.program
        graphs = emission.lamp_programs(scene.lights)
        self.shaders = self.materials.shaders(self.shift, world, graphs)
        geometry = tables.geometry(scene, embree_scene, self.shift, self.materials.needs)
        lamps = hard_lamps(scene.lights) if self.method.hard_lamps else None
        mode = settings.light_sampling
        # A world that does not vary is found by BSDF rays alone, as in Cycles, except where only
        # light samples find emitters.
        self.lights = LightSet(scene, origin_shift, self.materials, lamps, tree=settings.use_light_tree,
                               estimate=emission.estimator(self.materials, self.shaders, geometry),
                               constant_world=mode == "LIGHTS",
                               lamp_graphs=emission.lamp_graphs(self.materials, self.shaders, graphs,
                                                                len(self.materials.materials) + (world is not None)))
        self.filter = PixelFilter(settings.filter_type, settings.filter_width)
        sampler = Sampler(settings.seed, settings.sampler)
        use_nee = mode != "BSDF" and self.lights.count > 0
        cache, terminal = tables.radiance_cache(self.method.terminal)
        world_shader = len(self.materials.materials) if world is not None else -1
        self.tables = (geometry, self.materials.closures, self.materials.emission,
                       tables.lights(self.lights, world_shader), cache, self.shaders)
        iopt = np.zeros(P.N_INT, np.int64)
        iopt[P.I_SAMPLER] = sampler.kind_id
        iopt[P.I_SEED] = sampler.seed
        iopt[P.I_MAX_BOUNCES] = self.method.max_bounces
        iopt[P.I_RR_MIN] = settings.rr_min_bounces
        iopt[P.I_USE_NEE] = use_nee
        iopt[P.I_USE_BSDF_EMISSION] = mode != "LIGHTS"
        iopt[P.I_RECURSE] = _recurse_mask(self.method.recursive)
        iopt[P.I_TERMINAL] = terminal
        iopt[P.I_HAS_EMISSION] = self.materials.has_emission
        iopt[P.I_FILM_TRANSPARENT] = settings.film_transparent
        iopt[P.I_WORLD_RAYS] = visibility_masks(scene.background.visible_to)[0]
        iopt[P.I_CAMERA_LAMPS] = self.lights.camera_visible
        # Shadow rays walk their segment where a surface may let them through: a transparency, or an
        # object whose Shadow visibility is off.
        shadowless = scene.ray_visibility is not None and not (scene.ray_visibility & SHADOW).all()
        iopt[P.I_HAS_TRANSPARENT] = "transparent" in self.materials.lobes or shadowless
        iopt[P.I_MAX_TRANSPARENT] = settings.transparent_max_bounces
        self.iopt = iopt
        self.fopt = np.zeros(P.N_FLOAT)
        self.fopt[P.F_CLAMP_DIRECT], self.fopt[P.F_CLAMP_INDIRECT] = settings.clamp_direct, settings.clamp_indirect
        glass = settings.film_transparent and settings.film_transparent_glass
        self.fopt[P.F_TRANSPARENT_ROUGHNESS] = settings.film_transparent_roughness if glass else -1.0
        self.rays_cast = 0
        self.shadow_rays_cast = 0
        self._pixels = (None, None)      # (window, its pixels in scattered order): made once
        self._scratch = {}               # (thread, film rows): the launches' scratch (scratch_rows)
        self.features = (["geometry"] if scene.triangle_count else []) + self.materials.features + self.lights.features
        if world is not None:
            self.features.append("world shader ({}x{} map)".format(*scene.background.resolution)
                                 if self.lights.world_row >= 0 else "world shader (not light-sampled)")
        if scene.camera.aperture_radius > 0:
            self.features.append("dof")
        if self.method.name != "PATH":
            self.features.append(f"method:{self.method.name.lower()}")

    @property
    def threads(self):
        return self.settings.threads if self.settings.threads > 0 else (os.cpu_count() or 1)

    def launches(self, window, count, mask=None):
        """Pixel batches (P, 3): film index, x and y; each launch traces all ``count`` samples of its
        batch, at most about wave_size / (2 threads) paths, and the batches shrink as the call goes on.
        The batches are views of the window's pixels in scattered order, made once per window;
        ``mask`` (flat, by film index) keeps only the pixels still sampling."""
        x0, y0, w, h = window
        if w * h == 0 or count <= 0:
            return []
        if self._pixels[0] != tuple(window):
            local = scattered_order(w * h)
            self._pixels = (tuple(window), np.stack([local, local % w + x0, local // w + y0], axis=1))
        pixels = self._pixels[1] if mask is None else self._pixels[1][mask[self._pixels[1][:, 0]]]
        n, threads = len(pixels), self.threads
        cap = max(int(self.settings.wave_size) // (2 * threads) // count, 1)
        # A launch costs about 0.16 ms beyond its paths (2 threads, 48x48 Cornell box: 256 pixels at 16
        # samples in 8 launches against 2): launches hold MIN_LAUNCH_PATHS paths at least, and
        # a thread's share of a few pixels (adaptive sampling's last ones) at most.
        floor = max(min(-(-MIN_LAUNCH_PATHS // count), -(-n // threads)), 1)
        bounds = np.cumsum([0] + guided_sizes(n, threads, cap, floor))
        return [pixels[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]     # row slices: contiguous

    def trace(self, window, width, height, first_sample, count, film, should_stop=None, mask=None,
              stop_anywhere=False):
        """Add samples first_sample .. first_sample + count - 1 of every pixel of ``window`` (of those
        ``mask`` keeps, with adaptive sampling) to ``film``; returns False when ``should_stop()`` ended
        it early (between launches). A stop is honoured only once every pixel has a sample, unless
        ``stop_anywhere`` (the viewport, which discards a pass a newer change stopped)."""
        from ..kernel.integrator.megakernel import render_pixels, scratch_rows  # numba loads at the first render
        from ..shader import tables as shader_tables

        iopt = self.iopt.copy()
        iopt[P.I_WIDTH], iopt[P.I_HEIGHT] = width, height
        iopt[P.I_BOUNCE_PASSES] = film.bounce_passes
        cam = tables.camera(self.scene.camera, width, height, self.shift)
        shader_tables.set_camera(self.shaders, cam)
        fopt = self.fopt.copy()
        fopt[P.F_PIXEL_WIDTH], fopt[P.F_PIXEL_ANGLE] = self.scene.camera.pixel_footprint(width, height)
        groups = len(film.light_groups)         # the film's rows, which the radiance rows follow
        fopt[P.F_LIGHT_GROUPS] = groups
        world_group = self.scene.background.light_group
        fopt[P.F_WORLD_GROUP] = world_group if world_group < groups else -1
        nonfinite, negative = np.zeros(film.pixel_count, np.int64), np.zeros(film.pixel_count, np.int64)
        rays = np.zeros((film.pixel_count, 2), np.int64)
        target = tables.film_target(film, nonfinite, negative, rays)

        shape = (film.bounce_passes, len(film.light_groups))

        def launch(pixels):
            # Per thread and kept between calls: a thread runs one launch at a time, and each path
            # sets what it reads.
            key = (threading.get_ident(), shape)
            rows = self._scratch.get(key)
            if rows is None:
                rows = self._scratch[key] = (*scratch_rows(*shape),
                                             shader_tables.scratch(self.shaders, self.materials.closures),
                                             shader_tables.scratch(self.shaders, self.materials.closures))
            render_pixels(self.tables, cam, self.filter.table, iopt, fopt, pixels, first_sample, count, target,
                          *rows)

        # Every pixel gets a sample before a stop is honoured: a cancelled image has no holes. Launches
        # cover disjoint pixels with all their samples, so that holds from the start of this call or
        # only once all of it is done.
        may_stop = should_stop is not None and (stop_anywhere or film.count.min() > 0)
        stopped = False
        threads = self.threads
        pool, pending = launch_pool(threads), set()
        try:
            queue = self.launches(window, count, mask)
            queue.reverse()                              # popped from the end: the largest first
            while (queue or pending) and not stopped:
                while queue and len(pending) < 2 * threads:
                    pending.add(pool.submit(launch, queue.pop()))
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    f.result()
                stopped = may_stop and bool(queue or pending) and should_stop()
        finally:
            for f in pending:
                f.cancel()                               # queued, not started: a stop skips them
            wait(pending)
            film.nonfinite_samples += int(nonfinite.sum())
            film.negative_samples += int(negative.sum())
            self.rays_cast += int(rays.sum())
            self.shadow_rays_cast += int(rays[:, 1].sum())
        return not stopped
