"""The viewport's rendering, everything but the texture draw: a SceneExport kept between edits, one
core Renderer, and a worker thread that renders the current view in passes while Blender's UI
thread stays free.

- ``sync(depsgraph, view)`` (view_update, UI thread) translates what changed and restarts;
- ``set_view(view)`` (view_draw) restarts from sample 0 when the view moved or was resized, with no
  export at all;
- ``frame()`` is the newest image: a coarse pass first (one sample per pixel at 1/``coarse_scale``
  of the resolution, drawn scaled up), then the full-resolution passes as each one lands.

Any restart first stops the pass in flight (the kernels are asked between launches, a fraction of
a second) and joins the worker, so the renderer is never edited while it renders.
"""
import threading
import time
from dataclasses import dataclass

import numpy as np

from ...core import Renderer
from ...core.denoise import DenoiseCancelled
from ..sync import SceneExport, SyncLog, sync_camera
from ..sync.export import CAMERA
from .view import camera_from_view


def _scene_lens(scene, view):
    """The scene camera as a core Camera (for its depth of field), or None without one."""
    obj = scene.camera
    if obj is None or obj.type != "CAMERA":
        return None
    return sync_camera(scene, view.width, view.height, SyncLog())


def _lens_key(camera):
    return None if camera is None else (camera.aperture_radius, camera.focus_distance, camera.blades,
                                        camera.blade_rotation)


@dataclass
class Frame:
    """One image the viewport can draw: (H, W, 4) float32 RGBA, bottom row first."""
    pixels: np.ndarray
    samples: int            # full-resolution samples per pixel in it; 0: the coarse pass
    generation: int         # the restart it belongs to
    latency: float          # seconds from that restart to this image
    denoised: bool = False


