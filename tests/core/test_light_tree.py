"""The light tree (core/device/light_tree.py, kernel/light/tree.py): its cones hold their children's,
its boxes their lights, its picks follow the probabilities MIS reads (chi^2), every light keeps a
probability above 0, and a render with many lights is the same image with the tree as without it,
with less noise."""
import math

import numpy as np
import pytest
from light_picks import light_picks
from stats_util import chi2_test

from ovtigre.core import AreaLight, Camera, Material, PointLight, RenderSettings, Scene, SunLight, render
from ovtigre.core.device import light_tree
from ovtigre.core.kernel import jit
from ovtigre.core.kernel.light import importance, layout, pick, tree
from ovtigre.core.lights import LightSet
from ovtigre.core.materials import MaterialTable

N = 200_000
ZERO = (0.0, 0.0, 0.0)            # a point without orientation (importance.py)


def _rect(center, size=0.1, power=5.0):
    m = np.eye(4)                                   # Blender's area lamp emits along its -z: down

    m[:3, 3] = center
    return AreaLight(m, size, size, (power, power, power))


def _many_lamps(rng, n=200):
    """Points and small rectangles over the unit box, of powers spread over two decades, a sun."""
    lamps = []
    for i in range(n):
        c = tuple(rng.uniform(-2, 2, 3) * (1, 1, 0.25) + (0, 0, 1.5))
        power = float(10 ** rng.uniform(0, 2))
        lamps.append(PointLight(c, (power,) * 3, radius=0.02) if i % 2 else _rect(c, power=power))
    lamps.append(SunLight((0.3, -0.2, -1.0), (1, 1, 1), math.radians(5.0)))
    return lamps


def _floor_scene(lamps, world=(0.05, 0.05, 0.05)):
    v = np.array([[-3, -3, 0], [3, -3, 0], [3, 3, 0], [-3, 3, 0.0]])
    return Scene(v, np.array([[0, 1, 2], [0, 2, 3]]), materials=[Material("Floor", diffuse=(0.7, 0.7, 0.7))],
                 lights=list(lamps), world=world)


def _light_set(scene, tree=True):
    return LightSet(scene, np.zeros(3), MaterialTable(scene.materials), tree=tree)


def _random_cone(rng):
    axis = rng.normal(size=3)
    return axis / np.linalg.norm(axis), float(rng.uniform(0, math.pi)), float(rng.uniform(0, math.pi / 2))


def _angle(a, b):
    return math.acos(min(max(float(a @ b), -1.0), 1.0))


def test_a_cone_union_holds_both_cones():
    rng = np.random.default_rng(4)
    for _ in range(500):
        a, b = _random_cone(rng), _random_cone(rng)
        if rng.random() < 0.3:
            b = (b[0], float(rng.uniform(0, 0.2)), b[2])          # narrow cones, where the rotation matters
            a = (a[0], float(rng.uniform(0, 0.2)), a[2])
        axis, theta_o, theta_e = light_tree.cone_union(a, b)
        assert abs(np.linalg.norm(axis) - 1) < 1e-12 and theta_e == max(a[2], b[2])
        for c in (a, b):                       # each cone's axis and edge lie within the union
            assert _angle(axis, c[0]) + c[1] <= theta_o + 1e-7 or theta_o == math.pi


def test_the_tree_bounds_its_lights_and_counts_them():
    ls = _light_set(_floor_scene(_many_lamps(np.random.default_rng(1))))
    t, rows = ls.tree, ls.table.rows
    local = np.flatnonzero(~np.isin(ls.table.tag, (layout.SUN, layout.WORLD)))
    assert len(t.nodes) == 2 * len(local) - 1 and set(t.links[t.links[:, 0] < 0, 3]) == set(local)
    distant = np.flatnonzero(np.isin(ls.table.tag, (layout.SUN, layout.WORLD)))
    assert (t.leaf[local] >= 0).all() and set(t.distant) == set(distant)
    assert t.nodes[0, layout.NODE_COUNT] == len(local)
    lo, hi = t.nodes[:, layout.NODE_MIN:layout.NODE_MIN + 3], t.nodes[:, layout.NODE_MAX:layout.NODE_MAX + 3]
    for i, (left, right, _, light) in enumerate(t.links):
        if left >= 0:
            for c in (left, right):
                assert (lo[i] <= lo[c]).all() and (hi[c] <= hi[i]).all() and t.links[c, 2] == i
            assert t.nodes[i, layout.NODE_COUNT] == t.nodes[left, layout.NODE_COUNT] + t.nodes[right, layout.NODE_COUNT]
        else:
            centre = rows[light, layout.POS:layout.POS + 3]
            assert (lo[i] - 1e-12 <= centre).all() and (centre <= hi[i] + 1e-12).all()


