"""The final (F12) render: scene sync, the progressive wave loop, and the stats it leaves."""
import time

import numpy as np

from ..core import Renderer
from ..core.radiosity import RadiosityCancelled
from . import denoising, passes
from .properties import core_settings
from .sync import SyncLog, sync_scene

UPDATE_SECONDS = 1.0        # image refresh interval
WAVE_SECONDS = 0.4          # target duration of one wave: test_break is checked after each
# A small frame's first wave takes several samples: a one-sample wave of a few thousand paths spends
# more on its launches than on tracing (48x48: 4 ms a sample in the first waves, 2.4 ms in later ones).
FIRST_WAVE_PATHS = 1 << 14
# Material, world and lamp previews (bl_use_preview): Blender's preview scenes carry no settings of
# ours, so they render with these (adaptive at Cycles' viewport threshold), and without warnings
# (they re-render at every edit).
PREVIEW_SETTINGS = {"samples": 128, "use_adaptive_sampling": True, "adaptive_threshold": 0.1}


def render_size(scene):
    r = scene.render
    return int(r.resolution_x * r.resolution_percentage / 100), int(r.resolution_y * r.resolution_percentage / 100)


def render_window(scene, width, height):
    """(x0, y0, w, h) of the border region in pixels, bottom-left origin."""
    r = scene.render
    if not r.use_border:
        return 0, 0, width, height
    x0 = int(round(r.border_min_x * width))
    x1 = int(round(r.border_max_x * width))
    y0 = int(round(r.border_min_y * height))
    y1 = int(round(r.border_max_y * height))
    return x0, y0, max(x1 - x0, 1), max(y1 - y0, 1)


def features_line(renderer):
    """The features in use, and the radiosity solve's figures, for the stats line."""
    features = ", ".join(renderer.features) or "empty scene"
    if renderer.radiosity is not None:
        rs = renderer.radiosity.stats
        features += (f" | radiosity: {rs['sides']} patch sides, form factors {rs['form_factor_seconds']:.2f}s"
                     f"{' (cached)' if rs['cached'] else ''}, {rs['iterations']} sweeps, "
                     f"residual {rs['residual']:.1e}")
    return features


def adaptive_status(renderer):
    """The share of pixels adaptive sampling still samples, for the progress line ('' when off)."""
    active = renderer.adaptive.active_count if renderer.adaptive is not None else -1
    if active < 0:
        return ""
    return f" ({100.0 * active / max(renderer.film.pixel_count, 1):.0f}% of pixels sampling)"


_kernels_loaded = [False]      # whether this process has run (and so compiled or loaded) the kernels


def first_batch(pixels, total):
    """Samples of the first wave: the largest power of two that keeps it within FIRST_WAVE_PATHS
    paths (at least 1), and no more than the render's."""
    batch = 1
    while batch * 2 * pixels <= FIRST_WAVE_PATHS:
        batch *= 2
    return max(min(batch, total), 1)


def wave_samples(batch, left):
    """Samples of the next wave: ``batch``, or all ``left`` where the wave after it would hold less
    than half a batch (64 samples go 1, 2, 4, 8, 16, 33, not ..., 32, 1)."""
    count = min(batch, left)
    return left if left - count < count / 2 else count


