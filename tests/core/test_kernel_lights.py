"""The light kernels: scalar calls from compiled code agree with the batch path bit for bit; the
densities of emission found by BSDF rays equal those of next-event sampling for the same direction
(what MIS needs); chi^2 of the samplers the light tests in test_samplers.py leave out."""
import numpy as np
import pytest
from light_picks import light_picks
from stats_util import chi2_test

from ovtigre.core import AreaLight, Material, PointLight, Scene, SunLight
from ovtigre.core.kernel import jit
from ovtigre.core.kernel.light import importance, layout, pick
from ovtigre.core.lights import LightSet
from ovtigre.core.materials import MaterialTable

N = 200_000
ALPHA = 1e-3


def _rect(center, size_x, size_y, mirror=False):
    m = np.diag([1.0, -1.0 if mirror else 1.0, 1.0, 1.0])
    m[:3, 3] = center
    return AreaLight(m, size_x, size_y, (3.0, 2.0, 1.0))


def _ellipse(center, size_x, size_y, mirror=False):
    light = _rect(center, size_x, size_y, mirror)
    light.shape = "ELLIPSE"
    return light


ZERO = (0.0, 0.0, 0.0)            # a point without orientation (importance.py)

ALL_LAMPS = [
    PointLight((0.5, 0.2, 1.0), (5, 4, 3)),                                     # delta point
    PointLight((0.1, 0.2, 1.2), (5, 4, 3), radius=0.2),                         # sphere
    PointLight((0.4, -0.2, 1.2), (5, 4, 3), radius=0.3, spot_direction=(0, 0.3, -1),
               spot_half_angle=0.6, spot_blend=0.3),                            # spherical spot
    PointLight((-0.4, 0.2, 0.8), (5, 4, 3), radius=0.25, soft_falloff=True),   # soft: a facing disk
    PointLight((-0.4, -0.6, 0.8), (5, 4, 3), radius=0.25, soft_falloff=True,
               spot_direction=(0.2, 0, -1), spot_half_angle=0.8),
    PointLight((0.9, 0.9, 0.9), (5, 4, 3), spot_direction=(0, 0, -1), spot_half_angle=0.9),
    SunLight((0.3, -0.2, -1.0), (1, 2, 3), np.radians(5.0)),
    SunLight((0.3, 0.2, -1.0), (1, 2, 3), 0.0),
    _rect((0.3, -0.2, 1.5), 0.5, 1.0),                                          # by solid angle
    _rect((-1.0, 0.5, 1.0), 0.05, 0.05, mirror=True),                           # small: by area from afar
    _ellipse((-0.2, 0.6, 1.4), 0.8, 0.4),
    _ellipse((0.6, -0.7, 0.9), 0.3, 0.3, mirror=True),                          # a mirrored disk
]


def _emissive_scene(lamps=(), world=(0.0, 0.0, 0.0)):
    """Two emissive triangles of different area and emission (one seen edge-on from nowhere)."""
    v = np.array([[0, 0, 2.0], [1, 0, 2], [0, 1, 2], [2, 2, 2.5], [2.5, 2, 2.5], [2, 2.5, 2.2]])
    return Scene(v, np.array([[0, 1, 2], [3, 4, 5]]), material_ids=np.array([0, 1]),
                 materials=[Material("A", emission=(1, 2, 3)), Material("B", emission=(6, 1, 1))],
                 lights=list(lamps), world=world)


def _light_set(scene, shift=(0.05, -0.1, 0.2)):
    return LightSet(scene, np.array(shift), MaterialTable(scene.materials))


