"""Russian roulette as Cycles plays it (core/kernel/integrator/roulette.py): at a surface hit, before
it shades, from the hit after the second scattering on; a ray that leaves the scene, and the
emission of the hit that ends a path, always count at the undivided throughput.

The scene is a periscope of two dark mirrors (weight RHO, Fresnel 1, so each reflection keeps RHO of
the light exactly) seen by an orthographic camera: every camera ray reflects off both, at 45 degrees,
and then finds either the world (constant) or an emissive black wall. Every sample of every pixel
then has one value, RHO^2 times what lies behind, and the film's sample variance is zero up to float
rounding. A roulette that ended the ray leaving the second mirror (the rule before stop 41) scatters
the samples: the ray goes on with probability RHO, weighted 1 / RHO."""
import numpy as np
import pytest

from ovtigre.core import Camera, Material, RenderSettings, Scene, render
from ovtigre.core.world import World
from ovtigre.testkit.shapes import merge, quad

RHO = 0.1
LE = np.array([0.3, 0.5, 0.9])
RES = 8


def _periscope(behind):
    """Camera at the origin looking down -z at mirror A (z = -2, facing +y +z), which sends the rays to
    +y onto mirror B (y = 3), which sends them on down -z: into the world, or onto a wall at z = -8."""
    s = 1 / np.sqrt(2)
    a = quad((0, 0, -2), (4, 0, 0), (0, 4 * s, -4 * s))         # normal (0, s, s)
    b = quad((0, 3, -2), (4, 0, 0), (0, -4 * s, 4 * s))         # normal (0, -s, -s)
    meshes, ids = [a, b], [0, 0, 0, 0]
    materials = [Material("DarkMirror", diffuse=(0, 0, 0),
                          lobes={"conductor": {"weight": (RHO,) * 3, "roughness": 0.0, "f0": (1, 1, 1)}})]
    world = World(tuple(LE))
    if behind == "wall":
        meshes.append(quad((0, 3, -8), (8, 0, 0), (0, 8, 0)))   # facing +z, towards mirror B
        ids += [1, 1]
        materials.append(Material("Glow", diffuse=(0, 0, 0), emission=tuple(LE)))
        world = World((0.0, 0.0, 0.0))
    v, t = merge(*meshes)
    cam = Camera(np.eye(4), projection="ORTHO", ortho_scale=1.0)
    return Scene(v, t, material_ids=ids, materials=materials, world=world, camera=cam)


@pytest.mark.parametrize("behind", ["world", "wall"])
def test_what_a_path_finds_after_two_mirrors_counts_in_full(behind):
    """Each sample is RHO^2 LE: the pixels' mean is that, and no pixel's samples spread."""
    settings = RenderSettings(samples=64, seed=3, sampler="random", max_bounces=8)
    film = render(_periscope(behind), settings, RES, RES)
    mean, var = film.mean(), film.variance_of_mean()
    np.testing.assert_allclose(mean, np.broadcast_to(RHO ** 2 * LE, mean.shape), rtol=1e-5)
    assert np.all(var <= (1e-6 * RHO ** 2 * LE) ** 2), var.max()


def test_the_roulette_still_ends_paths_that_hit_surfaces():
    """Past the second scattering a hit is played for: with the first roulette vertex moved to 1 (the
    second mirror's hit), the wall behind the periscope is reached by a share of the paths, weighted
    up, so the samples spread while their mean stays RHO^2 LE within 4 standard errors."""
    settings = RenderSettings(samples=256, seed=4, sampler="random", max_bounces=8, rr_min_bounces=1)
    film = render(_periscope("wall"), settings, RES, RES)
    mean, var = film.mean().reshape(-1, 3).mean(0), film.variance_of_mean().reshape(-1, 3).sum(0) / RES ** 4
    assert np.all(var > 0)
    assert np.all(np.abs(mean - RHO ** 2 * LE) <= 4 * np.sqrt(var)), (mean, RHO ** 2 * LE, np.sqrt(var))
