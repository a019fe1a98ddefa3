"""Film > Transparent: camera rays that leave the scene give alpha 0 and no world colour, while the
world still lights the scene. Closed forms on a white square under a uniform world, seen by an
orthographic camera: the square reflects rho * Lw (it sees only the world), and its coverage of the
film, the sum of the pixels' alpha times their area, is its area."""
import numpy as np

from ovtigre.core import Camera, Material, RenderSettings, Scene, render

RES, SCALE = 32, 2.0                       # the film spans [-1, 1]^2
RHO, WORLD = 0.6, np.array([0.2, 0.4, 0.8])
X0, Y0, SIDE = -0.53, -0.47, 1.0           # edges off the pixel grid


def _film(transparent, samples=64, seed=1):
    v = np.array([[X0, Y0, 0], [X0 + SIDE, Y0, 0], [X0 + SIDE, Y0 + SIDE, 0], [X0, Y0 + SIDE, 0.0]])
    cam = np.eye(4)
    cam[2, 3] = 5.0
    scene = Scene(v, np.array([[0, 1, 2], [0, 2, 3]]), materials=[Material("White", diffuse=(RHO,) * 3)],
                  world=WORLD, camera=Camera(cam, projection="ORTHO", ortho_scale=SCALE))
    settings = RenderSettings(samples=samples, seed=seed, sampler="random", filter_type="BOX", filter_width=1.0,
                              film_transparent=transparent)
    return render(scene, settings, RES, RES)


def _pixel_centres():
    c = (np.arange(RES) + 0.5) / RES * SCALE - SCALE / 2
    return np.meshgrid(c, c)               # x, y of row-major (H, W), bottom row first


def _inside(margin):
    x, y = _pixel_centres()
    h = margin * SCALE / RES
    return (x > X0 + h) & (x < X0 + SIDE - h) & (y > Y0 + h) & (y < Y0 + SIDE - h)


def _outside(margin):
    x, y = _pixel_centres()
    h = margin * SCALE / RES
    return (x < X0 - h) | (x > X0 + SIDE + h) | (y < Y0 - h) | (y > Y0 + SIDE + h)


def test_background_is_transparent_and_black_where_the_square_is_opaque():
    f = _film(True)
    alpha, rgb = f.alpha(), f.mean()
    assert np.all(alpha[_outside(1.0)] == 0.0) and np.all(rgb[_outside(1.0)] == 0.0)
    assert np.all(alpha[_inside(1.0)] == 1.0)


def test_the_world_still_lights_the_square():
    """Inside the square each pixel is rho * Lw, transparent film or not, within 4 standard errors."""
    for transparent in (True, False):
        f = _film(transparent, samples=256)
        m, var = f.mean()[_inside(1.0)], f.variance_of_mean()[_inside(1.0)]
        z = (m.mean(axis=0) - RHO * WORLD) / np.sqrt(var.sum(axis=0) / len(m) ** 2)
        assert np.all(np.abs(z) < 4.0), (transparent, z)


def test_without_transparency_the_background_is_the_world_and_opaque():
    f = _film(False)
    assert np.all(f.alpha() == 1.0)
    assert np.allclose(f.mean()[_outside(1.0)], WORLD, rtol=0, atol=1e-12)


def test_coverage_is_the_square_area():
    """Sum of alpha x pixel area = 1: each pixel's alpha is a Bernoulli mean, variance a(1-a)/n."""
    n = 256
    f = _film(True, samples=n, seed=3)
    a = f.alpha()
    pixel_area = (SCALE / RES) ** 2
    se = np.sqrt((a * (1 - a) / (n - 1)).sum()) * pixel_area
    z = (a.sum() * pixel_area - SIDE * SIDE) / se
    assert abs(z) < 4.0, z
    shifted = (a.sum() * pixel_area - (SIDE * SIDE + 0.02)) / se     # the claim can fail: 2% more area
    assert abs(shifted) > 4.0, shifted
