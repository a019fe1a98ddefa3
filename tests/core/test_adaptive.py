"""Adaptive sampling (core/adaptive.py): Cycles' settings, its noise measure, the 3x3 filter, and the
stopping rule on a render whose pixels' noise is known.

The render: a dark square (albedo 0.05) under a uniform world, seen by an orthographic camera through a
box filter. A pixel wholly outside the square sees the world in every sample: zero variance, so it
stops at the first check (80 samples at the default threshold, whose automatic minimum is 64). A pixel
the square's edge cuts in half is a coin toss between the world (R+G+B = 1.4) and nearly black: Cycles'
measure there is about sqrt(2/pi) * 0.7 / sqrt(N) / sqrt(0.7) = 0.67 / sqrt(N), above the scaled
threshold 5 * 0.01 until N ~ 180, so it keeps sampling well past the minimum.
"""
import math

import numpy as np
import pytest

from ovtigre.core import Camera, Film, Material, Renderer, RenderSettings, Scene, adaptive

RES, SCALE = 32, 2.0
X0, Y0, SIDE = -0.53, -0.47, 1.0           # edges off the pixel grid
WORLD = np.array([0.2, 0.4, 0.8])


def test_cycles_automatic_settings():
    # Cycles' comment in integrator.cpp: threshold 0.1 -> 32, 0.01 -> 64, 0.001 -> 128.
    assert [adaptive.automatic_min_samples(0, t) for t in (0.1, 0.01, 0.001)] == [32, 64, 128]
    assert adaptive.automatic_min_samples(2, 0.01) == 4 and adaptive.automatic_min_samples(100, 0.01) == 100
    assert adaptive.automatic_threshold(0.0, 64) == pytest.approx(1 / 64)
    assert adaptive.automatic_threshold(0.0, 4096) == 0.001
    a = adaptive.AdaptiveSampling(0.01, 0, 1024)
    # Cycles filters after 0-based sample s > min_samples with s % 16 == 15: the first at 80 samples.
    assert [n for n in range(1, 129) if a.is_check(n)] == [80, 96, 112, 128]


def test_every_pixel_samples_up_to_the_first_check_in_one_call():
    """Before the first check no pixel can stop, so the renderer traces up to it at once (one call,
    not five of 16 samples, each ending with threads waiting); after it, a call per 16 samples."""
    a = adaptive.AdaptiveSampling(0.01, 0, 1024)
    assert [a.next_boundary(s) for s in (0, 16, 79)] == [80, 80, 80]
    a.active = np.ones(4, bool)
    assert [a.next_boundary(s) for s in (80, 95, 96)] == [96, 96, 112]


def test_noise_measure_is_cycles_half_buffer_measure_in_expectation():
    """Cycles reads sum_c |I_c - A_c| from a second buffer holding twice every other sample. Over many
    pixels of iid samples, the mean of that measure equals the mean of ours within 4 standard errors."""
    rng = np.random.default_rng(3)
    pixels, n = 20000, 64
    sigma = np.array([0.05, 0.2, 0.6])
    samples = 0.3 + sigma * rng.standard_normal((pixels, n, 3))
    film = Film(pixels, 1)
    film.sum, film.sum_sq, film.count = samples.sum(1), (samples ** 2).sum(1), np.full(pixels, float(n))
    ours = adaptive.noise_error(film)
    full = samples.mean(1)
    half = 2.0 * samples[:, ::2].sum(1) / n
    intensity = full.sum(1)
    cycles = np.abs(full - half).sum(1) / (1e-4 + np.sqrt(intensity))
    diff = cycles - ours
    assert abs(diff.mean()) < 4 * diff.std() / math.sqrt(pixels)
    assert ours.mean() == pytest.approx(math.sqrt(2 / math.pi) * sigma.sum() / math.sqrt(n) / math.sqrt(0.9),
                                        rel=0.02)


def test_filter_keeps_the_3x3_neighbourhood_of_a_noisy_pixel_sampling():
    mask = np.zeros((6, 7), bool)
    mask[2, 3] = True
    mask[5, 0] = True
    grown = adaptive.dilate(mask.reshape(-1), 7, 6).reshape(6, 7)
    expected = np.zeros((6, 7), bool)
    expected[1:4, 2:5] = True
    expected[4:6, 0:2] = True
    assert (grown == expected).all()


def _renderer(samples, seed=1, **settings):
    v = np.array([[X0, Y0, 0], [X0 + SIDE, Y0, 0], [X0 + SIDE, Y0 + SIDE, 0], [X0, Y0 + SIDE, 0.0]])
    cam = np.eye(4)
    cam[2, 3] = 5.0
    scene = Scene(v, np.array([[0, 1, 2], [0, 2, 3]]), materials=[Material("Dark", diffuse=(0.05,) * 3)],
                  world=WORLD, camera=Camera(cam, projection="ORTHO", ortho_scale=SCALE))
    s = RenderSettings(samples=samples, seed=seed, sampler="random", filter_type="BOX", filter_width=1.0,
                       use_adaptive_sampling=True, **settings)
    return Renderer(scene, s, RES, RES)


def _coverage():
    """Each pixel's share of the square (box filter: its area inside), (RES, RES), bottom row first."""
    edges = np.arange(RES + 1) / RES * SCALE - SCALE / 2
    ox = np.clip(np.minimum(edges[1:], X0 + SIDE) - np.maximum(edges[:-1], X0), 0, None) * RES / SCALE
    oy = np.clip(np.minimum(edges[1:], Y0 + SIDE) - np.maximum(edges[:-1], Y0), 0, None) * RES / SCALE
    return oy[:, None] * ox[None, :]


def _far_from(mask, distance):
    """Pixels more than ``distance`` pixels (Chebyshev) from every pixel of ``mask``."""
    near = mask.copy()
    for _ in range(distance):
        near = adaptive.dilate(near.reshape(-1), RES, RES).reshape(RES, RES)
    return ~near


def test_constant_region_stops_at_the_minimum_and_edges_keep_sampling():
    r = _renderer(256)
    try:
        r.add_samples(256)
        count = r.film.count.reshape(RES, RES)
        cover = _coverage()
        background = _far_from(cover > 0, 2)
        halves = (cover > 0.3) & (cover < 0.7)
        assert background.sum() > 300 and halves.sum() > 40
        assert (count[background] == 80).all()
        assert (count[halves] >= 160).all()
        assert r.converged and r.stats["active_pixels"] == 0
    finally:
        r.close()


def test_stopped_pixels_are_revisited_so_their_count_keeps_growing():
    """A pixel that stopped at 80 samples is given the next 16 once 16 x 80 = 1280 samples are drawn,
    and 16 more at 16 x 96 = 1536: 112 at the end of a 1600-sample render."""
    r = _renderer(1600)
    try:
        r.add_samples(1600)
        count = r.film.count.reshape(RES, RES)
        background = _far_from(_coverage() > 0, 2)
        assert (count[background] == 112).all()
        assert count.max() <= 1600
    finally:
        r.close()


def test_adaptive_render_is_deterministic_in_any_chunking():
    a, b = _renderer(192, seed=5), _renderer(192, seed=5)
    try:
        a.add_samples(192)
        for k in (7, 50, 100, 35):
            b.add_samples(k)
        assert np.array_equal(a.film.count, b.film.count)
        assert np.allclose(a.film.sum, b.film.sum, rtol=1e-12, atol=0)
    finally:
        a.close()
        b.close()