def film_rgba(film, width=None, height=None):
    """The film's mean and alpha as RGBA float32, scaled up (nearest pixel) to width x height."""
    rgba = film.rgba().astype(np.float32)
    if width is None or (width, height) == (film.width, film.height):
        return np.ascontiguousarray(rgba)
    rows = np.minimum(np.arange(height) * film.height // height, film.height - 1)
    cols = np.minimum(np.arange(width) * film.width // width, film.width - 1)
    return np.ascontiguousarray(rgba[rows][:, cols])


class ViewportSession:
    """``settings``: the core RenderSettings the viewport renders with (samples: the viewport's);
    ``time_limit`` seconds (0: none) and ``coarse_scale`` (1: no coarse pass) as the Viewport panel
    sets them; ``denoiser`` (a core Denoiser, or None) denoises the image once it stops refining;
    ``on_frame()`` is called from the worker as each image lands."""

    def __init__(self, settings, time_limit=0.0, coarse_scale=8, denoiser=None, on_frame=None):
        self.settings, self.time_limit, self.coarse_scale = settings, float(time_limit), int(coarse_scale)
        self.denoiser = denoiser
        self.on_frame = on_frame
        self.export = SceneExport(SyncLog())
        self.renderer = None
        self.view = None
        self.error = None
        self.stats = {}
        self._lens = None
        self._frame = None
        self._generation = 0
        self._restarted_at = time.perf_counter()
        self._thread = None
        self._closed = False

    # -- UI thread ---------------------------------------------------------------------------------
    def sync(self, depsgraph, view, settings=None, time_limit=None, coarse_scale=None, denoiser=False):
        """Translate the scene (all of it the first time, then what depsgraph.updates names) and
        restart; new ``settings``, ``time_limit``, ``coarse_scale`` and ``denoiser`` (the Viewport
        panel's; a denoiser of None turns denoising off) are taken up too."""
        start = time.perf_counter()
        scene = depsgraph.scene_eval if hasattr(depsgraph, "scene_eval") else depsgraph.scene
        lens = _scene_lens(scene, view)
        options = (self.time_limit if time_limit is None else float(time_limit),
                   self.coarse_scale if coarse_scale is None else int(coarse_scale),
                   self.denoiser if denoiser is False else denoiser)
        settings = self.settings if settings is None else settings
        if self.renderer is None:
            self.time_limit, self.coarse_scale, self.denoiser = options
            self.settings, self._lens = settings, lens
            self.export.build(depsgraph, view.width, view.height, camera_from_view(view, self._view_lens(view)))
            self.renderer = Renderer(self.export.scene, self.settings, view.width, view.height, stop_anywhere=True)
            self.stats["export_seconds"] = time.perf_counter() - start
            self.set_view(view)
            return
        # The updates are read (and edited materials translated) while the pass in flight goes on;
        # nothing we render changed (a selection, say): it is not restarted.
        changed = self.export.changes(depsgraph)       # the camera is the view's: only restart for it
        new_settings = settings != self.settings
        if not changed and not new_settings and options == (self.time_limit, self.coarse_scale, self.denoiser) \
                and _lens_key(lens) == _lens_key(self._lens):
            self.set_view(view)
            return
        self._stop()
        self.export.apply(depsgraph, changed)
        self.stats["export_seconds"] = time.perf_counter() - start
        self.time_limit, self.coarse_scale, self.denoiser = options
        self.settings, self._lens = settings, lens
        if changed & ~CAMERA or new_settings:
            self.renderer.refresh(self.settings)
        self.stats["update_seconds"] = time.perf_counter() - start
        self.view = None            # set_view restarts with the camera of this view
        self.set_view(view)

    def _view_lens(self, view):
        """The scene camera's depth of field, in camera view only."""
        return self._lens if view.camera_view else None

    def set_view(self, view):
        """Render ``view`` (restarting from sample 0) unless it is the one being rendered."""
        if self.renderer is None or view == self.view:
            return
        self._stop()
        if self.view is None or (view.width, view.height) != (self.view.width, self.view.height):
            self.renderer.resize(view.width, view.height)
        self.renderer.restart(camera_from_view(view, self._view_lens(view)))
        self.view = view
        self._start()

    def frame(self):
        """The newest Frame, or None before the first one."""
        return self._frame

    @property
    def rendering(self):
        return self._running()

    def wait(self, samples=None, timeout=60.0):
        """Block until the current restart's image has ``samples`` (None: until its worker ends);
        for scripts and tests. Returns the newest Frame."""
        end = time.perf_counter() + timeout
        while time.perf_counter() < end and self._running():
            f = self._frame
            if samples is not None and f is not None and f.generation == self._generation and f.samples >= samples:
                break
            time.sleep(0.01)
        return self._frame

    def close(self):
        self._closed = True
        self._stop()
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    # -- the worker --------------------------------------------------------------------------------
    def _running(self):
        return self._thread is not None and self._thread.is_alive()

    def _start(self):
        if self._closed:
            return
        self._generation += 1
        self._restarted_at = time.perf_counter()
        self.error = None
        self._thread = threading.Thread(target=self._render, args=(self._generation,), name="Ovtigre viewport",
                                        daemon=True)
        self._thread.start()

    def _stop(self):
        """Stop the pass in flight and wait for the worker (the kernels stop between launches)."""
        self._generation += 1
        if self._thread is not None:
            start = time.perf_counter()
            self._thread.join()
            self.stats["stop_seconds"] = time.perf_counter() - start
            self._thread = None

    def _publish(self, pixels, samples, generation, denoised=False):
        if generation != self._generation:
            return
        self._frame = Frame(pixels, samples, generation, time.perf_counter() - self._restarted_at, denoised)
        if samples == 0:
            self.stats["coarse_latency"] = self._frame.latency
        elif samples == 1 and "first_pass_latency" not in self.stats:
            self.stats["first_pass_latency"] = self._frame.latency
        if self.on_frame is not None:
            self.on_frame()

    def _render(self, generation):
        r = self.renderer
        w, h = r.width, r.height

        def stop():
            return generation != self._generation

        try:
            if self.coarse_scale > 1:
                film, finished = r.coarse_film(max(w // self.coarse_scale, 1), max(h // self.coarse_scale, 1), stop)
                if not finished:
                    return
                self._publish(film_rgba(film, w, h), 0, generation)
            batch, started = 1, time.perf_counter()
            total = self.settings.samples
            while r.next_sample < total and not stop() and not r.converged:
                t0 = time.perf_counter()
                if not r.add_samples(min(batch, total - r.next_sample), stop):
                    return
                self._publish(film_rgba(r.film), r.next_sample, generation)
                if self.time_limit > 0 and time.perf_counter() - started >= self.time_limit:
                    break
                if time.perf_counter() - t0 < 0.25:           # passes of about a quarter second or more
                    batch *= 2
            if self.denoiser is not None and not stop():
                self._publish(self._denoised(r.film, stop), r.next_sample, generation, denoised=True)
        except DenoiseCancelled:
            pass
        except Exception as e:        # the UI shows it; Blender never sees a traceback from a thread
            self.error = f"{type(e).__name__}: {e}"

    def _denoised(self, film, stop):
        rgba = film_rgba(film)
        rgba[..., :3] = self.denoiser.film(film, stop)
        return rgba
