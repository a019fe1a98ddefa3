"""Per-lamp options, as Cycles defines them: Cast Shadow off lets a lamp's light through every
occluder (its image equals the scene without the occluder, within noise), and Multiple Importance off
leaves the lamp to light samples alone, weight 1 (the same image as with MIS, within noise, and a
BSDF-only render no longer finds it)."""
import numpy as np

from ovtigre.core import Camera, Material, PointLight, RenderSettings, Scene, render
from ovtigre.core.metrics import block_ztest

RES = 32


def _scene(occluder=True, **lamp):
    floor = [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0.0]]
    blocker = [[-0.3, -0.3, 0.8], [0.3, -0.3, 0.8], [0.3, 0.3, 0.8], [-0.3, 0.3, 0.8]]
    v = np.array(floor + (blocker if occluder else []), float)
    tris = [[0, 1, 2], [0, 2, 3]] + ([[4, 5, 6], [4, 6, 7]] if occluder else [])
    cam = np.eye(4)
    cam[:3, 3] = (0.0, 0.0, 5.0)
    return Scene(v, np.array(tris), materials=[Material("White", diffuse=(0.8, 0.8, 0.8))],
                 lights=[PointLight((0.1, 0.0, 1.6), (40.0, 40.0, 40.0), radius=0.3, **lamp)],
                 camera=Camera(cam, projection="ORTHO", ortho_scale=4.0))


def _film(scene, seed, light_sampling="MIS"):
    s = RenderSettings(samples=64, seed=seed, sampler="random", max_bounces=0, light_sampling=light_sampling)
    return render(scene, s, RES, RES)


def _agree(a, b):
    return block_ztest(a.mean(), a.variance_of_mean(), b.mean(), b.variance_of_mean()).passed(0.97, 0.02)


def _floor_under_blocker():
    """Pixels of the floor in the blocker's shadow (the blocker itself hides them from the camera: the
    orthographic view from above sees the blocker's top, so compare the ring around it)."""
    c = (np.arange(RES) + 0.5) / RES * 4.0 - 2.0
    x, y = np.meshgrid(c, c)
    r = np.maximum(np.abs(x - 0.1), np.abs(y))
    return (r > 0.45) & (r < 0.9)


def test_cast_shadow_off_lets_the_light_through():
    free = _film(_scene(occluder=False), 1)
    unshadowed = _film(_scene(cast_shadow=False), 2)
    shadowed = _film(_scene(), 3)
    ring = _floor_under_blocker()
    assert block_ztest(unshadowed.mean()[ring][:, None], unshadowed.variance_of_mean()[ring][:, None],
                       free.mean()[ring][:, None], free.variance_of_mean()[ring][:, None], b=1).passed(0.97, 0.02)
    assert shadowed.mean()[ring].mean() < 0.8 * free.mean()[ring].mean()          # the check can fail


def test_multiple_importance_off_is_the_same_image_from_light_samples_alone():
    assert _agree(_film(_scene(use_mis=False), 4), _film(_scene(), 5))
    assert _film(_scene(use_mis=False), 6, light_sampling="BSDF").mean().max() == 0.0
    assert _film(_scene(), 7, light_sampling="BSDF").mean().max() > 0.0
