"""The OVTIGRE RenderEngine: a thin class over the final render (final_render.py), its passes, reports,
progress and cancel. ``last_result()`` is what the most recent render left, for scripts and tests."""
import traceback
from dataclasses import dataclass, field

import bpy

from ..core.device.embree import EmbreeLayoutError
from ..core.radiosity import RadiosityTooLarge
from .final_render import FinalRender
from .passes import render_passes
from .sync import SyncError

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
    bl_use_preview = False
    bl_use_postprocess = True

    def update_render_passes(self, scene=None, renderlayer=None):
        for name, channels, chanid, kind in render_passes(scene, renderlayer):
            self.register_pass(scene, renderlayer, name, channels, chanid, kind)

    def render(self, depsgraph):
        global _last
        self.result = _last = RenderResult()
        try:
            FinalRender(self, depsgraph, self.result).run()
        except (SyncError, RadiosityTooLarge) as e:
            self.error(str(e))
        except EmbreeLayoutError as e:      # refused before any kernel touched the library
            self.error(f"the Embree library this extension ships does not match its kernels ({e}); "
                       "reinstall the Ovtigre extension built for this platform")
        except Exception as e:  # never a traceback into Blender's UI
            traceback.print_exc()
            self.error(f"render failed: {type(e).__name__}: {e}")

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