def _node_importance_by_angles(node, p, n):
    """A node's importance written with the angles themselves (tree.py's docstring), for reference."""
    lo, hi = node[layout.NODE_MIN:layout.NODE_MIN + 3], node[layout.NODE_MAX:layout.NODE_MAX + 3]
    v = p - 0.5 * (lo + hi)
    d, r = np.linalg.norm(v), 0.5 * np.linalg.norm(hi - lo)
    theta = math.acos(np.clip(v @ node[layout.NODE_AXIS:layout.NODE_AXIS + 3] / d, -1, 1))
    theta_u = math.asin(min(r / d, 1.0))
    theta_p = max(theta - node[layout.NODE_THETA_O] - theta_u, 0.0)
    facing = 1.0
    if n is not None:
        theta_i = max(math.acos(np.clip(-v @ n / d, -1, 1)) - theta_u, 0.0)
        facing = math.cos(theta_i) if theta_i < math.pi / 2 else 0.0
    if theta_p >= node[layout.NODE_THETA_E] or facing == 0.0:
        return 0.0, theta_p - node[layout.NODE_THETA_E]
    return node[layout.NODE_ENERGY] * math.cos(theta_p) / d ** 2 * facing, theta_p - node[layout.NODE_THETA_E]


def test_node_importance_is_its_angle_form():
    """tree.importance, with the angle-difference identities and the builder's cosines, is the formula
    in angles (Conty Estevez and Kulla's eq. 3, times the receiver's incidence term) at random points
    outside each node's bounding sphere, with and without an orientation. The lamps are the bench's
    mix and rectangles tilted up to 70 degrees, so that nodes hold cones of every width."""
    rng = np.random.default_rng(6)
    tilted = []
    for _ in range(100):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(0, math.radians(70))
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        m = np.eye(4)
        m[:3, :3] = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k      # Rodrigues
        m[:3, 3] = rng.uniform(-2, 2, 3) * (1, 1, 0.25) + (0, 0, 1.5)
        tilted.append(AreaLight(m, 0.1, 0.1, (5.0, 5.0, 5.0)))
    ls = _light_set(_floor_scene(_many_lamps(np.random.default_rng(5), 60) + tilted))
    nodes = ls.tree.nodes
    partial = (nodes[:, layout.NODE_THETA_O] > 0.1) & (nodes[:, layout.NODE_THETA_O] < 2.5)
    assert partial.sum() > 20
    checked = zeros = 0
    for _ in range(3000):
        i = int(rng.integers(len(nodes)))
        p = rng.uniform(-3, 3, 3) * (1, 1, 0.6) + (0, 0, 1.5)
        n = rng.normal(size=3)
        n = None if rng.random() < 0.3 else n / np.linalg.norm(n)
        lo, hi = nodes[i, layout.NODE_MIN:layout.NODE_MIN + 3], nodes[i, layout.NODE_MAX:layout.NODE_MAX + 3]
        if np.linalg.norm(p - 0.5 * (lo + hi)) <= 0.5 * np.linalg.norm(hi - lo) * (1 + 1e-9):
            continue
        want, margin = _node_importance_by_angles(nodes[i], p, n)
        if abs(margin) < 1e-7:
            continue                       # on the edge of the emission cone: either side is right
        got = tree.importance(nodes, i, tuple(p), ZERO if n is None else tuple(n))
        assert got == pytest.approx(want, rel=1e-9, abs=1e-12 * nodes[i, layout.NODE_ENERGY]), (i, p, n)
        checked += 1
        zeros += want == 0.0
    assert checked > 2000 and 0 < zeros < checked


@pytest.mark.parametrize("where, normal", [((0.0, 0.0, 0.0), ZERO), ((1.2, -0.7, 1.5), ZERO), ((-1.5, 1.8, 0.4), ZERO),
                                           ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), ((-1.5, 1.8, 0.4), (0.6, -0.8, 0.0))])
