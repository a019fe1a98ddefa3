"""Which light next-event estimation picks at a shading point p: in proportion to an estimate of the
irradiance each light can send to p, mixed with a uniform pick (DEFENSIVE of the probability), so a
light the estimate undervalues is still found. The estimate ignores occlusion. Where the point has an
orientation n (the shading normal of a surface that only reflects about it: shade_surface.pick_normal;
(0, 0, 0) for none), a lamp or sun is weighed, as in Cycles' light tree, by the cosine of its smallest
angle of incidence, cos(max(theta_i - theta_u, 0)) with theta_u the half-angle that bounds it as seen
from p, and by 0 where it lies wholly below the surface's horizon; otherwise the estimate is 0 only
where the light cannot reach p at all (behind a one-sided area lamp).
From TREE_MIN_LIGHTS lights on, the light tree (tree.py) picks among the local lights, and the tree as
a whole and each distant light (suns, the world) are picked as here, the tree's estimate being its
root's importance (its nodes weighed by the orientation likewise); without the tree (Light Tree off)
the pick is uniform there.

The same probability is recomputed where a BSDF ray finds a light (its origin is the point it left,
and n that point's orientation, which the path state keeps), so the MIS weights of the two
strategies use one density."""
import math

from ..jit import njit
from ..math import LUMINANCE, length3
from . import tree
from .horizon import incidence
from .layout import (
    AREA,
    DIR,
    EDGE_U,
    EDGE_V,
    ELLIPSE,
    LE,
    NODE_COUNT,
    POINT,
    POS,
    RADIUS,
    RECT,
    SPOT,
    SUN,
    SUN_ONE_MINUS_COS,
    TREE_MIN_LIGHTS,
    TRIANGLES,
)

DEFENSIVE = tree.DEFENSIVE
MAX_LIGHTS = TREE_MIN_LIGHTS - 1


@njit(inline="always")
def _lum(rows, k):
    return LUMINANCE[0] * rows[k, LE] + LUMINANCE[1] * rows[k, LE + 1] + LUMINANCE[2] * rows[k, LE + 2]


@njit
def irradiance_estimate(tag, rows, k, p, n):
    kind = tag[k]
    if kind == SUN:
        cone = rows[k, SUN_ONE_MINUS_COS]
        sin_u = math.sqrt(max(cone * (2.0 - cone), 0.0))
        facing = incidence(n, (rows[k, DIR], rows[k, DIR + 1], rows[k, DIR + 2]), sin_u)
        return _lum(rows, k) * (2.0 * math.pi * cone if cone > 0.0 else 1.0) * facing
    if kind != POINT and kind != SPOT and kind != RECT and kind != ELLIPSE and kind != TRIANGLES:
        return math.pi * _lum(rows, k)                        # the world, over a hemisphere
    dx, dy, dz = p[0] - rows[k, POS], p[1] - rows[k, POS + 1], p[2] - rows[k, POS + 2]
    d2 = dx * dx + dy * dy + dz * dz
    if kind == TRIANGLES:                 # one row for all emissive triangles: no bound to face
        area = rows[k, AREA]
        return _lum(rows, k) * area / max(d2, area)
    d = math.sqrt(d2)
    w = (-dx / d, -dy / d, -dz / d) if d > 0.0 else (0.0, 0.0, 0.0)
    if kind == POINT or kind == SPOT:
        r = rows[k, RADIUS]
        facing = incidence(n, w, min(r / d, 1.0)) if d > 0.0 else 1.0
        if r <= 0.0:
            return _lum(rows, k) / max(d2, 1e-12) * facing    # intensity / d^2
        return _lum(rows, k) * math.pi * r * r / max(d2, r * r) * facing
    area = rows[k, AREA]
    front = dx * rows[k, DIR] + dy * rows[k, DIR + 1] + dz * rows[k, DIR + 2]
    if not front > 0.0:
        return 0.0                                            # behind the lamp's plane: no light at all
    # Half its edges' lengths bound the distance from the centre to any point of a rectangle or ellipse.
    reach = 0.5 * (length3((rows[k, EDGE_U], rows[k, EDGE_U + 1], rows[k, EDGE_U + 2]))
                   + length3((rows[k, EDGE_V], rows[k, EDGE_V + 1], rows[k, EDGE_V + 2])))
    facing = incidence(n, w, min(reach / d, 1.0))
    return _lum(rows, k) * area * max(front / d, 0.05) / max(d2, area) * facing


