"""The viewport's Rendered mode without its texture draw (addon/viewport/session.py), driven by real
depsgraph updates, as view_update receives them (a depsgraph_update_post handler sees the same
``depsgraph.updates`` before Blender clears them):

* a view change restarts accumulation and translates nothing;
* a material edit translates that one material again, and leaves the accelerator alone;
* a transform converts no mesh again (the cached object-space meshes are re-placed), and a lamp edit
  touches only the lamps;
* the accumulated passes converge to the final render of the same view (block z-test);
* a newer change stops the pass in flight between kernel launches;
* the view's camera, read back from the projection matrix, casts the scene camera's rays.
"""
import numpy as np
import pytest

pytestmark = pytest.mark.blender
WAIT = 900          # seconds a test waits for frames: the first render of a process may compile the kernels


def _view(bpy, scene, width, height, matrix_world=None, camera_view=False):
    from ovtigre.addon.viewport.view import View
    depsgraph = bpy.context.evaluated_depsgraph_get()
    cam = scene.camera
    projection = cam.calc_matrix_camera(depsgraph, x=width, y=height)
    m = cam.matrix_world if matrix_world is None else matrix_world
    return View.of(m.inverted(), projection, width, height, camera_view)


def _session(scene, samples, coarse_scale=4, **props):
    from ovtigre.addon.properties import viewport_settings
    from ovtigre.addon.viewport.session import ViewportSession
    scene.ovtigre.viewport_samples = samples
    for k, v in props.items():
        setattr(scene.ovtigre, k, v)
    return ViewportSession(viewport_settings(scene.ovtigre), coarse_scale=coarse_scale)


@pytest.fixture
def live(bpy_module):
    """A Cornell box in a viewport session that takes each depsgraph update as view_update would."""
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    scene.render.engine = "OVTIGRE"
    session = _session(scene, 4)
    view = _view(bpy, scene, 32, 24)
    session.sync(bpy.context.evaluated_depsgraph_get(), view)

    def on_update(_scene, depsgraph):
        session.sync(depsgraph, view)
    bpy.app.handlers.depsgraph_update_post.append(on_update)
    yield bpy, scene, session, view
    bpy.app.handlers.depsgraph_update_post.remove(on_update)
    session.close()


def _edit(bpy, fn):
    fn()
    bpy.context.evaluated_depsgraph_get().update()


def test_a_view_change_restarts_and_exports_nothing(live):
    bpy, scene, session, view = live
    first = session.wait(samples=4, timeout=WAIT)
    assert first.samples == 4 and first.pixels.shape == (24, 32, 4)
    exports = dict(session.export.exports)
    moved = scene.camera.matrix_world.copy()
    moved.translation.x += 0.3
    session.set_view(_view(bpy, scene, 32, 24, moved))
    assert session.frame().generation <= first.generation or session.frame().samples <= 4
    again = session.wait(samples=4, timeout=WAIT)
    assert again.generation > first.generation and again.samples == 4
    assert dict(session.export.exports) == exports
    assert np.abs(again.pixels - first.pixels).max() > 0.05         # it is the moved view
    session.set_view(_view(bpy, scene, 40, 30, moved))                # a resized view: the new size
    assert session.wait(samples=1, timeout=WAIT).pixels.shape == (30, 40, 4)
    assert dict(session.export.exports) == exports


def test_a_material_edit_translates_that_material_only(live):
    bpy, scene, session, view = live
    before = session.wait(samples=4, timeout=WAIT).pixels
    exports, accelerator = dict(session.export.exports), session.renderer.embree_scene
    red = bpy.data.materials["Red"].node_tree.nodes["Diffuse BSDF"].inputs["Color"]
    _edit(bpy, lambda: setattr(red, "default_value", (0.1, 0.1, 0.9, 1.0)))
    now = session.export.exports
    assert now["material"] == exports.get("material", 0) + 1
    assert now["mesh"] == exports["mesh"] and now["lights"] == exports["lights"] and now["world"] == exports["world"]
    assert session.renderer.embree_scene is accelerator
    slot = session.export.materials._index["Red"]
    assert np.allclose(session.renderer.scene.materials[slot].diffuse, (0.1, 0.1, 0.9))
    after = session.wait(samples=4, timeout=WAIT).pixels          # the red wall is now blue
    assert after[..., 0].sum() < 0.9 * before[..., 0].sum() and after[..., 2].sum() > 1.1 * before[..., 2].sum()


