"""Film output: EXR layers round-trip; pixel filter importance sampling matches Blackman-Harris."""
import numpy as np
from stats_util import chi2_test

from ovtigre.core import RenderSettings, read_exr_rgb, render
from ovtigre.core.demo_scenes import cornell_box
from ovtigre.core.film import Film, PixelFilter, blackman_harris


def test_exr_layers_round_trip(tmp_path):
    import OpenEXR
    film = render(cornell_box(), RenderSettings(samples=4, max_bounces=2), 16, 12)
    path = tmp_path / "f.exr"
    film.write_exr(path)
    assert np.allclose(read_exr_rgb(path), film.mean(), rtol=1e-6, atol=1e-7)
    with OpenEXR.File(str(path)) as f:
        ch = f.channels()
        assert {"RGBA", "variance.RGB", "depth.Z", "normal.XYZ", "albedo.RGB"} <= set(ch)
        assert np.all(ch["RGBA"].pixels[..., 3] == 1.0)             # opaque without Film > Transparent
        depth = ch["depth.Z"].pixels
        assert depth.shape == (12, 16) and np.all(depth > 0)


def test_filter_samples_follow_blackman_harris():
    f = PixelFilter("BLACKMAN_HARRIS", 1.5)
    rng = np.random.default_rng(0)
    x = f.sample(rng.random((200000, 2)))[:, 0]
    edges = np.linspace(-1.5, 1.5, 31)
    hist, _ = np.histogram(x, edges)
    fine = np.linspace(-1.5, 1.5, 30001)
    w = blackman_harris(fine, 1.5)
    cdf = np.concatenate([[0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(fine))])
    expected = np.diff(np.interp(edges, fine, cdf)) / cdf[-1] * len(x)
    _, _, p = chi2_test(hist, expected)
    assert p > 1e-3


def test_the_film_stage_drops_and_counts_bad_samples():
    """The counters the suite's sanity fixture reads: a NaN sample is counted and left out of the sums,
    a negative one is counted (and kept, as any sample)."""
    from ovtigre.core.device.tables import film_target
    from ovtigre.core.kernel.integrator.film import add_sample, pixel_block, write_pixel
    from ovtigre.core.kernel.math import zero_rows
    film = Film(1, 1)
    nonfinite, negative, rays = np.zeros(1, np.int64), np.zeros(1, np.int64), np.zeros((1, 2), np.int64)
    block = pixel_block(1)
    zero_rows(block)
    for sample in ([[np.nan, 0.0, 0.0]], [[-1.0, 0.0, 0.0]], [[2.0, 1.0, 0.5]]):
        add_sample(block, np.array(sample), 1.0, 1.0, 0.0)
    write_pixel(film_target(film, nonfinite, negative, rays), 0, block)
    assert nonfinite[0] == 1 and negative[0] == 1 and film.count[0] == 3
    assert np.array_equal(film.sum[0], [1.0, 1.0, 0.5]) and rays[0, 0] == 3
