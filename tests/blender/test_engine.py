"""The OVTIGRE engine inside Blender: contract, progress, cancel, passes, bad input, CLI."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pass_spy import spy_passes

pytestmark = pytest.mark.blender
ROOT = Path(__file__).resolve().parents[2]
CLI = [sys.executable, str(ROOT / "tools" / "ovtigre_cli.py")]


@pytest.fixture
def engine(bpy_module):
    from ovtigre.addon import engine as e
    return e


def _render(bpy, scene, path, samples=8):
    from ovtigre.testkit import blender_scenes as bs
    bs.configure_ovtigre(scene, samples, 0)
    return bs.render_exr(scene, path)


def test_contract(bpy_module):
    bpy = bpy_module
    engines = {getattr(c, "bl_idname", None): c for c in bpy.types.RenderEngine.__subclasses__()}
    assert engines["OVTIGRE"].bl_label == "Ovtigre"
    props = bpy.context.scene.ovtigre
    for name in ("samples", "seed", "max_bounces", "light_sampling", "clamp_direct", "clamp_indirect",
                 "threads", "time_limit"):
        assert hasattr(props, name)
    assert props.max_bounces == 12 and props.light_sampling == "MIS" and props.clamp_indirect == 0


def test_exr_holds_linear_combined(bpy_module, engine, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    img = read_exr_rgb(_render(bpy_module, bs.cornell(), tmp_path / "c.exr"))
    film = engine.last_result().film.mean()
    assert np.allclose(img, film, rtol=1e-6, atol=1e-7)          # no view transform, no clipping


def test_progressive_updates_and_stats(bpy_module, engine, tmp_path, monkeypatch):
    from ovtigre.testkit import blender_scenes as bs
    updates, stats = [], []
    from ovtigre.addon import final_render
    orig = engine.OvtigreRenderEngine.show
    monkeypatch.setattr(engine.OvtigreRenderEngine, "show",
                        lambda self, result: (updates.append(1), orig(self, result)))
    monkeypatch.setattr(final_render, "UPDATE_SECONDS", 0.0)      # every wave but the last is shown
    engine.progress_hooks.append(lambda f, text: stats.append(text))
    try:
        _render(bpy_module, bs.cornell(), tmp_path / "p.exr", samples=64)
    finally:
        engine.progress_hooks.clear()
    assert len(updates) >= 2
    assert stats and "Sample 64/64" in stats[-1] and "Mrays/s" in stats[-1] and "Remaining" in stats[-1]
    assert "light:rect" in stats[-1] and "lobe:diffuse" in stats[-1]


def test_cancel_keeps_the_average_of_samples_done(bpy_module, engine, tmp_path, monkeypatch):
    from ovtigre.testkit import blender_scenes as bs
    calls = []
    monkeypatch.setattr(engine.OvtigreRenderEngine, "cancel_requested",
                        lambda self: (calls.append(1), len(calls) > 3)[1])
    from ovtigre.core import read_exr_rgb
    scene = bs.cornell()
    scene.ovtigre.time_limit = 30.0                 # a broken cancel fails below instead of hanging
    img = read_exr_rgb(_render(bpy_module, scene, tmp_path / "x.exr", samples=100000))
    spp = engine.last_result().film.samples_per_pixel
    assert engine.last_result().stats["cancelled"]
    assert 0 < spp < 100000
    assert np.all(np.isfinite(img)) and 0.1 < img.mean() < 0.3       # an averaged, not a summed, image


def test_an_embree_layout_mismatch_is_a_clear_error(bpy_module, engine, tmp_path, monkeypatch):
    """The start-up check refusing the library reaches the user as one message, not a crash."""
    from ovtigre.core.device import embree
    from ovtigre.core.device.embree import EmbreeLayoutError
    from ovtigre.testkit import blender_scenes as bs

    def refuse(*args, **kwargs):
        raise EmbreeLayoutError("rtcIntersect1 wrote outside the RTCRayHit it was given")
    monkeypatch.setattr(embree, "Scene", refuse)
    with pytest.raises(RuntimeError):            # bpy's render operator raises on a reported error
        _render(bpy_module, bs.cornell(), tmp_path / "e.exr")
    errors = engine.last_result().errors
    assert len(errors) == 1 and "Embree library" in errors[0] and "reinstall" in errors[0], errors


def test_time_limit_stops_the_render(bpy_module, engine, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.ovtigre.time_limit = 0.5
    _render(bpy_module, scene, tmp_path / "t.exr", samples=100000)
    assert 0 < engine.last_result().film.samples_per_pixel < 100000
    assert not engine.last_result().stats["cancelled"]


def test_passes_are_registered_and_sane(bpy_module, engine, tmp_path, monkeypatch):
    from ovtigre.testkit import blender_scenes as bs
    seen = spy_passes(monkeypatch)
    scene = bs.cornell()
    vl = scene.view_layers[0]
    vl.use_pass_z = vl.use_pass_normal = True
    scene.ovtigre.denoising_passes = True
    _render(bpy_module, scene, tmp_path / "passes.exr")
    assert {"Combined", "Depth", "Normal", "Denoising Normal", "Denoising Albedo"} <= set(seen)
    inside = seen["Depth"][:, 0] < 1e9
    assert inside.mean() > 0.3
    # The camera stands 3.9 m in front of the box's opening; the back wall is 4.9 m away.
    assert 2.0 < np.median(seen["Depth"][inside, 0]) < 4.95
    n = np.linalg.norm(seen["Normal"][inside], axis=1)
    assert np.allclose(n[n > 0.5], 1.0, atol=1e-3)
    albedo = seen["Denoising Albedo"][inside]
    assert albedo.min() >= 0 and albedo.max() <= 1 and albedo.max() > 0.5


def test_no_camera_is_a_clear_error(bpy_module, engine, tmp_path):
    from ovtigre.addon.sync import SyncError, sync_scene
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.camera = None
    with pytest.raises(RuntimeError, match="no camera"):        # Blender refuses before the engine runs
        _render(bpy_module, scene, tmp_path / "nocam.exr")
    with pytest.raises(SyncError, match="no active camera"):    # and so does our sync, for scripts
        sync_scene(bpy_module.context.evaluated_depsgraph_get(), 8, 8)


def test_unsupported_node_and_missing_material_warn_and_finish(bpy_module, engine, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    mat = bpy.data.materials["Red"]
    toon = mat.node_tree.nodes.new("ShaderNodeBsdfToon")
    toon.name = "MyToon"
    out = mat.node_tree.nodes["Material Output"]
    mat.node_tree.links.new(toon.outputs[0], out.inputs["Surface"])
    bpy.data.objects["ShortBlock"].data.materials.clear()
    img = read_exr_rgb(_render(bpy, scene, tmp_path / "w.exr"))
    assert any("Material 'Red'" in w and "Toon BSDF" in w and "not supported" in w
               for w in engine.last_result().warnings)
    assert np.all(np.isfinite(img)) and img.mean() > 0


def test_empty_scene_renders_the_world(bpy_module, engine, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs._empty()
    bs._camera(scene, (0, 0, 5), (0, 0, 0))
    world = bpy.data.worlds.new("Sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.2, 0.3, 0.4, 1)
    scene.world = world
    img = read_exr_rgb(_render(bpy, scene, tmp_path / "e.exr", samples=2))
    assert np.allclose(img, [0.2, 0.3, 0.4], rtol=1e-5)


def test_film_transparent_writes_alpha(bpy_module, engine, tmp_path):
    """Film > Transparent (Blender's own setting, as Cycles reads it): the background has alpha 0 and
    no colour in Combined; geometry stays opaque; off, alpha is 1 everywhere."""
    import OpenEXR

    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    world = bpy_module.data.worlds.new("Sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.2, 0.3, 0.4, 1)
    scene.world = world
    out = {}
    for transparent in (True, False):
        scene.render.film_transparent = transparent
        with OpenEXR.File(str(_render(bpy_module, scene, tmp_path / f"t{transparent}.exr", samples=4))) as f:
            out[transparent] = np.asarray(f.channels()["RGBA"].pixels, np.float64)
    alpha = out[True][..., 3]
    background = alpha == 0.0
    assert 0 < background.sum() < alpha.size and np.all(alpha[16:32, 16:32] == 1.0)   # the box (mid-frame) is opaque
    assert np.all(out[True][background, :3] == 0.0)
    # The same seed casts the same camera rays: where all of them left the scene, the opaque film
    # shows the world's colour.
    assert np.all(out[False][..., 3] == 1.0)
    assert np.allclose(out[False][background, :3], [0.2, 0.3, 0.4], rtol=1e-5)


def test_nan_and_degenerate_geometry_still_render(bpy_module, engine, tmp_path):
    from ovtigre.addon.demo_scene import add_mesh
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    nan = float("nan")
    add_mesh(scene, "Broken", [(0, 0, 1), (nan, 0, 1), (0.1, 0.1, 1), (0, 0, 1.5), (0, 0, 1.5)],
             [(0, 1, 2), (0, 3, 4)], None)
    img = read_exr_rgb(_render(bpy_module, scene, tmp_path / "n.exr"))
    assert np.all(np.isfinite(img))
    assert any("dropped" in w for w in engine.last_result().warnings)


def test_cli_renders_a_blend_file(bpy_module, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    bs.cornell()
    blend = tmp_path / "box.blend"
    bpy_module.ops.wm.save_as_mainfile(filepath=str(blend))
    out = tmp_path / "box.png"
    r = subprocess.run(CLI + ["render", str(blend), "--samples", "2", "--seed", "3", "-o", str(out), "-f", "1"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.exists() and out.stat().st_size > 100
    assert "100%" in r.stderr                                    # the progress bar reached the end


@pytest.mark.parametrize("args,code,message", [
    (["render", "/nonexistent/scene.blend"], 2, "no such .blend file"),
    (["render", "x.blend", "--bogus"], 2, "unrecognized arguments"),
    (["compare", "/nonexistent.blend"], 2, "no such .blend file"),
    (["compare", "x.blend", "--samples", "4", "--time", "2"], 2, "not allowed with argument"),
    (["compare", "x.blend", "--frobnicate"], 2, "unrecognized arguments"),
])
def test_cli_bad_input_exits_non_zero(args, code, message):
    r = subprocess.run(CLI + args, capture_output=True, text=True, timeout=120)
    assert r.returncode == code and message in r.stderr


def test_cli_scene_without_camera(bpy_module, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    blend = bs.save_without_camera(tmp_path / "nocam.blend")
    r = subprocess.run(CLI + ["render", str(blend), "-o", str(tmp_path / "x.exr")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 3 and "no camera" in r.stderr


def test_resolution_percentage_and_border(bpy_module, engine, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.render.resolution_percentage = 50
    img = read_exr_rgb(_render(bpy_module, scene, tmp_path / "half.exr", samples=2))
    assert img.shape[:2] == (24, 24)
    scene.render.resolution_percentage = 100
    scene.render.use_border, scene.render.use_crop_to_border = True, True
    scene.render.border_min_x, scene.render.border_max_x = 0.25, 0.75
    scene.render.border_min_y, scene.render.border_max_y = 0.5, 1.0
    crop = read_exr_rgb(_render(bpy_module, scene, tmp_path / "crop.exr", samples=16))
    assert crop.shape[:2] == (24, 24)
    scene.render.use_crop_to_border = False
    framed = read_exr_rgb(_render(bpy_module, scene, tmp_path / "framed.exr", samples=16))
    assert framed.shape[:2] == (48, 48) and framed[:24].max() == 0 and framed[:, :12].max() == 0
    full = read_exr_rgb(_render(bpy_module, bs.cornell(), tmp_path / "full.exr", samples=16))
    # The border is the upper middle of the full frame (rows bottom-first): the same picture.
    region = full[24:48, 12:36]
    for part in (crop, framed[24:48, 12:36]):
        assert abs(part.mean() / region.mean() - 1) < 0.1
        assert np.corrcoef(part.ravel(), region.ravel())[0, 1] > 0.9


def test_camera_visibility_is_synced(bpy_module, engine, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    _render(bpy_module, scene, tmp_path / "a.exr", samples=2)
    depth_shown = engine.last_result().film.aov("depth")
    scene.objects["TallBlock"].visible_camera = False
    _render(bpy_module, scene, tmp_path / "b.exr", samples=2)
    depth_hidden = engine.last_result().film.aov("depth")
    farther = depth_hidden > depth_shown + 0.1                   # the back wall shows where the block was
    assert 0.02 < farther.mean() < 0.5 and not engine.last_result().warnings


def test_text_curves_and_modifiers_become_triangles(bpy_module):
    """Every object that evaluates to a mesh is exported: a subdivided cube, a text, a bevelled curve."""
    from ovtigre.addon.sync import sync_scene
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs._empty()
    bs._camera(scene, (0, -6, 1), (90, 0, 0))
    counts = {}
    bpy.ops.mesh.primitive_cube_add()
    counts["cube"] = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)[0].triangle_count
    bpy.context.active_object.modifiers.new("Subsurf", "SUBSURF").levels = 2
    counts["subdivided"] = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)[0].triangle_count
    bpy.ops.object.text_add(location=(2, 0, 0))
    counts["text"] = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)[0].triangle_count
    bpy.ops.curve.primitive_bezier_circle_add(location=(-2, 0, 0))
    bpy.context.active_object.data.bevel_depth = 0.1
    counts["curve"] = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)[0].triangle_count
    assert counts["cube"] == 12
    assert counts["subdivided"] == 12 * 16                       # two Catmull-Clark levels: 4^2 per face
    assert counts["text"] > counts["subdivided"] and counts["curve"] > counts["text"]


def test_bounce_passes_reach_blender_and_sum_to_combined(bpy_module, engine, tmp_path, monkeypatch):
    from ovtigre.testkit import blender_scenes as bs
    seen = spy_passes(monkeypatch)
    scene = bs.cornell_emissive()
    scene.ovtigre.bounce_passes = True
    scene.ovtigre.bounce_pass_count = 2
    _render(bpy_module, scene, tmp_path / "bounces.exr")
    names = ["Bounce 0", "Bounce 1", "Bounce 2", "Bounce >2"]
    assert set(names) <= set(seen), sorted(seen)
    total = sum(seen[n].astype(np.float64) for n in names)
    combined = seen["Combined"][:, :3]
    assert np.allclose(total, combined, rtol=1e-5, atol=1e-6 * combined.max())   # float32 passes
    assert seen["Bounce 0"].max() > 0 and seen["Bounce >2"].max() > 0


@pytest.mark.parametrize("method", ["DIRECT", "WHITTED", "DISTRIBUTED", "RADIOSITY"])
def test_every_method_renders_from_blender(bpy_module, engine, tmp_path, method):
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.ovtigre.method = method
    scene.ovtigre.radiosity_patch_size = 1.0
    img = read_exr_rgb(_render(bpy_module, scene, tmp_path / f"{method}.exr", samples=4))
    assert not engine.last_result().errors and img.mean() > 0.02
    assert f"method:{method.lower()}" in engine.last_result().stats["features"]
    if method == "RADIOSITY":
        radiosity = engine.last_result().stats["radiosity"]
        assert radiosity["sides"] > 0 and radiosity["converged"]


def test_radiosity_over_budget_is_a_clear_error(bpy_module, engine, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.ovtigre.method = "RADIOSITY"
    scene.ovtigre.radiosity_patch_size = 0.01
    scene.ovtigre.radiosity_max_patches = 5000
    with pytest.raises(RuntimeError, match="budget of 5000"):     # an error report fails the operator
        _render(bpy_module, scene, tmp_path / "refused.exr", samples=1)
    errors = engine.last_result().errors
    assert len(errors) == 1 and "budget of 5000" in errors[0] and "patch size" in errors[0], errors


def test_cli_method_bounce_passes_and_layers(bpy_module, tmp_path):
    """The farm path: a .blend rendered with a method and bounce passes; the layers EXR holds them."""
    import OpenEXR

    from ovtigre.testkit import blender_scenes as bs
    bs.cornell()
    blend = tmp_path / "box.blend"
    bpy_module.ops.wm.save_as_mainfile(filepath=str(blend))
    layers = tmp_path / "layers.exr"
    r = subprocess.run(CLI + ["render", str(blend), "--samples", "2", "--method", "WHITTED", "--bounce-passes", "1",
                              "--layers", str(layers)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "box_0001.exr").exists()                  # the default output, next to the .blend
    with OpenEXR.File(str(layers)) as f:
        ch = f.channels()
        rgb = ch["RGBA"].pixels[..., :3].astype(np.float64)
        bounces = [ch[f"{n}.RGB"].pixels.astype(np.float64) for n in ("Bounce 0", "Bounce 1", "Bounce >1")]
    assert np.allclose(sum(bounces), rgb, rtol=1e-5, atol=1e-6 * rgb.max())
    assert bounces[1].max() > 0 and bounces[2].max() == 0      # Whitted: diffuse surfaces do not recurse


def test_cli_knows_every_method():
    import importlib.util

    from ovtigre.core.settings import METHODS
    spec = importlib.util.spec_from_file_location("ovtigre_cli", ROOT / "tools" / "ovtigre_cli.py")
    cli = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cli)
    parser = cli.build_parser()
    for command in (["demo"], ["render", "x.blend"]):
        assert [parser.parse_args(command + ["--method", m]).method for m in METHODS] == list(METHODS)
        with pytest.raises(SystemExit):
            parser.parse_args(command + ["--method", "PHOTON_MAPPING"])


def test_cancel_during_the_radiosity_solve(bpy_module, engine, tmp_path, monkeypatch):
    from ovtigre.testkit import blender_scenes as bs
    calls = []
    monkeypatch.setattr(engine.OvtigreRenderEngine, "cancel_requested",
                        lambda self: (calls.append(1), len(calls) > 1)[1])
    scene = bs.cornell()
    scene.ovtigre.method = "RADIOSITY"
    scene.ovtigre.radiosity_patch_size = 0.2
    scene.ovtigre.seed = 77                         # not in the solution cache
    bs.configure_ovtigre(scene, 4, 77)
    bs.render_exr(scene, tmp_path / "cancelled.exr")
    assert not engine.last_result().errors and len(calls) == 2


class _Layout:
    """Records what a panel draws (bpy cannot draw panels headless)."""

    def __init__(self, seen):
        self.seen, self.use_property_split, self.active = seen, False, True

    def column(self, **_):
        return _Layout(self.seen)

    row = column

    def separator(self):
        pass

    def prop(self, data, name, **_):
        assert hasattr(data, name), name
        self.seen.append(name)

    def operator(self, idname, **_):
        self.seen.append(idname)


@pytest.mark.parametrize("method", ["PATH", "RADIOSITY"])
def test_sampling_panel_draws_every_setting(bpy_module, method):
    from types import SimpleNamespace

    from ovtigre.addon.ui import OVTIGRE_PT_sampling
    scene = bpy_module.context.scene
    scene.ovtigre.method = method
    seen = []
    panel = SimpleNamespace(layout=_Layout(seen))
    OVTIGRE_PT_sampling.draw(panel, SimpleNamespace(scene=scene))
    assert {"method", "samples", "bounce_passes", "bounce_pass_count"} <= set(seen)
    assert ("radiosity_patch_size" in seen) == (method == "RADIOSITY")


def test_the_first_render_of_a_process_says_it_compiles_the_kernels(bpy_module, engine, tmp_path, monkeypatch):
    """The first wave compiles the shading kernels (or loads them from the cache): the status says so
    before it starts, and the stats keep its time; later renders go straight to sampling."""
    from ovtigre.addon import final_render
    from ovtigre.testkit import blender_scenes as bs
    monkeypatch.setattr(final_render, "_kernels_loaded", [False])
    stats = []
    engine.progress_hooks.append(lambda f, text: stats.append(text))
    try:
        _render(bpy_module, bs.cornell(), tmp_path / "first.exr")
        first = list(stats)
        assert engine.last_result().stats["first_wave_seconds"] > 0
        stats.clear()
        _render(bpy_module, bs.cornell(), tmp_path / "second.exr")
    finally:
        engine.progress_hooks.clear()
    assert first[0] == "Compiling kernels (once per version)..." and first[-1].startswith("Sample 8/8")
    assert not any("Compiling" in s for s in stats)
    assert "first_wave_seconds" not in engine.last_result().stats


@pytest.mark.parametrize("pixels, total", [(48 * 48, 64), (1920 * 1080, 64), (128 * 128, 32), (96 * 96, 2048),
                                           (10, 3), (48 * 48, 1), (1920 * 1080, 1000)])
def test_the_wave_schedule_covers_the_samples_without_small_waves(bpy_module, pixels, total):
    """Waves double from a first one of at most FIRST_WAVE_PATHS paths (one sample at least) and add
    up to the render's samples; the last folds in a tail under half a batch, so no wave after the first
    is under half the one before it, and none exceeds 1.5 batches."""
    from ovtigre.addon import final_render as fr
    batch, done, waves = fr.first_batch(pixels, total), 0, []
    assert batch == 1 or batch * pixels <= fr.FIRST_WAVE_PATHS < 2 * batch * pixels or batch == total
    while done < total:
        count = fr.wave_samples(batch, total - done)
        assert batch <= count <= 1.5 * batch or count == total - done < batch
        waves.append(count)
        done += count
        batch *= 2
    assert sum(waves) == total
    assert all(b >= a / 2 for a, b in zip(waves, waves[1:], strict=False))