def test_a_transform_converts_no_mesh_and_a_lamp_edit_touches_only_lamps(live):
    bpy, scene, session, view = live
    session.wait(samples=1, timeout=WAIT)
    exports, revision = dict(session.export.exports), session.renderer.scene.geometry_revision
    block = scene.objects["TallBlock"]
    before = session.renderer.scene.vertices.copy()
    _edit(bpy, lambda: setattr(block, "location", (block.location.x + 0.05, block.location.y, block.location.z)))
    assert dict(session.export.exports) == exports                     # no conversion, no material, no lamp
    assert session.renderer.scene.geometry_revision == revision + 1
    moved = np.abs(session.renderer.scene.vertices - before).max(axis=1) > 0
    assert 0 < moved.sum() < len(before)                               # the tall block's vertices only
    accelerator = session.renderer.embree_scene
    lamp = scene.objects["Light"].data
    _edit(bpy, lambda: setattr(lamp, "energy", lamp.energy * 2))
    now = session.export.exports
    assert now["lights"] == exports["lights"] + 1
    assert now["mesh"] == exports["mesh"] and now.get("material", 0) == exports.get("material", 0)
    assert session.renderer.scene.geometry_revision == revision + 1
    assert session.renderer.embree_scene is accelerator


def test_a_node_group_edit_exports_the_lamps_whose_graph_uses_it(live):
    """A lamp's node graph may use a node group (or an image): editing it exports the lamps again."""
    bpy, scene, session, view = live
    lamp = scene.objects["Light"].data
    lamp.use_nodes = True
    group = bpy.data.node_groups.new("Dimmer", "ShaderNodeTree")
    group.interface.new_socket("Level", in_out="OUTPUT", socket_type="NodeSocketFloat")
    level = group.nodes.new("ShaderNodeValue")
    level.outputs[0].default_value = 1.0
    group.links.new(level.outputs[0], group.nodes.new("NodeGroupOutput").inputs[0])
    tree = lamp.node_tree
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    _edit(bpy, lambda: tree.links.new(node.outputs[0], tree.nodes["Emission"].inputs["Strength"]))
    session.wait(samples=1, timeout=WAIT)
    exports, power = dict(session.export.exports), np.asarray(session.renderer.scene.lights[0].power)
    _edit(bpy, lambda: setattr(level.outputs[0], "default_value", 0.25))
    assert session.export.exports["lights"] == exports["lights"] + 1
    session.wait(samples=1, timeout=WAIT)
    assert np.allclose(session.renderer.scene.lights[0].power, 0.25 * power)


def test_accumulated_passes_converge_to_the_final_render(bpy_module, tmp_path):
    """The viewport through the scene camera at the render's size, against an F12 render of another
    seed: the same picture within noise (both variances from each pixel's own samples)."""
    from ovtigre.addon import engine
    from ovtigre.core.metrics import block_ztest
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    bs.configure_ovtigre(scene, 128, seed=1)
    w, h = scene.render.resolution_x, scene.render.resolution_y
    bs.render_exr(scene, tmp_path / "final.exr")
    final = engine.last_result().film
    session = _session(scene, 96, seed=2)
    try:
        session.sync(bpy.context.evaluated_depsgraph_get(), _view(bpy, scene, w, h, camera_view=True))
        frame = session.wait(samples=96, timeout=WAIT)
        assert frame.samples == 96
        film = session.renderer.film
        test = block_ztest(film.mean(), film.variance_of_mean(), final.mean(), final.variance_of_mean())
        assert test.passed(), str(test)
        assert np.allclose(frame.pixels[..., :3], film.mean(), rtol=1e-6, atol=1e-6)
    finally:
        session.close()


def test_a_newer_change_stops_the_pass_in_flight(bpy_module):
    """A view change while a pass renders: the pass ends between launches, leaving pixels without
    its samples (it did not run to its end), and the new view renders."""
    import threading

    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    session = _session(scene, 1000, coarse_scale=1)
    session.settings.wave_size = 1 << 12          # a pass of 320 x 240 pixels is then 19 launches or more
    try:
        session.sync(bpy.context.evaluated_depsgraph_get(), _view(bpy, scene, 320, 240))
        session.wait(samples=1, timeout=WAIT)
        renderer, in_pass = session.renderer, threading.Event()
        original = renderer.add_samples

        def add_samples(count, should_stop=None):
            in_pass.set()
            return original(count, should_stop)
        renderer.add_samples = add_samples
        in_pass.wait(timeout=WAIT)
        film = renderer.film
        moved = scene.camera.matrix_world.copy()
        moved.translation.z += 0.1
        session.set_view(_view(bpy, scene, 320, 240, moved))
        assert "stop_seconds" in session.stats
        assert film.count.min() < film.count.max()            # stopped inside the pass
        assert session.wait(samples=1, timeout=WAIT).samples >= 1
    finally:
        session.close()


