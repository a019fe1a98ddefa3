"""Pixel filters and Film > Transparent from Blender: the properties reach the core, the Film panel
draws them, and compare copies Cycles' filter to Ovtigre."""
import pytest


@pytest.fixture
def scene_filter(bpy_module):
    """The current scene, its Ovtigre filter put back afterwards."""
    scene = bpy_module.context.scene
    saved = scene.ovtigre.filter_type, scene.ovtigre.filter_width
    yield scene
    scene.ovtigre.filter_type, scene.ovtigre.filter_width = saved


@pytest.mark.blender
@pytest.mark.parametrize("filter_type,width,core_width", [("GAUSSIAN", 2.2, 2.2), ("BOX", 2.2, 1.0)])
def test_properties_reach_the_core(scene_filter, filter_type, width, core_width):
    from ovtigre.addon.properties import core_settings
    props = scene_filter.ovtigre
    props.filter_type, props.filter_width = filter_type, width
    s = core_settings(props)
    assert (s.filter_type, s.filter_width) == (filter_type, pytest.approx(core_width))


@pytest.mark.blender
@pytest.mark.parametrize("filter_type", ["BOX", "BLACKMAN_HARRIS"])
def test_film_panel_draws_the_pixel_filter(bpy_module, scene_filter, filter_type):
    from types import SimpleNamespace

    from test_engine import _Layout

    from ovtigre.addon.ui import OVTIGRE_PT_film_pixel_filter
    assert hasattr(bpy_module.types, "OVTIGRE_PT_film_pixel_filter")
    assert OVTIGRE_PT_film_pixel_filter.bl_parent_id == "OVTIGRE_PT_film" and hasattr(bpy_module.types,
                                                                                       "OVTIGRE_PT_film")
    scene = scene_filter
    scene.ovtigre.filter_type = filter_type
    seen = []
    OVTIGRE_PT_film_pixel_filter.draw(SimpleNamespace(layout=_Layout(seen)), SimpleNamespace(scene=scene))
    assert seen == (["filter_type"] if filter_type == "BOX" else ["filter_type", "filter_width"])


@pytest.mark.blender
def test_compare_renders_both_engines_with_the_cycles_filter(bpy_module, tmp_path):
    from ovtigre.addon.compare import compare_scene
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 16, 12, 100
    scene.cycles.pixel_filter_type, scene.cycles.filter_width = "GAUSSIAN", 2.5
    scene.ovtigre.filter_type, scene.ovtigre.filter_width = "BOX", 1.0
    seen = []

    def record(scene_, *_):
        seen.append((scene_.render.engine, scene_.cycles.pixel_filter_type, scene_.cycles.filter_width,
                     scene_.ovtigre.filter_type, scene_.ovtigre.filter_width))
    bpy_module.app.handlers.render_pre.append(record)
    try:
        compare_scene(scene, tmp_path, samples=4)
    finally:
        bpy_module.app.handlers.render_pre.remove(record)
    assert {e for e, *_ in seen} == {"OVTIGRE", "CYCLES"}
    for engine, c_type, c_width, o_type, o_width in seen:
        assert (c_type, c_width) == ("GAUSSIAN", pytest.approx(2.5)), engine
        if engine == "OVTIGRE":
            assert (o_type, o_width) == ("GAUSSIAN", pytest.approx(2.5))
    assert (scene.ovtigre.filter_type, scene.ovtigre.filter_width) == ("BOX", 1.0)
    assert (scene.cycles.pixel_filter_type, scene.cycles.filter_width) == ("GAUSSIAN", pytest.approx(2.5))


@pytest.mark.blender
def test_film_panel_draws_blenders_transparent_and_cycles_glass_and_the_core_reads_them(bpy_module):
    from types import SimpleNamespace

    from test_engine import _Layout

    from ovtigre.addon.properties import core_settings
    from ovtigre.addon.ui import OVTIGRE_PT_film
    scene = bpy_module.context.scene
    seen = []
    OVTIGRE_PT_film.draw(SimpleNamespace(layout=_Layout(seen)), SimpleNamespace(scene=scene))
    assert seen == ["film_transparent", "film_transparent_glass", "film_transparent_roughness"]
    saved = scene.render.film_transparent, scene.cycles.film_transparent_glass, scene.cycles.film_transparent_roughness
    try:
        for value in (True, False):
            scene.render.film_transparent = value
            scene.cycles.film_transparent_glass = not value
            scene.cycles.film_transparent_roughness = 0.25 if value else 0.05
            core = core_settings(scene.ovtigre)
            assert core.film_transparent is value and core.film_transparent_glass is (not value)
            assert core.film_transparent_roughness == pytest.approx(0.25 if value else 0.05)
    finally:
        (scene.render.film_transparent, scene.cycles.film_transparent_glass,
         scene.cycles.film_transparent_roughness) = saved
