"""The settings table from Blender: one declaration gives the property, its panel row and its core value."""
from types import SimpleNamespace

import pytest

from ovtigre.core import settings as st

DUMMY = st.Setting("dummy_strength", 0.5, "Dummy Strength", "A setting added for the test", min=0.0, max=2.0,
                   panel=st.SAMPLING_CLAMP)


class _Recorder:
    """Records a panel's layout calls: properties drawn, separators, headings and greyed-out rows."""

    def __init__(self, log, depth=0):
        self.log, self.depth = log, depth

    def column(self, **kw):
        return _Recorder(self.log, self.depth + 1)

    def row(self, heading=None, **kw):
        if heading:
            self.log.append(("heading", heading))
        return _Recorder(self.log, self.depth + 1)

    def separator(self):
        self.log.append("|")

    def prop(self, data, name, text=None, **kw):
        assert hasattr(data, name), name
        self.log.append(name if text is None else (name, text))

    def operator(self, idname, **kw):
        self.log.append(idname)

    def __setattr__(self, key, value):
        if key == "active" and not value:
            self.log.append("inactive")
        object.__setattr__(self, key, value)


def _draw(panel_class, scene):
    log = []
    panel_class.draw(SimpleNamespace(layout=_Recorder(log)), SimpleNamespace(scene=scene))
    return log


RADIOSITY_ROWS = ["radiosity_display", "radiosity_patch_size", "radiosity_rays", "radiosity_tolerance",
                  "radiosity_max_patches"]


@pytest.mark.parametrize("method,bounce_passes", [("PATH", False), ("DIRECT", True), ("RADIOSITY", False)])
def test_sampling_panel_draws_as_before(bpy_module, method, bounce_passes):
    """The rows, their order, separators, labels and greyed-out rows of the hand-written panel."""
    from ovtigre.addon.ui import OVTIGRE_PT_sampling
    scene = bpy_module.context.scene
    scene.ovtigre.method, scene.ovtigre.bounce_passes = method, bounce_passes
    scene.ovtigre.use_adaptive_sampling = True        # an earlier test's scene may have turned it off
    expected = (["method"] + (RADIOSITY_ROWS if method == "RADIOSITY" else []) + ["|"]
                + ["samples", ("heading", "Noise Threshold"), ("use_adaptive_sampling", ""),
                   ("adaptive_threshold", ""), "adaptive_min_samples", "time_limit", "seed", "sampler",
                   "light_sampling", "use_light_tree"]
                + (["inactive"] if method in ("DIRECT", "RADIOSITY") else []) + ["max_bounces"]
                + ["transparent_max_bounces", "|",
                   "clamp_direct", "clamp_indirect", "|", "use_denoising", "|", "threads", "denoising_passes",
                   "variance_pass", "sample_count_pass",
                   ("heading", "Bounce Passes"), ("bounce_passes", "")]
                + ([] if bounce_passes else ["inactive"]) + [("bounce_pass_count", "K"), "|",
                                                             "ovtigre.compare_with_cycles"])
    try:
        assert _draw(OVTIGRE_PT_sampling, scene) == expected
    finally:
        scene.ovtigre.method, scene.ovtigre.bounce_passes = "PATH", False


def test_a_setting_added_to_the_table_is_a_property_a_panel_row_and_a_core_value(bpy_module):
    from ovtigre.addon import properties, ui
    after = [s.name for s in st.SETTINGS].index("clamp_indirect") + 1      # a row of the clamp section
    table = st.SETTINGS[:after] + (DUMMY,) + st.SETTINGS[after:]
    group = properties.make_property_group(table, "OvtigreDummySettings")
    bpy_module.utils.register_class(group)
    bpy_module.types.Scene.ovtigre_dummy = bpy_module.props.PointerProperty(type=group)
    try:
        scene = bpy_module.context.scene
        rna = group.bl_rna.properties["dummy_strength"]
        assert (rna.name, rna.default, rna.hard_min, rna.hard_max) == ("Dummy Strength", 0.5, 0.0, 2.0)
        props = scene.ovtigre_dummy
        props.dummy_strength = 1.75
        log = []
        ui.draw_rows(_Recorder(log), props, "SAMPLING", table)
        assert log[log.index("clamp_indirect") + 1] == "dummy_strength"
        core = properties.core_settings(props, table, st.make_render_settings(table))
        assert core.dummy_strength == pytest.approx(1.75) and core.samples == props.samples
    finally:
        del bpy_module.types.Scene.ovtigre_dummy
        bpy_module.utils.unregister_class(group)


def test_new_scenes_sample_adaptively_as_in_cycles_and_the_core_does_not_by_default(bpy_module):
    """Blender's property defaults to Cycles' (adaptive on); a script driving the core gets every sample
    in every pixel unless it asks."""
    from ovtigre.addon.properties import OvtigreSettings, core_settings
    rna = OvtigreSettings.bl_rna.properties["use_adaptive_sampling"]
    assert rna.default is True and st.RenderSettings().use_adaptive_sampling is False
    scene = bpy_module.data.scenes.new("AdaptiveDefault")
    try:
        assert core_settings(scene.ovtigre).use_adaptive_sampling is True
    finally:
        bpy_module.data.scenes.remove(scene)


def test_russian_roulette_starts_where_cycles_min_light_bounces_puts_it(bpy_module):
    """Cycles plays from the hit after Min Light Bounces + 1 scatterings: vertex Min Light Bounces + 2."""
    from ovtigre.addon.properties import core_settings
    scene = bpy_module.data.scenes.new("RouletteStart")
    try:
        assert core_settings(scene.ovtigre).rr_min_bounces == st.RenderSettings().rr_min_bounces == 2
        scene.cycles.min_light_bounces = 3
        assert core_settings(scene.ovtigre).rr_min_bounces == 5
    finally:
        bpy_module.data.scenes.remove(scene)