@pytest.mark.parametrize("kind, width, height, shift", [("PERSP", 64, 48, (0.1, -0.05)),
                                                        ("PERSP", 30, 50, (0.0, 0.2)),
                                                        ("ORTHO", 64, 40, (-0.1, 0.1))])
def test_the_view_camera_casts_the_scene_cameras_rays(bpy_module, kind, width, height, shift):
    """The camera read back from the projection matrix against sync_camera's, by the directions
    (perspective) or origins (orthographic) of the rays through the image's corners and centre."""
    from ovtigre.addon.sync import SyncLog, sync_camera
    from ovtigre.addon.viewport.view import camera_from_view
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    cam = scene.camera.data
    cam.type = kind
    cam.shift_x, cam.shift_y = shift
    ours = camera_from_view(_view(bpy, scene, width, height))
    theirs = sync_camera(scene, width, height, SyncLog())
    for x, y in ((0, 0), (width, height), (width / 2, height / 2), (0, height)):
        a, b = _ray(ours, x, y, width, height), _ray(theirs, x, y, width, height)
        assert np.allclose(a, b, atol=1e-6), (x, y, a, b)
    assert ours.clip_start == pytest.approx(theirs.clip_start, abs=1e-5) if kind == "PERSP" else True


def _ray(cam, x, y, width, height):
    """What the kernel's camera makes of film position (x, y): the direction (perspective) or the
    origin on the image plane (orthographic), in world space."""
    plane = cam.plane_scale(width, height)
    sx = (2 * x / width - 1) * plane[0] + 2 * cam.shift[0]
    sy = (2 * y / height - 1) * plane[1] + 2 * cam.shift[1]
    r = cam.matrix[:3, :3]
    if cam.projection == "ORTHO":            # the ray's line: its origin less the part along the view axis
        half = 0.5 * cam.ortho_scale
        o = r @ np.array([sx * half, sy * half, 0.0]) + cam.matrix[:3, 3]
        return o - np.dot(o, r[:, 2]) * r[:, 2]
    t = np.tan(0.5 * cam.fov)
    d = r @ np.array([sx * t, sy * t, -1.0])
    return d / np.linalg.norm(d)


def test_a_material_preview_renders_like_cycles(bpy_module, tmp_path, monkeypatch):
    """A preview render (bl_use_preview: Blender renders its preview scenes with is_preview set, in a
    job headless Blender never runs, so the engine's render is told it is one here) of a preview-like
    scene, against Cycles' image of it by the block z-test: the preview's own settings (128 samples,
    adaptive: some pixels stop early), never denoised, no warnings reported."""
    from ovtigre.addon import engine, final_render
    from ovtigre.addon.final_render import PREVIEW_SETTINGS
    from ovtigre.core import read_exr_rgb
    from ovtigre.core.metrics import block_ztest, two_seed_variance
    from ovtigre.testkit import blender_scenes as bs
    refs = []
    for seed in (1, 2):
        scene = bs.material_preview()
        bs.configure_cycles(scene, 256, seed)
        refs.append(read_exr_rgb(bs.render_exr(scene, tmp_path / f"cycles_{seed}.exr")))
    ref, ref_var = 0.5 * (refs[0] + refs[1]), two_seed_variance(*refs)
    scene = bs.material_preview()
    bs.configure_ovtigre(scene, 4096, 3)
    scene.ovtigre.use_denoising = True                  # previews are never denoised
    preview = final_render.FinalRender
    monkeypatch.setattr(engine, "FinalRender", lambda *a, **k: preview(*a, **{**k, "preview": True}))
    img = read_exr_rgb(bs.render_exr(scene, tmp_path / "preview.exr"))
    result = engine.last_result()
    assert not result.errors and not result.warnings
    film = result.film
    assert film.count.max() <= PREVIEW_SETTINGS["samples"] and film.count.min() < PREVIEW_SETTINGS["samples"]
    assert "denoise_seconds" not in result.stats
    test = block_ztest(img, film.variance_of_mean(), ref, ref_var)
    assert test.passed(0.98, 0.02), str(test)


