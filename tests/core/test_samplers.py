"""chi^2 tests: each sampler's histogram against its integrated pdf (or area measure)."""
import numpy as np
import pytest
from stats_util import chi2_test

from ovtigre.core import PointLight, Scene, SunLight, warp
from ovtigre.core.lights import LightSet
from ovtigre.core.materials import MaterialTable
from ovtigre.core.rng import Sampler

N = 200_000
ALPHA = 1e-3


def uniforms(n=N, seed=5, kind="random"):
    return Sampler(seed, kind).get2d(0, np.zeros(n, np.uint32), np.arange(n, dtype=np.uint32))


def direction_histogram(dirs, axis, n_theta=12, n_phi=16, cos_min=-1.0):
    t, b = warp.orthonormal_basis(np.tile(axis, (len(dirs), 1)))
    z = dirs @ axis
    phi = np.arctan2((dirs * b).sum(1), (dirs * t).sum(1)) % (2 * np.pi)
    edges_z = np.linspace(cos_min, 1.0, n_theta + 1)
    hist, _, _ = np.histogram2d(z, phi, bins=[edges_z, np.linspace(0, 2 * np.pi, n_phi + 1)])
    return hist, edges_z, n_phi


def expected_from_pdf(pdf_of_cos, edges_z, n_phi, n, sub=64):
    """Integrate a rotationally symmetric pdf over (cos theta, phi) bins: dw = dcos dphi."""
    exp = []
    for a, b in zip(edges_z[:-1], edges_z[1:], strict=True):
        c = np.linspace(a, b, sub + 1)
        mid = 0.5 * (c[1:] + c[:-1])
        exp.append((pdf_of_cos(mid) * (b - a) / sub).sum() * 2 * np.pi / n_phi)
    return np.repeat(np.array(exp)[:, None], n_phi, axis=1) * n


def test_cosine_hemisphere():
    d = warp.cosine_hemisphere(uniforms())
    hist, edges, n_phi = direction_histogram(d, np.array([0, 0, 1.0]), cos_min=0.0)
    _, _, p = chi2_test(hist, expected_from_pdf(warp.cosine_hemisphere_pdf, edges, n_phi, N))
    assert p > ALPHA


def test_cosine_hemisphere_test_can_fail():
    """A uniform hemisphere sampler must be rejected by the cosine pdf."""
    u = uniforms()
    z = u[:, 0]
    r = np.sqrt(1 - z * z)
    d = np.stack([r * np.cos(2 * np.pi * u[:, 1]), r * np.sin(2 * np.pi * u[:, 1]), z], 1)
    hist, edges, n_phi = direction_histogram(d, np.array([0, 0, 1.0]), cos_min=0.0)
    _, _, p = chi2_test(hist, expected_from_pdf(warp.cosine_hemisphere_pdf, edges, n_phi, N))
    assert p < ALPHA


def light_set(lights):
    scene = Scene(lights=lights)
    return LightSet(scene, np.zeros(3), MaterialTable(scene.materials))


@pytest.mark.parametrize("radius,dist", [(0.3, 2.0), (1e-3, 5.0)])
def test_sphere_light_cone(radius, dist):
    ls = light_set([PointLight((0, 0, dist), (1, 1, 1), radius)])
    s = ls.sample(np.zeros((N, 3)), uniforms(seed=7))
    omc = 1 - np.sqrt(1 - (radius / dist) ** 2)
    hist, edges, n_phi = direction_histogram(s.wi, np.array([0, 0, 1.0]), cos_min=1 - omc)
    pdf = np.unique(np.round(s.pdf / s.pdf[0], 9))
    assert len(pdf) == 1                                     # uniform in the cone
    _, _, p = chi2_test(hist, expected_from_pdf(lambda c: np.full_like(c, s.pdf[0]), edges, n_phi, N))
    assert p > ALPHA
    hit = np.linalg.norm(s.wi * s.dist[:, None] - np.array([0, 0, dist]), axis=1)
    assert np.allclose(hit, radius, rtol=1e-6)               # sampled points lie on the sphere