def _points(rng, n):
    p = rng.uniform(-1, 1, (n, 3))
    p[: n // 20] = (0.1, 0.2, 1.0) + rng.uniform(-0.1, 0.1, (n // 20, 3))   # some inside the sphere
    return p


@jit.njit(cache=False, allocates=True)
def _scalar_samples(lights, p, nrm, u):
    n = p.shape[0]
    wi, point, normal, Le = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    dist, pdf, delta = np.zeros(n), np.zeros(n), np.zeros(n, np.bool_)
    for i in range(n):
        w, d, q, ng, e, f, is_delta, _, _ = pick.sample(lights, (p[i, 0], p[i, 1], p[i, 2]),
                                                        (nrm[i, 0], nrm[i, 1], nrm[i, 2]), u[i, 0], u[i, 1])
        for c in range(3):
            wi[i, c], point[i, c], normal[i, c], Le[i, c] = w[c], q[c], ng[c], e[c]
        dist[i], pdf[i], delta[i] = d, f, is_delta
    return wi, dist, point, normal, Le, pdf, delta


@jit.njit(cache=False, allocates=True)
def _scalar_hits(lights, k, o, nrm, d, tmax):
    n = o.shape[0]
    Le, pdf = np.zeros((n, 3)), np.zeros(n)
    for i in range(n):
        e, pdf[i], _ = pick.hit(lights, k, (o[i, 0], o[i, 1], o[i, 2]), (nrm[i, 0], nrm[i, 1], nrm[i, 2]),
                                (d[i, 0], d[i, 1], d[i, 2]), 0.0, tmax[i])
        Le[i, 0], Le[i, 1], Le[i, 2] = e
    return Le, pdf


@jit.njit(cache=False, allocates=True)
def _scalar_escaped(lights, k, o, nrm, d):
    n = d.shape[0]
    Le, pdf = np.zeros((n, 3)), np.zeros(n)
    for i in range(n):
        e, pdf[i] = pick.escaped(lights, k, (o[i, 0], o[i, 1], o[i, 2]), (nrm[i, 0], nrm[i, 1], nrm[i, 2]),
                                 (d[i, 0], d[i, 1], d[i, 2]))
        Le[i, 0], Le[i, 1], Le[i, 2] = e
    return Le, pdf


def test_scalar_kernels_in_a_compiled_loop_match_the_batch_path():
    ls = _light_set(_emissive_scene(ALL_LAMPS, world=(0.1, 0.2, 0.3)))
    rng = np.random.default_rng(1)
    n = 20_000
    p, u = _points(rng, n), rng.random((n, 2))
    # Oriented points (half of them; the rest have no orientation) weigh the lights by their facing.
    nrm = rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    nrm[::2] = 0.0
    s = ls.sample(p, u, nrm)
    assert not np.array_equal(s.pdf, ls.sample(p, u).pdf)
    t = ls.table
    scalar = _scalar_samples(ls.kernel, p, nrm, u)
    for name, value in zip(("wi", "dist", "point", "normal", "radiance", "pdf", "delta"), scalar, strict=True):
        np.testing.assert_array_equal(getattr(s, name), value, err_msg=name)
    chosen = [importance.choose(ls.kernel, (x[0], x[1], x[2]), (0.0, 0.0, 0.0), v)[0]
              for x, v in zip(p[:4000], u[:4000, 0], strict=True)]
    assert set(t.tag[chosen]) == set(range(7))                       # every tag

    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    tmax = np.where(rng.random(n) < 0.5, np.inf, rng.uniform(0, 3, n))
    met = []
    for (Le, pdf), k in zip(ls.analytic_hits(p, d, tmax, nrm), ls.hit_rows, strict=True):
        Le_s, pdf_s = _scalar_hits(ls.kernel, k, p, nrm, d, tmax)
        np.testing.assert_array_equal(Le, Le_s)
        np.testing.assert_array_equal(pdf, pdf_s)
        met.append((pdf > 0).sum())
    assert len(met) == 8 and np.count_nonzero(met) >= 7, met      # the tiny rectangle may be missed
    for (Le, pdf), k in zip(ls.escaped(p, d, nrm)[1:], ls.escape_rows, strict=True):
        Le_s, pdf_s = _scalar_escaped(ls.kernel, k, p, nrm, d)
        np.testing.assert_array_equal(Le, Le_s)
        np.testing.assert_array_equal(pdf, pdf_s)
        assert (pdf > 0).any()


def _single(lamp):
    return _light_set(Scene(lights=[lamp]), shift=(0, 0, 0))


def _sheared_rect():
    """A rectangle lamp under a shearing transform: a parallelogram (sampled by area)."""
    m = np.eye(4)
    m[:3, 1] = (0.6, 1.0, 0.0)
    m[:3, 3] = (0.2, 0.1, 1.3)
    return AreaLight(m, 0.6, 0.5, (3.0, 2.0, 1.0))


@pytest.mark.parametrize("lamp", [ALL_LAMPS[i] for i in (1, 2, 3, 4, 8, 9, 10, 11)] + [_sheared_rect()],
                         ids=["sphere", "sphere-spot", "disk", "disk-spot", "rect", "rect-small", "ellipse",
                              "disk-lamp-mirrored", "rect-sheared"])
def test_bsdf_ray_density_of_an_analytic_light_is_its_sample_density(lamp):
    """A ray along a sampled direction meets the light at the sampled distance with the sample's pdf."""
    ls = _single(lamp)
    rng = np.random.default_rng(2)
    n = 20_000
    p = rng.uniform(-1, 1, (n, 3)) * (1, 1, 0.3)
    s = ls.sample(p, rng.random((n, 2)))
    ok = s.pdf > 0
    assert ok.mean() > 0.3
    (Le, pdf), = ls.analytic_hits(p[ok], s.wi[ok], s.dist[ok] * (1 + 1e-9))
    np.testing.assert_allclose(pdf, s.pdf[ok], rtol=1e-6)
    np.testing.assert_allclose(Le, s.radiance[ok], rtol=1e-9)
    (_, pdf_short), = ls.analytic_hits(p[ok], s.wi[ok], s.dist[ok] * (1 - 1e-6))
    assert np.all(pdf_short == 0)                        # occluded just before the light: not met


def test_escaping_ray_density_of_sun_and_world_is_their_sample_density():
    ls = _light_set(Scene(lights=[ALL_LAMPS[6]], world=(0.1, 0.2, 0.3)))
    rng = np.random.default_rng(3)
    origin = np.zeros((N, 3))
    s = ls.sample(origin, rng.random((N, 2)))
    world_term, sun_term = ls.escaped(origin, s.wi)
    p_world = importance.probability(ls.kernel, ls.world_row, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    from_sun = s.pdf > 1.0                               # the sun's cone pdf is far above the world's
    np.testing.assert_allclose(sun_term[1][from_sun], s.pdf[from_sun], rtol=1e-12)
    np.testing.assert_allclose(world_term[1], p_world / (4 * np.pi))
    np.testing.assert_allclose(world_term[0][~from_sun], s.radiance[~from_sun])
    inside = sun_term[1] > 0
    p_sun = 1 - p_world                                  # the pick's probabilities, drawn as stated
    assert abs(from_sun.mean() - p_sun) <= 4 * np.sqrt(p_sun * (1 - p_sun) / N) and np.all(inside[from_sun])


def test_bsdf_ray_density_of_an_emissive_triangle_is_its_sample_density():
    scene = _emissive_scene()
    ls = _light_set(scene, shift=(0, 0, 0))
    rng = np.random.default_rng(4)
    n = 20_000
    p = rng.uniform(-1, 1, (n, 3))
    s = ls.sample(p, rng.random((n, 2)))
    prim = (s.point[:, 0] > 1.5).astype(np.int64)        # triangle B lies at x >= 2
    pdf = ls.triangle_pdf(prim, p, s.dist, s.wi, scene.geometric_normals[prim])
    ok = s.pdf > 0
    np.testing.assert_allclose(pdf[ok], s.pdf[ok], rtol=1e-9)


def test_emissive_triangles_are_picked_by_power_and_sampled_uniformly():
    scene = _emissive_scene()
    ls = _light_set(scene, shift=(0, 0, 0))
    rng = np.random.default_rng(5)
    s = ls.sample(np.zeros((N, 3)), rng.random((N, 2)))
    power = scene.areas * (np.array([[1, 2, 3], [6, 1, 1]]) @ [0.2126, 0.7152, 0.0722])
    prob = power / power.sum()
    which = (s.point[:, 0] > 1.5).astype(int)
    # Inside each triangle: barycentrics in a 5 x 5 grid, cells on the diagonal half inside.
    k = 5
    observed, expected = [], []
    for t in (0, 1):
        c = scene.corners[t]
        e1, e2, q = c[1] - c[0], c[2] - c[0], s.point[which == t] - c[0]
        b = np.linalg.lstsq(np.stack([e1, e2], 1), q.T, rcond=None)[0].T
        hist, _, _ = np.histogram2d(b[:, 0], b[:, 1], bins=[np.linspace(0, 1, k + 1)] * 2)
        i, j = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
        area = np.where(i + j < k - 1, 1.0, np.where(i + j == k - 1, 0.5, 0.0)) / k ** 2
        observed.append(hist[area > 0])
        expected.append(area[area > 0] / 0.5 * prob[t] * N)
        assert hist[area == 0].sum() == 0
    _, _, p = chi2_test(np.concatenate(observed), np.concatenate(expected))
    assert p > ALPHA


def test_soft_point_light_samples_a_disk_facing_the_point_uniformly():
    c, r = np.array([0.2, -0.1, 2.0]), 0.3
    ls = _single(PointLight(tuple(c), (1, 1, 1), radius=r, soft_falloff=True))
    p = np.array([0.5, 0.4, 0.0])
    s = ls.sample(np.tile(p, (N, 1)), np.random.default_rng(6).random((N, 2)))
    n = (p - c) / np.linalg.norm(p - c)
    q = s.point - c
    assert np.allclose(q @ n, 0, atol=1e-12) and np.all(np.linalg.norm(q, axis=1) <= r * (1 + 1e-12))
    np.testing.assert_allclose(s.normal, np.tile(n, (N, 1)))
    # Uniform in area: radius^2 and angle in equal bins.
    a = np.cross(n, [1.0, 0, 0])
    a /= np.linalg.norm(a)
    phi = np.arctan2(q @ np.cross(n, a), q @ a) % (2 * np.pi)
    rho2 = (q * q).sum(1) / (r * r)
    hist, _, _ = np.histogram2d(rho2, phi, bins=[np.linspace(0, 1, 9), np.linspace(0, 2 * np.pi, 9)])
    _, _, pv = chi2_test(hist, np.full(hist.shape, N / hist.size))
    assert pv > ALPHA
    cos_l = -(s.wi @ n)
    np.testing.assert_allclose(s.pdf, s.dist ** 2 / (np.pi * r * r * cos_l), rtol=1e-9)


@pytest.mark.parametrize("size_x,size_y", [(0.8, 0.4), (0.5, 0.5)])
def test_ellipse_lamp_is_sampled_uniformly_in_area_on_its_front_only(size_x, size_y):
    """Points uniform over the ellipse (radius^2 and angle of the unit-disk coordinates in equal
    bins), the area density in solid angle, radiance P / (pi A) with A = pi/4 size_x size_y, and no
    sample from behind the one-sided lamp."""
    c = np.array([0.1, -0.2, 1.5])
    lamp = _ellipse(tuple(c), size_x, size_y)
    ls = _single(lamp)
    p = np.array([0.3, 0.2, 0.0])
    s = ls.sample(np.tile(p, (N, 1)), np.random.default_rng(7).random((N, 2)))
    q = s.point - c
    assert np.allclose(q[:, 2], 0.0, atol=1e-12)
    x, y = 2 * q[:, 0] / size_x, 2 * q[:, 1] / size_y
    rho2, phi = x * x + y * y, np.arctan2(y, x) % (2 * np.pi)
    assert rho2.max() <= 1 + 1e-12
    hist, _, _ = np.histogram2d(rho2, phi, bins=[np.linspace(0, 1, 9), np.linspace(0, 2 * np.pi, 9)])
    _, _, pv = chi2_test(hist, np.full(hist.shape, N / hist.size))
    assert pv > ALPHA
    area = np.pi / 4 * size_x * size_y
    cos_l = s.wi[:, 2]                            # the lamp emits along -z, towards p below it
    np.testing.assert_allclose(s.pdf, s.dist ** 2 / (area * cos_l), rtol=1e-9)
    np.testing.assert_allclose(s.radiance, np.tile(np.array(lamp.power) / (np.pi * area), (N, 1)), rtol=1e-12)
    behind = ls.sample(np.tile(c + (0, 0, 0.5), (100, 1)), np.random.default_rng(8).random((100, 2)))
    assert np.all(behind.pdf == 0)


def test_point_inside_a_sphere_light_sees_its_inner_surface_uniformly():
    c, r = np.array([0.0, 0.0, 1.0]), 0.5
    ls = _single(PointLight(tuple(c), (1, 1, 1), radius=r))
    p = c + np.array([0.1, -0.2, 0.15])
    s = ls.sample(np.tile(p, (N, 1)), np.random.default_rng(7).random((N, 2)))
    np.testing.assert_allclose(np.linalg.norm(s.point - c, axis=1), r, rtol=1e-12)
    np.testing.assert_allclose(s.pdf, 1 / (4 * np.pi))
    z = s.wi[:, 2]
    phi = np.arctan2(s.wi[:, 1], s.wi[:, 0]) % (2 * np.pi)
    hist, _, _ = np.histogram2d(z, phi, bins=[np.linspace(-1, 1, 9), np.linspace(0, 2 * np.pi, 9)])
    _, _, pv = chi2_test(hist, np.full(hist.shape, N / hist.size))
    assert pv > ALPHA


@pytest.mark.parametrize("blend", [0.0, 0.5])
def test_spot_cone_is_a_smoothstep_of_the_angle(blend):
    half, power = 0.5, np.array([4.0, 2.0, 1.0])
    ls = _single(PointLight((0, 0, 0), tuple(power), spot_direction=(0, 0, -2), spot_half_angle=half,
                            spot_blend=blend))
    theta = np.linspace(0, 1.0, 501)
    p = np.stack([np.sin(theta), np.zeros_like(theta), -np.cos(theta)], 1) * 2.0
    s = ls.sample(p, np.zeros((len(p), 2)))
    cos_half = np.cos(half)
    if blend > 0:
        t = np.clip((np.cos(theta) - cos_half) / (blend * (1 - cos_half)), 0, 1)
    else:
        t = (np.cos(theta) > cos_half).astype(float)
    expected = power / (4 * np.pi) / 4.0 * (t * t * (3 - 2 * t))[:, None]
    np.testing.assert_allclose(s.radiance, expected, rtol=1e-12, atol=1e-15)
    assert np.all(s.delta) and np.all(s.pdf == 1.0)


def test_degenerate_inputs_give_no_light_rather_than_an_error_or_nan():
    """A shading point at a point light's centre, a rectangle scaled to zero, a point on the line of
    a rectangle's edge (where the spherical rectangle's b0 is 0)."""
    s = _single(PointLight((0.0, 0.0, 1.0), (1, 1, 1))).sample(np.array([[0.0, 0.0, 1.0]]), np.full((1, 2), 0.5))
    assert s.pdf[0] == 0 and np.all(s.radiance == 0)
    flat = np.eye(4)
    flat[1, 1] = 0.0
    assert _single(AreaLight(flat, 1.0, 1.0, (1, 1, 1))).count == 0
    ls = _single(_rect((0.0, 0.0, 1.0), 1.0, 1.0))
    p = np.array([[0.7, -0.5, 0.0], [-0.5, 0.3, 0.0]])          # y or x on an edge's line
    u = np.array([[0.0, 0.0], [0.5, 0.5]])
    s = ls.sample(p, u)
    assert np.all(np.isfinite(s.point)) and np.all(s.pdf > 0) and np.all(np.isfinite(s.pdf))
    np.testing.assert_allclose(s.point[:, 2], 1.0)


@pytest.mark.parametrize("where, normal", [((0.0, 0.0, 0.0), ZERO), ((0.2, -0.4, 0.9), ZERO), ((1.5, 1.0, -0.5), ZERO),
                                           ((0.2, -0.4, 0.9), (0.0, 0.0, 1.0)), ((1.5, 1.0, -0.5), (-0.6, 0.0, 0.8)),
                                           ((0.0, 0.0, 0.0), (0.0, 0.0, -1.0))])
def test_light_pick_frequencies_match_its_probabilities(where, normal):
    """chi^2 of the picks against importance.probability, which sums to 1 and leaves every light at
    least DEFENSIVE / n; a lamp's plane hides it from the points behind it (only the floor remains),
    and an oriented point's horizon the lamps below it."""
    ls = _light_set(_emissive_scene(ALL_LAMPS, world=(0.1, 0.2, 0.3)))
    t = ls.table
    prob = np.array([importance.probability(ls.kernel, k, where, normal) for k in range(t.count)])
    assert prob.sum() == pytest.approx(1.0, abs=1e-12)
    assert prob.min() >= importance.DEFENSIVE / t.count - 1e-15
    u = np.random.default_rng(9).random(N)
    counts = np.bincount(light_picks(ls.kernel, where, normal, u), minlength=t.count)
    _, _, pval = chi2_test(counts, prob * N)
    assert pval > 1e-4, (counts, prob * N)
    # The rescaled number is uniform within the picked interval: (u - cdf_k) / p_k of the picks.
    k, pk, rescaled = importance.choose(ls.kernel, where, normal, 0.5)
    cdf = np.concatenate([[0.0], np.cumsum(prob)])
    assert cdf[k] <= 0.5 < cdf[k + 1] and rescaled == pytest.approx((0.5 - cdf[k]) / pk)


def test_an_oriented_point_leaves_the_lights_below_its_horizon_the_defensive_share():
    """Above a floor (normal +z) a sun from above and a sphere lamp under the floor: the lamp, wholly
    below the horizon, keeps only its defensive share, as the sun does for a ceiling (normal -z); a point
    without orientation weighs both by their irradiance estimates alone. A lamp that straddles the
    horizon keeps an estimate: cos(theta_i - theta_u) of its bounding cone."""
    sun = SunLight((0.0, 0.0, -1.0), (2.0, 2.0, 2.0), np.radians(5.0))
    below = PointLight((0.0, 0.0, -2.0), (50, 50, 50), radius=0.1)
    ls = _light_set(Scene(lights=[sun, below]), shift=(0, 0, 0))
    tag, rows = ls.table.tag, ls.table.rows
    k_sun, k_lamp = (int(np.flatnonzero(tag == layout.SUN)[0]), int(np.flatnonzero(tag == layout.POINT)[0]))
    p = (0.0, 0.0, 0.0)
    floor, ceiling = (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)
    alone = importance.DEFENSIVE / 2
    assert importance.probability(ls.kernel, k_lamp, p, floor) == pytest.approx(alone, abs=1e-15)
    assert importance.probability(ls.kernel, k_sun, p, ceiling) == pytest.approx(alone, abs=1e-15)
    free = [importance.irradiance_estimate(tag, rows, k, p, ZERO) for k in (k_sun, k_lamp)]
    assert min(free) > 0.0
    assert importance.probability(ls.kernel, k_sun, p, ZERO) == pytest.approx(
        (1 - importance.DEFENSIVE) * free[0] / sum(free) + alone, rel=1e-12)
    # A sphere of radius 0.5 at distance 3, its centre 1 degree below the horizon: theta_u = asin(1/6).
    side = PointLight((3.0 * np.cos(np.radians(1.0)), 0.0, -3.0 * np.sin(np.radians(1.0))), (50, 50, 50), radius=0.5)
    ls = _light_set(Scene(lights=[side]), shift=(0, 0, 0))
    e_free = importance.irradiance_estimate(ls.table.tag, ls.table.rows, 0, p, ZERO)
    e_floor = importance.irradiance_estimate(ls.table.tag, ls.table.rows, 0, p, floor)
    assert e_floor == pytest.approx(e_free * np.cos(np.radians(91.0) - np.arcsin(0.5 / 3.0)), rel=1e-9)
