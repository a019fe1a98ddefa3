"""Per-lamp options, as Cycles defines them: Cast Shadow off lets a lamp's light through every
occluder (its image equals the scene without the occluder, within noise), and Multiple Importance off
leaves the lamp to light samples alone, weight 1 (the same image as with MIS, within noise, and a
BSDF-only render no longer finds it); Camera visibility shows the lamp itself to camera rays (its
radiance, in closed form), with Multiple Importance on or off, and hides it by default."""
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


def _spread_film(spread, seed, shape="RECTANGLE", samples=64):
    """A 0.2 m area lamp of 30 W, 1 m above a 12 m white floor (albedo 0.8), facing it, seen from
    above; direct light only."""
    from ovtigre.core import AreaLight
    floor = np.array([[-6, -6, 0], [6, -6, 0], [6, 6, 0], [-6, 6, 0.0]])
    m = np.eye(4)
    m[2, 3] = 1.0                                   # emits along its -z: down onto the floor
    cam = np.eye(4)
    cam[:3, 3] = (0.0, 0.0, 5.0)
    scene = Scene(floor, np.array([[0, 1, 2], [0, 2, 3]]), materials=[Material("White", diffuse=(0.8,) * 3)],
                  lights=[AreaLight(m, 0.2, 0.2, (30.0, 30.0, 30.0), shape=shape, spread=spread)],
                  camera=Camera(cam, projection="ORTHO", ortho_scale=12.0))
    s = RenderSettings(samples=samples, seed=seed, sampler="random", max_bounces=0, filter_type="BOX",
                       filter_width=1.0)
    return render(scene, s, 48, 48)


def test_spread_narrows_the_beam_and_keeps_the_power():
    """Cycles' spread keeps the lamp's power: a 60-degree beam lands wholly on the floor, so the floor's
    mean radiance is the closed form rho P / (pi A_floor) within 4 standard errors. Beyond the beam
    (angle from the lamp > spread / 2, plus the lamp's own size) the floor is black; a 180-degree lamp
    lights it there."""
    spread = np.radians(60.0)
    expected = 0.8 * 30.0 / (np.pi * 12.0 ** 2)
    c = (np.arange(48) + 0.5) / 48 * 12.0 - 6.0
    x, y = np.meshgrid(c, c)
    outside = np.hypot(x, y) > np.tan(0.5 * spread) * 1.0 + 0.3
    for seed, shape in enumerate(("RECTANGLE", "ELLIPSE")):
        beam = _spread_film(spread, seed, shape, samples=256)
        se = np.sqrt(beam.variance_of_mean()[..., 0].sum()) / beam.pixel_count       # of the red channel's mean
        assert abs(beam.mean()[..., 0].mean() - expected) < 4 * se and se < 0.01 * expected
        wide = _spread_film(np.pi, seed + 2, shape)
        assert beam.mean()[outside].max() == 0.0 and wide.mean()[outside].min() > 0.0


def test_a_lamp_visible_to_the_camera_shows_its_radiance():
    """An orthographic camera looks straight into a 1 m square lamp of power P (Spread 180 degrees)
    and a sun of angle a off to the side of the frame: the pixels wholly on the lamp read P / (pi A) exactly
    (nothing else is in view; no floor), with MIS on or off; hidden from the camera (Blender's
    default), the image is black. A sun visible to the camera shows its disc, radiance E / (pi sin^2(a/2))."""
    from ovtigre.core import AreaLight, SunLight
    from ovtigre.core.kernel.ray_flags import RAY_VISIBILITY
    m = np.eye(4)
    m[:3, 3] = (0.0, 0.0, 2.0)              # facing down -z, the camera above looks down onto its back:
    m[:3, :3] = np.diag([1.0, -1.0, -1.0])  # turned over, it faces the camera
    cam = np.eye(4)
    cam[:3, 3] = (0.0, 0.0, 5.0)
    camera = Camera(cam, projection="ORTHO", ortho_scale=2.0)
    c = (np.arange(RES) + 0.5) / RES * 2.0 - 1.0
    inside = (np.abs(c)[None, :] < 0.45) & (np.abs(c)[:, None] < 0.45)
    for mis in (True, False):
        for seen in (True, False):
            lamp = AreaLight(m, 1.0, 1.0, (20.0, 10.0, 5.0), use_mis=mis,
                             visible_to=RAY_VISIBILITY if seen else RAY_VISIBILITY[1:])
            img = _film(Scene(lights=[lamp], camera=camera), 1).mean()
            if seen:
                assert np.allclose(img[inside], np.array([20.0, 10.0, 5.0]) / np.pi, rtol=1e-9)
            else:
                assert img.max() == 0.0
    angle = np.radians(10.0)
    sun = SunLight((0.0, 0.0, -1.0), (3.0, 3.0, 3.0), angle, visible_to=RAY_VISIBILITY)
    perspective = Camera(cam, fov=np.radians(5.0))
    img = _film(Scene(lights=[sun], camera=perspective), 1).mean()
    # The camera looks down -z; the sun's light travels -z: its disc is behind the camera. Turned round:
    up = Camera(np.diag([1.0, -1.0, -1.0, 1.0]) @ cam, fov=np.radians(5.0))
    disc = _film(Scene(lights=[sun], camera=up), 1).mean()
    assert img.max() == 0.0
    assert np.allclose(disc[RES // 2 - 4:RES // 2 + 4, RES // 2 - 4:RES // 2 + 4],
                       3.0 / (np.pi * np.sin(0.5 * angle) ** 2), rtol=1e-9)
