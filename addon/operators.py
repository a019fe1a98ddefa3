"""Operators: Compare with Cycles."""
from pathlib import Path

import bpy
from bpy.props import FloatProperty, IntProperty, StringProperty


class OVTIGRE_OT_compare_with_cycles(bpy.types.Operator):
    """Render the scene with Cycles and Ovtigre under matched settings and compare them"""
    bl_idname = "ovtigre.compare_with_cycles"
    bl_label = "Compare with Cycles"
    bl_options = {"REGISTER"}

    samples: IntProperty(name="Samples", description="Samples per pixel for each engine (equal-spp mode)",
                         default=32, min=2)
    seconds: FloatProperty(name="Time", description="Seconds for each engine (equal-time mode; 0 = equal spp)",
                           default=0.0, min=0.0)
    reference_samples: IntProperty(name="Reference Samples",
                                   description="Cycles samples of a reference render (0 = none)", default=0, min=0)
    output_dir: StringProperty(name="Output Directory", subtype="DIR_PATH", default="//ovtigre_compare")

    def _out_dir(self):
        return Path(bpy.path.abspath(self.output_dir or "//ovtigre_compare"))

    def _finish(self, context, result, files):
        for key in ("strip", "difference", "ovtigre", "cycles", "reference"):
            if key in files:
                img = bpy.data.images.load(str(files[key]), check_existing=True)
                img.reload()
                if key == "strip":
                    self._show(context, img)
        f = result.figures()
        eff = f["efficiency_ratio"]
        self.report({"INFO"}, f"{result.verdict} | blocks within 4 sigma {100 * f['block_pass_fraction']:.1f}% | "
                              f"mean ratio {', '.join(f'{r:.3f}' for r in f['mean_ratio'])}"
                              + (f" | efficiency {eff:.2f}" if eff is not None else "")
                              + f" | {files['report']}")
        print(files["report"].read_text())

    @staticmethod
    def _show(context, image):
        screen = getattr(context, "screen", None)
        for area in (screen.areas if screen else []):
            if area.type == "IMAGE_EDITOR":
                area.spaces.active.image = image
                return

    def execute(self, context):
        """Synchronous: for scripts and headless use."""
        from .compare import compare_scene
        try:
            result, files = compare_scene(context.scene, self._out_dir(), self.samples, self.seconds,
                                          self.reference_samples)
        except (ValueError, RuntimeError) as e:
            self.report({"ERROR"}, f"Ovtigre: {e}")
            return {"CANCELLED"}
        self._finish(context, result, files)
        return {"FINISHED"}

    def invoke(self, context, event):
        """Interactive: one render per timer tick, with progress; Esc cancels between renders."""
        from .compare import compare_steps
        self._steps = compare_steps(context.scene, self._out_dir(), self.samples, self.seconds,
                                    self.reference_samples)
        wm = context.window_manager
        wm.progress_begin(0, 100)
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _end(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()

    def modal(self, context, event):
        if event.type == "ESC":
            self._steps.close()
            self._end(context)
            self.report({"WARNING"}, "Ovtigre: comparison cancelled")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            fraction, label = next(self._steps)
            context.window_manager.progress_update(int(100 * fraction))
            context.workspace.status_text_set(f"Compare with Cycles: {label}")
            return {"RUNNING_MODAL"}
        except StopIteration as done:
            self._end(context)
            context.workspace.status_text_set(None)
            self._finish(context, *done.value)
            return {"FINISHED"}
        except (ValueError, RuntimeError) as e:
            self._end(context)
            self.report({"ERROR"}, f"Ovtigre: {e}")
            return {"CANCELLED"}


_CLASSES = (OVTIGRE_OT_compare_with_cycles,)


def register():
    for c in _CLASSES:
        bpy.utils.register_class(c)


def unregister():
    for c in reversed(_CLASSES):
        bpy.utils.unregister_class(c)