def test_tree_picks_follow_the_probabilities_mis_reads(where, normal):
    """chi^2 of 200,000 picks against importance.probability, walked up from each light's leaf: they sum
    to 1 and none is 0 (the defensive share); likewise at a point oriented by a normal."""
    ls = _light_set(_floor_scene(_many_lamps(np.random.default_rng(2))))
    assert len(ls.tree.nodes) > 0
    n = ls.count
    prob = np.array([importance.probability(ls.kernel, k, where, normal) for k in range(n)])
    assert prob.sum() == pytest.approx(1.0, abs=1e-12)
    assert prob.min() > 0.0
    counts = np.bincount(light_picks(ls.kernel, where, normal, np.random.default_rng(9).random(N)), minlength=n)
    _, _, pval = chi2_test(counts, prob * N)
    assert pval > 1e-4
    # The pick favours what matters: the light of the largest irradiance estimate at the point is well
    # above a uniform pick.
    estimate = [importance.irradiance_estimate(ls.table.tag, ls.table.rows, k, where, normal) for k in range(n)]
    assert prob[int(np.argmax(estimate))] > 3.0 / n


def test_a_many_light_render_is_the_same_image_with_the_tree_and_less_noisy():
    """Block means of the floor under 200 lamps agree, tree against uniform pick, within 4 sigma; the
    tree's variance of the image mean is lower at equal samples."""
    from ovtigre.core.metrics import block_ztest
    cam = np.eye(4)
    cam[:3, 3] = (0.0, 0.0, 6.0)
    scene = _floor_scene(_many_lamps(np.random.default_rng(3)))
    scene.camera = Camera(cam, projection="ORTHO", ortho_scale=5.5)
    films = {}
    for use_tree in (True, False):
        s = RenderSettings(samples=64, seed=5 if use_tree else 6, sampler="random", use_light_tree=use_tree,
                           max_bounces=1)
        films[use_tree] = render(scene, s, 32, 32)
    test = block_ztest(films[True].mean(), films[True].variance_of_mean(), films[False].mean(),
                       films[False].variance_of_mean())
    assert test.passed(0.97, 0.02), str(test)
    assert films[True].variance_of_mean().sum() < 0.5 * films[False].variance_of_mean().sum()


@jit.njit(cache=False, allocates=True)
def _crossed(lights, o, d, tmax):
    """(linear, through the tree) counts of lamps each ray meets with nonzero emission."""
    out = np.zeros((o.shape[0], 2), np.int64)
    for r in range(o.shape[0]):
        oi, di = (o[r, 0], o[r, 1], o[r, 2]), (d[r, 0], d[r, 1], d[r, 2])
        for j in range(lights.hit_rows.shape[0]):
            if pick.hit(lights, lights.hit_rows[j], oi, (0.0, 0.0, 0.0), di, 0.0, tmax[r])[1] > 0.0:
                out[r, 0] += 1
        inv = (1.0 / di[0], 1.0 / di[1], 1.0 / di[2])
        i = tree.next_crossed(lights.tree_nodes, lights.tree_links, 0, oi, inv, 0.0, tmax[r])
        while i >= 0:
            k = lights.tree_links[i, 3]
            if pick.hit(lights, k, oi, (0.0, 0.0, 0.0), di, 0.0, tmax[r])[1] > 0.0:
                out[r, 1] += 1
            i = tree.next_crossed(lights.tree_nodes, lights.tree_links, i + 1, oi, inv, 0.0, tmax[r])
    return out


def test_the_tree_finds_every_lamp_a_ray_crosses():
    """Rays through the lamp cloud, from inside and outside it: the tree's box walk finds exactly the
    lamps the linear loop over every lamp finds."""
    rng = np.random.default_rng(6)
    ls = _light_set(_floor_scene([_rect(tuple(rng.uniform(-2, 2, 3) * (1, 1, 0.25) + (0, 0, 1.5)), size=0.4)
                                  if i % 2 else PointLight(tuple(rng.uniform(-2, 2, 3) * (1, 1, 0.25) + (0, 0, 1.5)),
                                                           (1, 1, 1), radius=0.15) for i in range(300)]))
    n = 20_000
    o = rng.uniform(-3, 3, (n, 3)) * (1, 1, 0.5) + (0, 0, 1.5)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    tmax = np.where(rng.random(n) < 0.5, np.inf, rng.uniform(0.1, 4, n))
    counts = _crossed(ls.kernel, o, d, tmax)
    assert counts[:, 0].sum() > n // 10 and np.array_equal(counts[:, 0], counts[:, 1])
