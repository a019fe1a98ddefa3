"""The OVTIGRE RenderEngine: a thin class over the final render (final_render.py), its passes, reports,
progress and cancel. ``last_result()`` is what the most recent render left, for scripts and tests."""
import traceback
from dataclasses import dataclass, field

import bpy

from ..core.device.embree import EmbreeLayoutError
from ..core.radiosity import RadiosityTooLarge
from . import denoising
from .final_render import FinalRender
from .passes import render_passes
from .properties import viewport_settings
from .sync import SyncError
from .viewport.draw import FrameTexture
from .viewport.session import ViewportSession
from .viewport.view import view_of_region

# Callables (fraction, text) told about progress; the command-line tool draws a bar with one.
progress_hooks = []


@dataclass
class RenderResult:
    """What one render left: the errors and warnings it reported, its stats and the core film."""
    errors: list = field(default_factory=list)
    warnings: list = field(default_factory=list)   # sync and renderer warnings, each reported once
    stats: dict = field(default_factory=dict)      # timings, ray counts and features
    film: object = None          # the core Film (variance, AOVs); None when no sample was taken


_last = RenderResult()


def last_result():
    """The RenderResult of the most recent render (for scripts, the command line and tests)."""
    return _last


class OvtigreRenderEngine(bpy.types.RenderEngine):
    bl_idname = "OVTIGRE"
    bl_label = "Ovtigre"
    bl_use_preview = True          # material, world and lamp previews render with Ovtigre (final_render.py)
    bl_use_postprocess = True

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.viewport = None
        self._texture = None
        self._viewport_reported = set()

    def __del__(self):
        viewport = getattr(self, "viewport", None)
        if viewport is not None:
            viewport.close()

    def update_render_passes(self, scene=None, renderlayer=None):
        for name, channels, chanid, kind in render_passes(scene, renderlayer):
            self.register_pass(scene, renderlayer, name, channels, chanid, kind)

    def render(self, depsgraph):
        global _last
        self.result = _last = RenderResult()
        try:
            FinalRender(self, depsgraph, self.result, preview=self.is_preview).run()
        except (SyncError, RadiosityTooLarge) as e:
            self.error(str(e))
        except EmbreeLayoutError as e:      # refused before any kernel touched the library
            self.error(f"the Embree library this extension ships does not match its kernels ({e}); "
                       "reinstall the Ovtigre extension built for this platform")
        except Exception as e:  # never a traceback into Blender's UI
            traceback.print_exc()
            self.error(f"render failed: {type(e).__name__}: {e}")

    # -- the 3D view's Rendered mode (viewport/): export here, on the UI thread; render off it ----------
    def view_update(self, context, depsgraph):
        props = depsgraph.scene.ovtigre
        try:
            if self.viewport is None:
                self.viewport = ViewportSession(viewport_settings(props))
            self.viewport.sync(depsgraph, view_of_region(context.region, context.region_data),
                               viewport_settings(props), props.viewport_time_limit, props.viewport_coarse_scale,
                               self._viewport_denoiser(props))
        except Exception as e:      # no camera is fine here; anything else is shown, never raised into Blender
            if not isinstance(e, SyncError):
                traceback.print_exc()
            self.update_stats("Ovtigre", f"viewport: {e}")
            return
        for w in self.viewport.export.log.warnings:
            self._viewport_warn(w)

    def _viewport_denoiser(self, props):
        if not props.viewport_denoise:
            return None
        try:
            return denoising.denoiser()
        except denoising.DenoiserUnavailable as e:
            self._viewport_warn(f"Denoise is on, but {e}; the viewport is not denoised")
            return None

    def _viewport_warn(self, message):
        if message not in self._viewport_reported:
            self._viewport_reported.add(message)
            print(f"Ovtigre: warning: {message}")

    def view_draw(self, context, depsgraph):
        if self.viewport is None:
            return
        self.viewport.set_view(view_of_region(context.region, context.region_data))
        rendering = self.viewport.rendering       # read first: a frame published after it is redrawn next time
        frame = self.viewport.frame()
        if frame is not None:
            if self._texture is None:
                self._texture = FrameTexture()
            self._texture.draw(self, depsgraph.scene, frame)
        if self.viewport.error:
            self.update_stats("Ovtigre", f"viewport: {self.viewport.error}")
        elif frame is not None:
            self.update_stats("Ovtigre", "Coarse pass" if frame.samples == 0 else
                              f"Sample {frame.samples}{', denoised' if frame.denoised else ''}")
        if rendering:
            self.tag_redraw()             # polled: the next pass's image is drawn as soon as it lands

    # Each report goes to the console exactly once. In background mode (``blender -b`` and bpy as a
    # Python module) Blender prints every report itself: as "Warning: <text>" when the render runs as
    # an operator from Python (bpy.ops.render.render echoes its reports to stdout when it returns), or
    # at once from BKE_report for a command-line render (-f/-a), which prints whenever G.background
    # is set. With a window, an F12 render's reports go to the Info editor and the status bar, not the
    # console, so we print them (a script there calling bpy.ops.render.render also gets the echo).
    def _report(self, kind, message):
        self.report({kind}, f"Ovtigre: {message}")
        if not bpy.app.background:
            print(f"Ovtigre: {kind.lower()}: {message}")

    def error(self, message):
        self.result.errors.append(message)
        self._report("ERROR", message)

    def warn(self, warnings):
        for w in warnings:
            self._report("WARNING", w)
        self.result.warnings.extend(warnings)

    def progress(self, fraction, text):
        self.update_progress(fraction)
        self.update_stats("Ovtigre", text)
        for hook in progress_hooks:
            hook(fraction, text)

    def cancel_requested(self):
        return self.test_break()

    def show(self, image):
        """Progressive refresh of the image shown in Blender."""
        self.update_result(image)


def register():
    bpy.utils.register_class(OvtigreRenderEngine)


def unregister():
    bpy.utils.unregister_class(OvtigreRenderEngine)
