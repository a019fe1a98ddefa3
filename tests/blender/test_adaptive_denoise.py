"""Adaptive sampling and denoising in the final render, against the converged Cycles references.

* Adaptive sampling, on the room lit through a window (testkit window_room: the sky through the
  window converges at once, the glossy floor and the bounce-lit walls slowly): at an equal total
  number of samples, the adaptive image has a lower relMSE against the reference than the uniform
  one, it agrees with the reference by the block z-test (its variance from each pixel's own samples),
  and the Sample Count pass is the film's per-pixel count.
* Denoising, on the Cornell box at 16 spp: relMSE at least 5x lower than the noisy image's, the image
  mean kept within 1%, and on edge pixels (the top tenth of the reference's gradient) an error no
  larger than the noisy image's. Without Open Image Denoise the render warns and is not denoised.
"""
from pathlib import Path

import numpy as np
import pytest
from pass_spy import spy_passes

pytestmark = pytest.mark.blender
REFS = Path(__file__).resolve().parents[2] / "references"


def _reference(name):
    from ovtigre.core import read_exr_rgb
    from ovtigre.core.metrics import two_seed_variance
    a, b = read_exr_rgb(REFS / f"{name}_a.exr"), read_exr_rgb(REFS / f"{name}_b.exr")
    return 0.5 * (a + b), two_seed_variance(a, b)


def _render(bpy_module, tmp_path, scene, samples, seed=1, **props):
    from ovtigre.addon import engine
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    bs.configure_ovtigre(scene, samples, seed)
    for k, v in props.items():
        setattr(scene.ovtigre, k, v)
    img = read_exr_rgb(bs.render_exr(scene, tmp_path / f"{scene.name}_{samples}_{seed}.exr"))
    result = engine.last_result()
    assert not result.errors
    return img, result


def test_adaptive_sampling_beats_uniform_at_equal_budget(bpy_module, tmp_path, monkeypatch):
    from ovtigre.core.adaptive import AdaptiveSampling
    from ovtigre.core.metrics import block_ztest, relmse
    from ovtigre.testkit import blender_scenes as bs
    ref, ref_var = _reference("window_room")
    seen = spy_passes(monkeypatch)
    adaptive, result = _render(bpy_module, tmp_path, bs.window_room(), 512, use_adaptive_sampling=True,
                               adaptive_threshold=0.02, sample_count_pass=True)
    film = result.film
    assert np.array_equal(seen["Sample Count"][:, 0], film.count)
    rule = AdaptiveSampling(0.02, 0, 512)           # automatic minimum 52: the first check at 64 samples
    first_check = next(n for n in range(1, 513) if rule.is_check(n))
    assert film.count.min() == first_check == 64 and film.count.max() == 512
    budget = film.count.sum()
    spp = int(round(budget / film.pixel_count))
    assert spp < 0.75 * 512
    uniform, _ = _render(bpy_module, tmp_path, bs.window_room(), spp, use_adaptive_sampling=False)
    assert relmse(adaptive, ref) < relmse(uniform, ref)
    test = block_ztest(adaptive, film.variance_of_mean(), ref, ref_var)
    assert test.passed(0.98, 0.015), str(test)


def _edges(img, share=0.1):
    """Pixels in the top ``share`` of the image's gradient magnitude (luminance)."""
    y = img.mean(axis=-1)
    g = np.hypot(*np.gradient(y))
    return g >= np.quantile(g, 1.0 - share)


def test_denoised_cornell_box_is_closer_to_the_reference(bpy_module, tmp_path, monkeypatch):
    from ovtigre.core.metrics import relmse
    from ovtigre.testkit import blender_scenes as bs
    ref, _ = _reference("cornell")
    seen = spy_passes(monkeypatch)
    _, result = _render(bpy_module, tmp_path, bs.cornell(), 16, use_denoising=True)
    assert "denoise_seconds" in result.stats
    h, w = ref.shape[:2]
    denoised = seen["Combined"][:, :3].reshape(h, w, 3)
    noisy = seen["Noisy Image"][:, :3].reshape(h, w, 3)
    assert np.allclose(noisy, result.film.mean(), rtol=1e-6, atol=1e-7)
    assert relmse(noisy, ref) >= 5.0 * relmse(denoised, ref)
    assert np.allclose(denoised.mean(axis=(0, 1)), noisy.mean(axis=(0, 1)), rtol=0.01, atol=0)
    edges = _edges(ref)
    assert np.mean((denoised - ref)[edges] ** 2) <= np.mean((noisy - ref)[edges] ** 2)


