"""Film output: EXR layers round-trip; pixel filter importance sampling matches Blackman-Harris."""
import numpy as np
from stats_util import chi2_test

from ovtigre.core import RenderSettings, read_exr_rgb, render
from ovtigre.core.demo_scenes import cornell_box
from ovtigre.core.film import PixelFilter, blackman_harris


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
