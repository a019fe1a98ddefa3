"""The Holdout shader, as Cycles': a camera path that meets it loses that share of its throughput
from the pixel's alpha, with or without Film > Transparent; a full holdout ends the path (black,
alpha 0), a partial one leaves the rest of the material to render; it still blocks light and other
rays (a holdout card casts a shadow). Exact values: each is one path per sample."""
import numpy as np

from ovtigre.core import Camera, Material, PointLight, RenderSettings, Scene, render

RES = 8


def _film(holdout, emission=(0.0, 0.0, 0.0), film_transparent=False, lamp=False):
    """An orthographic camera filled by one card of ``holdout`` weight (and ``emission``); with
    ``lamp``, a wider view of the card over a floor a lamp lights. A box filter keeps each sample in
    its pixel."""
    card = [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1.0]]
    floor = [[-3, -3, 0], [3, -3, 0], [3, 3, 0], [-3, 3, 0.0]]
    mat = Material("Matte", diffuse=(0.0, 0.0, 0.0), emission=emission,
                   lobes={"holdout": {"weight": (holdout,) * 3}} if holdout else {})
    cam = np.eye(4)
    cam[:3, 3] = (0.0, 0.0, 5.0)
    lights = [PointLight((2.5, 0.0, 3.0), (200.0,) * 3)] if lamp else []
    scene = Scene(np.array(card + floor, float), np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]),
                  np.array([0, 0, 1, 1]), [mat, Material("Floor", diffuse=(0.8, 0.8, 0.8))], lights=lights,
                  camera=Camera(cam, projection="ORTHO", ortho_scale=1.2 if not lamp else 6.0))
    s = RenderSettings(samples=4, seed=1, sampler="random", film_transparent=film_transparent, filter_type="BOX")
    return render(scene, s, RES, RES)


def test_a_full_holdout_is_black_and_transparent():
    for transparent in (False, True):
        film = _film(1.0, emission=(2.0, 1.0, 0.5), film_transparent=transparent)
        assert film.alpha().max() == 0.0 and film.mean().max() == 0.0


def test_a_partial_holdout_takes_its_share_of_alpha_and_leaves_the_rest():
    film = _film(0.3, emission=(2.0, 1.0, 0.5))
    assert np.allclose(film.alpha(), 0.7) and np.allclose(film.mean(), (2.0, 1.0, 0.5))
    assert np.allclose(_film(0.0, emission=(2.0, 1.0, 0.5)).alpha(), 1.0)


def test_a_holdout_still_casts_its_shadow():
    lit = _film(0.0, lamp=True).mean()
    held = _film(1.0, lamp=True)
    shadow = (slice(0, RES), slice(RES // 2 - 3, RES // 2 - 2))    # floor beyond the card, away from the lamp
    assert held.alpha()[3:5, 3:5].max() == 0.0                       # the card itself
    assert np.allclose(held.mean()[shadow], lit[shadow])             # the card's shadow is the same