def test_denoise_without_the_library_warns_and_renders_noisy(bpy_module, tmp_path, monkeypatch):
    from ovtigre.addon import denoising
    from ovtigre.core.denoise import ENV_LIBRARY
    from ovtigre.testkit import blender_scenes as bs
    monkeypatch.setattr(denoising, "library_dirs", lambda: [tmp_path])
    monkeypatch.setattr(denoising, "_cache", {})
    monkeypatch.delenv(ENV_LIBRARY, raising=False)
    seen = spy_passes(monkeypatch)
    img, result = _render(bpy_module, tmp_path, bs.cornell(), 4, use_denoising=True)
    assert any("Open Image Denoise was not found" in w and "not denoised" in w for w in result.warnings)
    assert np.array_equal(seen["Combined"], seen["Noisy Image"])
    assert np.allclose(img, result.film.mean(), rtol=1e-6, atol=1e-7)


def test_esc_during_denoising_stops_it_and_keeps_the_noisy_image(bpy_module, tmp_path, monkeypatch):
    """OIDN asks test_break() as it goes: a cancel while it runs ends it, and the image is the noisy one."""
    from ovtigre.addon import engine, final_render
    from ovtigre.testkit import blender_scenes as bs
    state = {"denoising": False, "asked": 0}
    original = final_render.FinalRender.denoise

    def denoise(self, film):
        state["denoising"] = True
        return original(self, film)

    def cancel_requested(self):
        state["asked"] += state["denoising"]
        return state["denoising"]

    monkeypatch.setattr(final_render.FinalRender, "denoise", denoise)
    monkeypatch.setattr(engine.OvtigreRenderEngine, "cancel_requested", cancel_requested)
    seen = spy_passes(monkeypatch)
    _, result = _render(bpy_module, tmp_path, bs.cornell(), 4, use_denoising=True)
    assert state["asked"] >= 1 and result.stats["cancelled"] and "denoise_seconds" not in result.stats
    assert np.array_equal(seen["Combined"], seen["Noisy Image"])


def test_adaptive_sampling_keeps_the_other_passes_and_the_time_limit(bpy_module, tmp_path, monkeypatch):
    """With adaptive sampling, the bounce passes still sum to Combined pixel by pixel (each pixel's
    terms are means over its own samples), the variance pass is each pixel's own, and a time limit
    still ends a render whose sample count it could never reach."""
    from ovtigre.testkit import blender_scenes as bs
    seen = spy_passes(monkeypatch)
    scene = bs.cornell_emissive()
    scene.ovtigre.bounce_passes, scene.ovtigre.bounce_pass_count = True, 1
    _, result = _render(bpy_module, tmp_path, scene, 256, use_adaptive_sampling=True, adaptive_threshold=0.05,
                        variance_pass=True)
    film = result.film
    assert film.count.min() < film.count.max()                  # pixels stopped at different counts
    names = ["Bounce 0", "Bounce 1", "Bounce >1"]
    total = sum(seen[n].astype(np.float64) for n in names)
    combined = seen["Combined"][:, :3]
    assert np.allclose(total, combined, rtol=1e-5, atol=1e-6 * combined.max())
    assert np.allclose(seen["Variance"], film.variance_of_mean().reshape(-1, 3), rtol=1e-5, atol=1e-12)
    _, result = _render(bpy_module, tmp_path, bs.cornell(), 100000, use_adaptive_sampling=True,
                        adaptive_threshold=0.0001, time_limit=0.5)
    assert 0 < result.film.samples_per_pixel < 100000 and not result.stats["cancelled"]