def test_viewport_denoise_runs_once_it_stops_refining(bpy_module, tmp_path):
    """With Denoise on, the last frame (at Max Samples) is OIDN's, nearer a converged render than the
    noisy passes; the frames before it are not denoised."""
    from ovtigre.addon import denoising, engine
    from ovtigre.core.metrics import relmse
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    bs.configure_ovtigre(scene, 512, seed=1)
    bs.render_exr(scene, tmp_path / "converged.exr")
    reference = engine.last_result().film.mean()
    w, h = scene.render.resolution_x, scene.render.resolution_y
    session = _session(scene, 8, seed=2)
    seen = []
    session.on_frame = lambda: seen.append(session.frame())
    try:
        session.sync(bpy.context.evaluated_depsgraph_get(), _view(bpy, scene, w, h, camera_view=True),
                     denoiser=denoising.denoiser())
        last = session.wait(timeout=WAIT)
        assert last.denoised and last.samples == 8
        assert not any(f.denoised for f in seen[:-1])
        noisy = session.renderer.film.mean()
        assert relmse(last.pixels[..., :3], reference) < 0.5 * relmse(noisy, reference)
    finally:
        session.close()


def test_viewport_adaptive_sampling_ends_refining_early(bpy_module):
    """With the Viewport panel's Noise Threshold on, the passes end once every pixel has stopped,
    before Max Samples, and the pixels took different counts."""
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    scene = bs.cornell()
    session = _session(scene, 1024, viewport_use_adaptive_sampling=True, viewport_adaptive_threshold=0.03)
    try:
        assert session.settings.use_adaptive_sampling and session.settings.adaptive_threshold == pytest.approx(0.03)
        session.sync(bpy.context.evaluated_depsgraph_get(), _view(bpy, scene, 32, 24))
        last = session.wait(timeout=WAIT)
        count = session.renderer.film.count
        assert session.renderer.converged and last.samples < 1024
        assert count.min() < count.max() <= last.samples
    finally:
        session.close()


def test_the_frame_draws_through_the_gpu_module(bpy_module):
    """draw.py on whatever OpenGL this machine has (software OpenGL counts), in a process of its own:
    two successive Frames come out of a float framebuffer as they went in, rows in order, to the
    half-float texture's precision (2^-11 relative)."""
    import json
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    r = subprocess.run([sys.executable, str(Path(__file__).parent / "gpu" / "draw_frames.py"), str(root / "tools")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    result = json.loads(r.stdout.strip().splitlines()[-1])
    if "skip" in result:
        pytest.skip(f"no GPU context here: {result['skip']}")
    assert max(result["diffs"]) <= 1e-3, result


def test_an_update_that_changes_nothing_rendered_keeps_the_pass_going(live):
    """A selection (an update nothing rendered depends on) neither exports nor restarts; leaving
    camera view restarts without the scene camera's depth of field, and entering it with it."""
    bpy, scene, session, view = live
    session.wait(samples=4, timeout=WAIT)
    generation, exports = session.frame().generation, dict(session.export.exports)
    _edit(bpy, lambda: scene.objects["TallBlock"].select_set(True))
    assert session.frame().generation == generation and dict(session.export.exports) == exports
    scene.camera.data.dof.use_dof, scene.camera.data.dof.aperture_fstop = True, 1.0
    _edit(bpy, lambda: scene.camera.data.update_tag())
    through = _view(bpy, scene, 32, 24, camera_view=True)
    session.sync(bpy.context.evaluated_depsgraph_get(), through)
    assert session.renderer.scene.camera.aperture_radius > 0
    session.set_view(view)                              # the same matrices, out of camera view
    assert session.renderer.scene.camera.aperture_radius == 0


def test_moving_a_collection_instance_moves_its_geometry(live):
    """An empty instancing a collection is no mesh of its own: moving it re-places its instances
    (their meshes are not converted again)."""
    bpy, scene, session, view = live
    from ovtigre.testkit import blender_scenes as bs
    collection = bpy.data.collections.new("Props")
    cube = bs._cube(scene, "Prop", 0.2, (0.0, 0.0, 0.0), (0.2, 0.8, 0.2))
    scene.collection.objects.unlink(cube)
    collection.objects.link(cube)
    empty = bpy.data.objects.new("PropInstance", None)
    empty.instance_type, empty.instance_collection = "COLLECTION", collection
    empty.location = (0.0, 0.0, 0.5)
    _edit(bpy, lambda: scene.collection.objects.link(empty))
    before = session.renderer.scene.vertices.copy()
    conversions = session.export.exports["mesh"]
    _edit(bpy, lambda: setattr(empty, "location", (0.1, 0.0, 0.5)))
    after = session.renderer.scene.vertices
    assert session.export.exports["mesh"] == conversions
    assert len(after) == len(before) and 0 < (np.abs(after - before).max(axis=1) > 0).sum() == 8
