"""Same seed: bit-identical. Different seeds: independent, mergeable films."""
import numpy as np

from ovtigre.core import Renderer, RenderSettings, render
from ovtigre.core.demo_scenes import cornell_box
from ovtigre.core.metrics import block_ztest

RES = 24


def film(seed, samples=32, **kw):
    return render(cornell_box(), RenderSettings(samples=samples, seed=seed, max_bounces=4, **kw), RES, RES)


def test_same_seed_is_bit_identical():
    a, b = film(5), film(5)
    assert np.array_equal(a.sum, b.sum) and np.array_equal(a.sum_sq, b.sum_sq)


def test_bit_identical_whatever_the_wave_size_and_threads():
    a = film(5, threads=2)
    for b in (film(5, wave_size=1000, threads=1), film(5, wave_size=37, threads=3)):
        assert np.array_equal(a.sum, b.sum) and np.array_equal(a.sum_sq, b.sum_sq)
        assert all(np.array_equal(a.aov_sum[k], b.aov_sum[k]) for k in a.aov_sum)


def test_progressive_equals_one_go():
    scene = cornell_box()
    r = Renderer(scene, RenderSettings(samples=32, seed=5, max_bounces=4), RES, RES)
    for k in (1, 1, 2, 4, 8, 16):
        r.add_samples(k)
    assert np.allclose(r.film.mean(), film(5).mean(), rtol=1e-9)


def test_different_seeds_differ_by_noise_only():
    a, b = film(1), film(2)
    assert not np.array_equal(a.sum, b.sum)
    t = block_ztest(a.mean(), a.variance_of_mean(), b.mean(), b.variance_of_mean())
    assert t.pass_fraction >= 0.99, str(t)


def test_merged_film_matches_double_spp_in_distribution():
    merged = film(1, 32).merge(film(2, 32))
    single = film(3, 64)
    assert merged.samples_per_pixel == single.samples_per_pixel == 64
    t = block_ztest(merged.mean(), merged.variance_of_mean(), single.mean(), single.variance_of_mean())
    assert t.pass_fraction >= 0.99, str(t)
    # Variance of the mean halves when samples double.
    ratio = film(1, 32).variance_of_mean().mean() / merged.variance_of_mean().mean()
    assert 1.6 < ratio < 2.5


def test_a_ten_percent_brighter_light_is_detected():
    """The block test used above is able to fail."""
    a = film(1, 64)
    b = render(cornell_box(light_power=44.0), RenderSettings(samples=64, seed=2, max_bounces=4), RES, RES)
    t = block_ztest(b.mean(), b.variance_of_mean(), a.mean(), a.variance_of_mean())
    assert not t.passed(), str(t)
