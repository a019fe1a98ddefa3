"""The renderer's interactive calls (the viewport's): restart, resize, refresh and stopping anywhere.
Each is checked against a renderer built afresh for the same state: bit for bit, as the sampler
keys every sample by pixel and index."""
import dataclasses

import numpy as np

from ovtigre.core import Renderer, RenderSettings
from ovtigre.core.demo_scenes import cornell_box
from ovtigre.core.metrics import block_ztest

RES = 24


def settings(**kw):
    return RenderSettings(**{"samples": 8, "seed": 3, "max_bounces": 4, **kw})


def fresh(scene, width=RES, height=RES, samples=8):
    r = Renderer(scene, settings(), width, height)
    try:
        return r.render(samples).sum.copy()
    finally:
        r.close()


def test_restart_discards_the_samples_and_a_new_camera_needs_no_rebuild():
    """A restart renders again what a fresh renderer does, bit for bit; through a moved camera (its
    coordinates still relative to the first camera's position, so float32 vertices round apart) the
    same picture as a fresh renderer of the moved view, within noise."""
    scene = cornell_box()
    r = Renderer(scene, settings(), RES, RES)
    r.render(8)
    r.restart()
    assert r.next_sample == 0 and r.film.count.max() == 0
    assert np.array_equal(r.render(8).sum, fresh(cornell_box()))
    moved = dataclasses.replace(scene.camera, matrix=scene.camera.matrix.copy())
    moved.matrix[0, 3] += 0.05
    accelerator = r.embree_scene
    r.restart(moved)
    ours = r.render(64)
    assert r.embree_scene is accelerator
    other = cornell_box()
    other.camera = moved
    theirs = Renderer(other, settings(seed=9), RES, RES)
    reference = theirs.render(64)
    theirs.close()
    r.close()
    t = block_ztest(ours.mean(), ours.variance_of_mean(), reference.mean(), reference.variance_of_mean())
    assert t.passed(0.98, 0.02), str(t)
    assert not np.allclose(ours.mean().reshape(-1, 3), fresh(cornell_box()) / 8, atol=1e-3)     # it moved


def test_resize_and_refresh_match_a_fresh_renderer():
    scene = cornell_box()
    r = Renderer(scene, settings(), RES, RES)
    r.render(4)
    r.resize(20, 16)
    assert np.array_equal(r.render(8).sum, fresh(cornell_box(), 20, 16))
    accelerator = r.embree_scene
    edited = [dataclasses.replace(m, diffuse=(0.2, 0.3, 0.9)) if i == 1 else m for i, m in enumerate(scene.materials)]
    scene.set_materials(edited)
    r.refresh()
    assert r.embree_scene is accelerator                   # the triangles did not change
    other = cornell_box()
    other.set_materials(edited)
    assert np.array_equal(r.render(8).sum, fresh(other, 20, 16))
    scene.set_geometry(scene.vertices + [0.0, 0.0, 0.01], scene.triangles, scene.material_ids)
    r.refresh()
    assert r.embree_scene is not accelerator
    r.close()


def test_stop_anywhere_ends_a_pass_after_the_launch_in_flight():
    """Without it a stop waits until every pixel has a sample; with it the pass ends at the first
    launch that finishes, and the pixels it did not reach keep no sample."""
    scene = cornell_box()
    for anywhere in (False, True):
        # 128 x 128 pixels in launches of MIN_LAUNCH_PATHS (1,024) paths: sixteen launches a pass.
        r = Renderer(scene, settings(wave_size=64, threads=1), 128, 128, stop_anywhere=anywhere)
        finished = r.add_samples(1, should_stop=lambda: True)
        count = r.film.count
        r.close()
        if anywhere:
            assert not finished and 0 < (count > 0).sum() < count.size
        else:
            assert finished and count.min() == 1


def test_a_calls_batches_cover_its_pixels_once_and_shrink_towards_its_end():
    """So that the threads end a call together: each batch a 2 * threads-th of the pixels left, at
    least MIN_LAUNCH_PATHS paths, at most wave_size / (2 threads), and the last batch of each thread
    an equal share of what is left."""
    from ovtigre.core.integrators.path import MIN_LAUNCH_PATHS, guided_sizes, launch_pool
    r = Renderer(cornell_box(), settings(threads=2, wave_size=1 << 16), 48, 48)
    try:
        tracer = r.integrator
        for count in (1, 4, 64):
            batches = tracer.launches((0, 0, 48, 48), count)
            sizes = np.array([len(b) for b in batches])
            assert np.array_equal(np.sort(np.concatenate([b[:, 0] for b in batches])), np.arange(48 * 48))
            floor, cap = -(-MIN_LAUNCH_PATHS // count), (1 << 16) // 4 // count
            head, tail = sizes[:-2], sizes[-2:]
            assert (head >= floor).all() and (sizes <= max(cap, floor)).all()
            assert (np.diff(sizes) <= 0).all() and tail[0] - tail[1] <= 1
            if count == 64:                      # a floor of 16 pixels: the batches shrink to it
                assert sizes[0] == min(48 * 48 // 4, cap) and head[-1] == floor
        mask = np.zeros(48 * 48, bool)
        mask[::97] = True                        # adaptive sampling's last few pixels: one batch a thread
        assert [len(b) for b in tracer.launches((0, 0, 48, 48), 16, mask)] == [12, 12]
        assert launch_pool(2) is launch_pool(2)  # one pool for every call
        # 200 pixels above a floor of 64: not 64, 64, 64 and 8, which keeps one thread busy for
        # 56 pixels while the other waits.
        assert guided_sizes(200, 2, 1 << 20, 64) == [64, 64, 36, 36]
        assert guided_sizes(1, 2, 8, 1) == [1]
    finally:
        r.close()
