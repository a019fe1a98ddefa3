"""Render the current scene with Cycles and with Ovtigre under matched settings, and compare.

Matched: resolution, bounce limits, the pixel filter (the scene's Cycles filter,
copied to Ovtigre for the comparison); off on both: adaptive sampling,
denoising, clamps, light threshold, glossy blur.
Each engine renders two seeds with half the budget each, so that every image
comes with a variance estimate; an optional high-spp Cycles render serves as
the reference for relMSE and efficiency.
"""
import re
import tempfile
import time
from pathlib import Path

import bpy

from ..core.compare import Comparison, EngineRun, run_from_seeds
from ..core.imageio import read_exr_rgb
from . import engine as ovtigre_engine

_CYCLES_SETTINGS = ("samples", "seed", "time_limit", "use_adaptive_sampling", "use_denoising",
                    "sample_clamp_direct", "sample_clamp_indirect", "light_sampling_threshold", "blur_glossy",
                    "max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces", "volume_bounces",
                    "transparent_max_bounces", "device")
_OVTIGRE_SETTINGS = ("samples", "seed", "time_limit", "variance_pass", "filter_type", "filter_width",
                     "use_adaptive_sampling", "use_denoising")


class Cancelled(Exception):
    pass


class _Saved:
    """Remembers scene settings and puts them back."""

    def __init__(self, scene):
        self.scene = scene
        r = scene.render
        s = r.image_settings
        self.values = [(r, "engine", r.engine), (r, "filepath", r.filepath),
                       (r, "use_file_extension", r.use_file_extension),
                       (s, "file_format", s.file_format), (s, "color_depth", s.color_depth)]
        if hasattr(s, "media_type"):
            self.values.insert(3, (s, "media_type", s.media_type))
        self.values += [(scene.cycles, k, getattr(scene.cycles, k)) for k in _CYCLES_SETTINGS]
        self.values += [(scene.ovtigre, k, getattr(scene.ovtigre, k)) for k in _OVTIGRE_SETTINGS]

    def restore(self):
        for owner, key, value in self.values:
            try:
                setattr(owner, key, value)
            except (TypeError, AttributeError):
                pass


def _exr_output(scene, path):
    s = scene.render.image_settings
    if hasattr(s, "media_type"):
        s.media_type = "IMAGE"
    s.file_format, s.color_depth = "OPEN_EXR", "32"
    scene.render.filepath = str(path)
    scene.render.use_file_extension = False


def _match_cycles(scene, samples, seed, time_limit):
    c = scene.cycles
    bounces = 0 if scene.ovtigre.method == "DIRECT" else scene.ovtigre.max_bounces     # DIRECT is max bounces 0
    c.device = "CPU"
    c.samples, c.seed, c.time_limit = samples, seed, time_limit
    c.use_adaptive_sampling = c.use_denoising = False
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = c.blur_glossy = 0.0
    c.max_bounces = bounces
    c.transparent_max_bounces = scene.ovtigre.transparent_max_bounces
    for kind in ("diffuse", "glossy", "transmission", "volume"):
        setattr(c, f"{kind}_bounces", bounces)
    scene.render.engine = "CYCLES"


def _render_cycles(scene, path, samples, seed, time_limit=0.0):
    _match_cycles(scene, samples, seed, time_limit)
    _exr_output(scene, path)
    first_sample, last_sample = [], [float(samples)]

    def on_stats(stats):
        m = re.search(r"Sample (\d+)/", str(stats))
        if m:
            if not first_sample:
                first_sample.append(time.perf_counter())
            last_sample[0] = float(m.group(1))
    bpy.app.handlers.render_stats.append(on_stats)
    t0 = time.perf_counter()
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        bpy.app.handlers.render_stats.remove(on_stats)
    t1 = time.perf_counter()
    sync = (first_sample[0] if first_sample else t0) - t0
    spp = last_sample[0] if time_limit > 0 else float(samples)
    return read_exr_rgb(path), sync, t1 - t0 - sync, spp