@njit
def total(tag, rows, p, n):
    s = 0.0
    for k in range(tag.shape[0]):
        s += irradiance_estimate(tag, rows, k, p, n)
    return s


@njit(inline="always")
def _share(tag, rows, k, p, nrm, t, n):
    """Light k's probability given the estimates' total t (0: uniform)."""
    if not t > 0.0:
        return 1.0 / n                  # the uniform pick: no estimate needed
    return tree.defensive_share(irradiance_estimate(tag, rows, k, p, nrm), t, 1.0, n)


@njit
def _tree_total(lights, p, nrm):
    """(the tree's estimate at p, that plus every distant light's)."""
    w_tree = tree.importance(lights.tree_nodes, 0, p, nrm)
    t = w_tree
    for j in range(lights.tree_distant.shape[0]):
        t += irradiance_estimate(lights.tag, lights.rows, lights.tree_distant[j], p, nrm)
    return w_tree, t


@njit(inline="always")
def probability(lights, k, p, nrm):
    """The pick's probability of light k at p, oriented by nrm."""
    tag, rows = lights.tag, lights.rows
    n = tag.shape[0]
    if n == 1:
        return 1.0
    if lights.tree_leaf.shape[0] == 0:        # the tree does not pick (Light Tree off, or few lights)
        return _share(tag, rows, k, p, nrm, total(tag, rows, p, nrm) if n <= MAX_LIGHTS else 0.0, n)
    w_tree, t = _tree_total(lights, p, nrm)
    leaf = lights.tree_leaf[k]
    if leaf >= 0:
        in_tree = tree.probability(lights.tree_nodes, lights.tree_links, leaf, p, nrm)
        return tree.defensive_share(w_tree, t, lights.tree_nodes[0, NODE_COUNT], n) * in_tree
    return tree.defensive_share(irradiance_estimate(tag, rows, k, p, nrm), t, 1.0, n)


@njit
def _choose_beside_tree(lights, p, nrm, u):
    tag, rows, n = lights.tag, lights.rows, lights.tag.shape[0]
    w_tree, t = _tree_total(lights, p, nrm)
    pt = tree.defensive_share(w_tree, t, lights.tree_nodes[0, NODE_COUNT], n)
    if u < pt or lights.tree_distant.shape[0] == 0:
        k, pk, u = tree.choose(lights.tree_nodes, lights.tree_links, p, nrm, min(u / pt, 1.0 - 1e-16))
        return k, pt * pk, u
    cdf = pt
    m = lights.tree_distant.shape[0]
    for j in range(m):
        k = lights.tree_distant[j]
        pk = tree.defensive_share(irradiance_estimate(tag, rows, k, p, nrm), t, 1.0, n)
        if u < cdf + pk or j == m - 1:
            return k, pk, min(max((u - cdf) / pk, 0.0), 1.0 - 1e-16) if pk > 0.0 else 0.0
        cdf += pk
    return lights.tree_distant[m - 1], 1.0 / n, u


@njit(inline="always")
def choose(lights, p, nrm, u):
    """(k, its probability, u rescaled within k's interval) for u in [0, 1), at p oriented by nrm."""
    tag, rows = lights.tag, lights.rows
    n = tag.shape[0]
    if n == 1:
        return 0, 1.0, u
    if lights.tree_leaf.shape[0] > 0:
        return _choose_beside_tree(lights, p, nrm, u)
    t = total(tag, rows, p, nrm) if n <= MAX_LIGHTS else 0.0
    cdf = 0.0
    for k in range(n):
        pk = _share(tag, rows, k, p, nrm, t, n)
        if u < cdf + pk or k == n - 1:
            return k, pk, min(max((u - cdf) / pk, 0.0), 1.0 - 1e-16) if pk > 0.0 else 0.0
        cdf += pk
    return n - 1, 1.0 / n, u
