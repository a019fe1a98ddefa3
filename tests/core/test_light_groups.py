"""Light groups, as Cycles' Combined_<group> passes: each pass holds the light its emitters gave
(lamps, emissive meshes, the world), at every bounce. Claims: groups that hold every emitter add
up to Combined sample for sample (the same paths, float rounding apart); a group's pass equals,
within noise, the render in which its emitters are the only ones; an emitter in no group is in no
pass; a group with no member is black; bounce passes and light groups split the same samples."""
import numpy as np

from ovtigre.core import AreaLight, Camera, Material, PointLight, RenderSettings, Scene, render
from ovtigre.core.metrics import block_ztest, two_seed_variance

RES = 24
GROUPS = ("key", "fill", "glow", "sky", "empty")


def _scene(lamp_groups=(0, 1), panel_group=2, world_group=3, keep=("key", "fill", "glow", "sky")):
    """A white floor and wall, a point lamp ("key"), an area lamp ("fill"), an emissive panel
    ("glow") and a blue world ("sky"); ``keep`` leaves out the emitters not named (the panel stays,
    not emitting)."""
    floor = [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0.0]]
    wall = [[-2, 1, 0], [2, 1, 0], [2, 1, 2], [-2, 1, 2.0]]
    panel = [[-1.5, -0.5, 0.6], [-0.9, -0.5, 0.6], [-0.9, 0.5, 1.4], [-1.5, 0.5, 1.4]]
    v = np.array(floor + wall + panel, float)
    tris = [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [8, 9, 10], [8, 10, 11]]
    glow = Material("Glow", diffuse=(0.2, 0.2, 0.2), emission=(3.0, 2.0, 1.0) if "glow" in keep else (0, 0, 0))
    white = Material("White", diffuse=(0.8, 0.8, 0.8))
    lights = []
    if "key" in keep:
        lights.append(PointLight((0.6, -0.4, 1.2), (60.0, 55.0, 50.0), radius=0.1, light_group=lamp_groups[0]))
    if "fill" in keep:
        m = np.eye(4)
        m[:3, 3] = (1.2, -1.0, 1.8)
        lights.append(AreaLight(m, 0.5, 0.5, (30.0, 30.0, 40.0), light_group=lamp_groups[1]))
    from ovtigre.core.world import World
    world = World((0.1, 0.15, 0.3) if "sky" in keep else (0, 0, 0), light_group=world_group)
    cam = np.eye(4)
    cam[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]          # looking along +y at the wall
    cam[:3, 3] = (0.0, -4.0, 1.0)
    return Scene(v, np.array(tris), np.array([0, 0, 0, 0, 1, 1]), [white, glow], lights=lights, world=world,
                 camera=Camera(cam, fov=np.radians(60)), light_groups=GROUPS,
                 triangle_groups=[-1, -1, -1, -1, panel_group, panel_group])


def _film(scene, seed, samples=64, bounce_passes=-1):
    s = RenderSettings(samples=samples, seed=seed, sampler="random", max_bounces=3, bounce_passes=bounce_passes)
    return render(scene, s, RES, RES)


def test_groups_holding_every_emitter_add_up_to_combined():
    film = _film(_scene(), 1)
    parts = sum(film.light_group(g) for g in range(len(GROUPS)))
    assert np.allclose(parts, film.mean(), rtol=1e-9, atol=1e-12)
    for g in range(4):
        assert film.light_group(g).mean() > 0.01 * film.mean().mean(), GROUPS[g]
    assert film.light_group(GROUPS.index("empty")).max() == 0.0


def _two_seeds(pass_of, scene, seed, samples=64):
    """The mean of a pass over two seeds and its variance from their difference (a pass has no sum
    of squares of its own; its light is picked less often than alone, so it is noisier than that)."""
    a, b = pass_of(_film(scene, seed, samples)), pass_of(_film(scene, seed + 1, samples))
    return 0.5 * (a + b), two_seed_variance(a, b)


def test_a_group_pass_is_the_render_of_its_emitters_alone():
    for g, name in enumerate(GROUPS[:4]):
        mean, var = _two_seeds(lambda f, g=g: f.light_group(g), _scene(), 20 + 2 * g)
        alone = _film(_scene(keep=(name,)), 10 + g, samples=128)
        t = block_ztest(mean, var, alone.mean(), alone.variance_of_mean())
        assert t.passed(0.97, 0.03), (name, t)


def test_an_emitter_in_no_group_is_in_no_pass():
    mean, var = _two_seeds(lambda f: sum(f.light_group(g) for g in range(len(GROUPS))), _scene(panel_group=-1), 3)
    without = _film(_scene(keep=("key", "fill", "sky")), 5, samples=128)
    t = block_ztest(mean, var, without.mean(), without.variance_of_mean())
    assert t.passed(0.97, 0.03), t
    film = _film(_scene(panel_group=-1), 6)
    assert film.mean().mean() > 1.05 * sum(film.light_group(g) for g in range(len(GROUPS))).mean()


def test_bounce_passes_and_light_groups_split_the_same_samples():
    film = _film(_scene(), 5, bounce_passes=1)
    bounces = sum(film.bounce(i) for i in range(3))
    groups = sum(film.light_group(g) for g in range(len(GROUPS)))
    assert np.allclose(bounces, film.mean(), rtol=1e-9, atol=1e-12)
    assert np.allclose(groups, film.mean(), rtol=1e-9, atol=1e-12)