@pytest.mark.parametrize("angle_deg", [1.0, 1e-3])
def test_sun_cone(angle_deg):
    d = np.array([0.3, -0.2, -1.0])
    ls = light_set([SunLight(tuple(d), (1, 1, 1), np.radians(angle_deg))])
    s = ls.sample(np.zeros((N, 3)), uniforms(seed=8))
    axis = -d / np.linalg.norm(d)
    omc = 2 * np.sin(np.radians(angle_deg) / 4) ** 2          # 1 - cos(half angle), stable
    assert np.all(s.wi @ axis >= 1 - omc * (1 + 1e-6))
    assert np.allclose(s.pdf, 1 / (2 * np.pi * omc), rtol=1e-9)
    # Histogram in the cone's own normalised coordinate (1 - cos) / (1 - cos_max): stable for tiny cones.
    t, b = warp.orthonormal_basis(np.tile(axis, (N, 1)))
    sin2 = (s.wi * t).sum(1) ** 2 + (s.wi * b).sum(1) ** 2
    x = (sin2 / (1 + np.sqrt(np.maximum(1 - sin2, 0)))) / omc
    phi = np.arctan2((s.wi * b).sum(1), (s.wi * t).sum(1)) % (2 * np.pi)
    hist, _, _ = np.histogram2d(x, phi, bins=[np.linspace(0, 1, 11), np.linspace(0, 2 * np.pi, 9)])
    _, _, p = chi2_test(hist, np.full(hist.shape, N / hist.size))
    assert p > ALPHA


def test_triangle_area_sampler():
    b1, b2 = warp.uniform_triangle(uniforms(seed=9))
    # Triangle (0,0), (1,0), (0,1) with point b1*(1,0) + b2*(0,1); grid cells on the diagonal are half inside.
    k = 10
    hist, _, _ = np.histogram2d(b1, b2, bins=[np.linspace(0, 1, k + 1)] * 2)
    i, j = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    area = np.where(i + j < k - 1, 1.0, np.where(i + j == k - 1, 0.5, 0.0)) / k ** 2
    _, _, p = chi2_test(hist[area > 0], (area[area > 0] / 0.5) * N)
    assert p > ALPHA
    assert hist[area == 0].sum() == 0


def _rect_light(size_x, size_y, height):
    from ovtigre.core import AreaLight
    m = np.eye(4)
    m[:3, 3] = (0.3, -0.2, height)
    return light_set([AreaLight(m, size_x, size_y, (1, 1, 1))])


def test_rectangle_light_solid_angle_sampler():
    """Points on the rectangle distributed as cos(theta_l) / d^2 dA (uniform in solid angle), pdf 1/S."""
    ls = _rect_light(2.0, 0.5, 1.0)
    s = ls.sample(np.zeros((N, 3)), uniforms(seed=10))
    q = s.wi * s.dist[:, None]
    assert np.allclose(q[:, 2], 1.0)
    ex, ey = np.linspace(-0.7, 1.3, 11), np.linspace(-0.45, 0.05, 6)
    hist, _, _ = np.histogram2d(q[:, 0], q[:, 1], bins=[ex, ey])
    fx, fy = np.linspace(-0.7, 1.3, 1001), np.linspace(-0.45, 0.05, 501)
    cx, cy = 0.5 * (fx[1:] + fx[:-1]), 0.5 * (fy[1:] + fy[:-1])
    gx, gy = np.meshgrid(cx, cy, indexing="ij")
    dens = 1.0 / (gx ** 2 + gy ** 2 + 1.0) ** 1.5            # cos / d^2 at height 1
    solid = dens.sum() * (fx[1] - fx[0]) * (fy[1] - fy[0])
    expected = dens.reshape(10, 100, 5, 100).sum(axis=(1, 3)) / dens.sum() * N
    _, _, p = chi2_test(hist, expected)
    assert p > ALPHA
    assert np.allclose(s.pdf, 1.0 / solid, rtol=1e-3)


def test_rectangle_light_falls_back_to_area_sampling_when_tiny():
    ls = _rect_light(0.01, 0.01, 5.0)                        # subtends ~4e-6 sr
    s = ls.sample(np.zeros((N, 3)), uniforms(seed=11))
    q = s.wi * s.dist[:, None]
    hist, _, _ = np.histogram2d(q[:, 0], q[:, 1], bins=[np.linspace(0.295, 0.305, 6), np.linspace(-0.205, -0.195, 6)])
    _, _, p = chi2_test(hist, np.full(hist.shape, N / hist.size))
    assert p > ALPHA
    cos_l = q[:, 2] / s.dist
    assert np.allclose(s.pdf, s.dist ** 2 / (1e-4 * cos_l))


def test_sobol_pairs_are_stratified_and_uniform():
    u = Sampler(3, "sobol").get2d(4, np.full(1024, 77, np.uint32), np.arange(1024, dtype=np.uint32))
    hist, _, _ = np.histogram2d(u[:, 0], u[:, 1], bins=[np.linspace(0, 1, 33)] * 2)
    assert np.all(hist == 1)                                 # a (0,2)-net: one point per 1/1024 cell