class FinalRender:
    """One final render of ``depsgraph``, driven through ``engine`` (the RenderEngine: its results,
    progress, stats and cancel), recording film, warnings and stats in ``result`` (a RenderResult)."""

    def __init__(self, engine, depsgraph, result, preview=False):
        self.engine, self.depsgraph, self.result = engine, depsgraph, result
        self.scene = depsgraph.scene
        self.props = self.scene.ovtigre
        self.preview = preview          # a material, world or lamp preview (PREVIEW_SETTINGS)

    def run(self):
        renderer, t_sync = self.sync()
        if renderer is not None:
            self.sample(renderer, t_sync)

    def sync(self):
        """(Renderer, sync seconds); (None, seconds) when the radiosity solve was cancelled."""
        width, height = render_size(self.scene)
        t_start = time.perf_counter()
        self.engine.update_stats("Ovtigre", "Synchronizing scene")
        core_scene, log = sync_scene(self.depsgraph, width, height, SyncLog())
        if not self.preview:
            self.engine.warn(log.warnings)
        t_sync = time.perf_counter() - t_start
        self.window = render_window(self.scene, width, height)
        self.settings = core_settings(self.props, **(PREVIEW_SETTINGS if self.preview else {}))
        try:
            renderer = Renderer(core_scene, self.settings, width, height, self.window,
                                should_stop=self.engine.cancel_requested,
                                progress=lambda f, stage: self.engine.progress(
                                    f, f"Radiosity: {stage} ({100 * f:.0f}%)"))
        except RadiosityCancelled as e:
            self.engine.update_stats("Ovtigre", f"cancelled: {e}")
            print(f"Ovtigre: {e}")
            _, _, w, h = self.window
            self.engine.end_result(self.engine.begin_result(0, 0, w, h))     # an empty (black) image, never none
            return None, t_sync
        if not self.preview:
            self.engine.warn(renderer.warnings)
        return renderer, t_sync

    def sample(self, renderer, t_sync):
        """Add samples in waves until done, cancelled or out of time, refreshing the image as it goes."""
        features = features_line(renderer)
        written = passes.render_passes(self.scene, self.depsgraph.view_layer)
        _, _, w, h = self.window
        # Blender's result covers only the border region: its coordinates start there.
        image = self.engine.begin_result(0, 0, w, h)
        limit, total = (0.0, self.settings.samples) if self.preview else (self.props.time_limit, self.props.samples)
        done, batch, cancelled = 0, first_batch(w * h, total), False
        t_render = last_update = time.perf_counter()

        def should_stop():
            nonlocal cancelled
            if self.engine.cancel_requested():
                cancelled = True
            return cancelled or (limit > 0 and time.perf_counter() - t_render >= limit)

        try:
            while done < total and not should_stop() and not renderer.converged:
                if not _kernels_loaded[0]:
                    # The first wave of a process compiles the shading kernels (or loads them from the
                    # on-disk cache): seconds, during which Esc cannot be honoured.
                    self.engine.progress(0.0, "Compiling kernels (once per version)...")
                t0 = time.perf_counter()
                count = wave_samples(batch, total - done)
                finished = renderer.add_samples(count, should_stop)
                dt = time.perf_counter() - t0
                if not _kernels_loaded[0]:
                    _kernels_loaded[0] = True
                    self.result.stats["first_wave_seconds"] = dt
                    dt = min(dt, WAVE_SECONDS)          # compile time says nothing about the wave size
                if finished:
                    done += count
                # Waves sized so one takes about WAVE_SECONDS: test_break stays responsive.
                paths_per_s = (w * h * count) / max(dt, 1e-6)
                self.settings.wave_size = int(np.clip(paths_per_s * WAVE_SECONDS, 16384, 1 << 19))
                elapsed = time.perf_counter() - t_render
                remaining = elapsed / max(done, 1e-9) * (total - done)
                self.engine.progress(min(done / total, 1.0),
                                     f"Sample {done}/{total}{adaptive_status(renderer)} | "
                                     f"{renderer.stats['mrays_per_second']:.2f} Mrays/s"
                                     f" | Time {elapsed:.1f}s | Remaining {remaining:.1f}s | {features}")
                if time.perf_counter() - last_update >= UPDATE_SECONDS and done < total:
                    passes.write_passes(image, renderer.film, written)
                    self.engine.show(image)
                    last_update = time.perf_counter()
                if finished and dt < 0.5 * UPDATE_SECONDS:
                    batch *= 2
        finally:
            renderer.close()
            elapsed = time.perf_counter() - t_render
            denoised = None
            if self.props.use_denoising and not cancelled and not self.preview:
                denoised = self.denoise(renderer.film)
                cancelled = self.engine.cancel_requested()
            passes.write_passes(image, renderer.film, written, denoised)
            self.engine.end_result(image)
        self.result.film = renderer.film
        self.result.stats.update(renderer.stats, sync_seconds=t_sync, render_seconds=elapsed, cancelled=cancelled)
        state = "cancelled" if cancelled else "done"
        denoise = f", denoised in {self.result.stats['denoise_seconds']:.2f}s" if denoised is not None else ""
        self.engine.update_stats("Ovtigre", f"{state}: {renderer.film.samples_per_pixel:.0f} spp in {elapsed:.1f}s "
                                 f"(sync {t_sync:.2f}s){denoise} | {features}")

    def denoise(self, film):
        """The film's mean denoised by OIDN, or None (with a warning) when OIDN cannot run here."""
        self.engine.progress(0.0, "Denoising")
        start = time.perf_counter()
        try:
            out = denoising.denoiser().film(film, self.engine.cancel_requested,
                                            lambda f: self.engine.progress(f, f"Denoising ({100 * f:.0f}%)"))
        except denoising.DenoiserUnavailable as e:
            self.engine.warn([f"Denoise is on, but {e}; the image is not denoised"])
            return None
        except denoising.DenoiseCancelled:
            return None
        self.result.stats["denoise_seconds"] = time.perf_counter() - start
        return out