def _render_ovtigre(scene, path, samples, seed, time_limit=0.0):
    o = scene.ovtigre
    o.samples, o.seed, o.time_limit, o.variance_pass = samples, seed, time_limit, True
    o.use_adaptive_sampling = o.use_denoising = False
    o.filter_type, o.filter_width = scene.cycles.pixel_filter_type, scene.cycles.filter_width
    scene.render.engine = "OVTIGRE"
    _exr_output(scene, path)
    bpy.ops.render.render(write_still=True, scene=scene.name)
    result = ovtigre_engine.last_result()
    if result.errors:
        raise RuntimeError("; ".join(result.errors))
    film, stats = result.film, dict(result.stats)
    return read_exr_rgb(path), film, stats


def compare_scene(scene, out_dir, samples=64, seconds=0.0, reference_samples=0, progress=None,
                  should_stop=None):
    """Run the comparison; returns (Comparison, files). ``seconds`` > 0 selects equal-time mode."""
    steps = compare_steps(scene, out_dir, samples, seconds, reference_samples)
    try:
        while True:
            fraction, label = next(steps)
            if should_stop is not None and should_stop():
                steps.close()
                raise Cancelled("comparison cancelled")
            if progress is not None:
                progress(fraction, label)
    except StopIteration as done:
        return done.value


def validate(scene, samples, seconds):
    if scene.camera is None:
        raise ValueError(f"scene '{scene.name}' has no camera: add one and make it the active camera")
    if samples < 2 and seconds <= 0:
        raise ValueError("samples must be at least 2 (each engine renders two seeds)")


def compare_steps(scene, out_dir, samples=64, seconds=0.0, reference_samples=0):
    """The comparison as a generator: yields (fraction, label) before each render, returns the result.

    The operator advances it one render per timer tick, so the UI shows progress and Esc cancels.
    """
    validate(scene, samples, seconds)
    steps = 5 if reference_samples else 4
    count = [0]

    def step(label):
        count[0] += 1
        return (count[0] - 1) / steps, label

    saved = _Saved(scene)
    half = max(samples // 2, 1)
    budget = 0.5 * seconds
    big = 1 << 24                  # "unlimited" samples in equal-time mode
    try:
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            ours, films, o_sync, o_render = [], [], 0.0, 0.0
            for seed in (1, 2):
                yield step(f"Ovtigre, seed {seed}")
                img, film, stats = _render_ovtigre(scene, tmp / f"o{seed}.exr", big if seconds else half, seed, budget)
                ours.append(img)
                films.append(film)
                o_sync += stats["sync_seconds"]
                o_render += stats["render_seconds"]
            warnings = list(ovtigre_engine.last_result().warnings)
            if scene.ovtigre.method not in ("PATH", "DIRECT"):
                warnings.append(f"method {scene.ovtigre.method} has no Cycles counterpart: Cycles path traces, "
                                "so the difference shows what the method leaves out")
            cyc, c_sync, c_render, spp_cycles = [], 0.0, 0.0, 0.0
            for seed in (1, 2):
                yield step(f"Cycles, seed {seed}")
                img, s, r, spp = _render_cycles(scene, tmp / f"c{seed}.exr", big if seconds else half, seed, budget)
                cyc.append(img)
                c_sync += s
                c_render += r
                spp_cycles += spp
            reference = None
            if reference_samples:
                yield step(f"Cycles reference, {reference_samples} spp")
                reference = _render_cycles(scene, tmp / "ref.exr", reference_samples, 7)[0]
            spp_ours = sum(f.samples_per_pixel for f in films)
            ours_run = EngineRun("Ovtigre", 0.5 * (ours[0] + ours[1]),
                                 0.25 * (films[0].variance_of_mean() + films[1].variance_of_mean()),
                                 o_sync, o_render, spp_ours)
            cycles_run = run_from_seeds("Cycles", cyc[0], cyc[1], c_sync, c_render, spp_cycles)
            result = Comparison(ours_run, cycles_run, reference, reference_samples, warnings)
            return result, result.write(out_dir)
    finally:
        saved.restore()
