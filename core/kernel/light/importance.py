"""Which light next-event estimation picks at a shading point p: in proportion to an estimate of the
irradiance each light can send to p, mixed with a uniform pick (DEFENSIVE of the probability), so a
light the estimate undervalues is still found. The estimate ignores occlusion and the surface's
orientation; it is 0 only where the light cannot reach p at all (behind a one-sided area lamp).
From TREE_MIN_LIGHTS lights on, the light tree (tree.py) picks among the local lights, and the tree as
a whole and each distant light (suns, the world) are picked as here, the tree's estimate being its
root's importance; without the tree (Light Tree off) the pick is uniform there.

The same probability is recomputed where a BSDF ray finds a light (its origin is the point it left),
so the MIS weights of the two strategies use one density."""
import math

from ..jit import njit
from ..math import LUMINANCE
from . import tree
from .layout import (
    AREA,
    DIR,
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
def irradiance_estimate(tag, rows, k, p):
    kind = tag[k]
    if kind == SUN:
        cone = rows[k, SUN_ONE_MINUS_COS]
        return _lum(rows, k) * (2.0 * math.pi * cone if cone > 0.0 else 1.0)
    if kind != POINT and kind != SPOT and kind != RECT and kind != ELLIPSE and kind != TRIANGLES:
        return math.pi * _lum(rows, k)                        # the world, over a hemisphere
    dx, dy, dz = p[0] - rows[k, POS], p[1] - rows[k, POS + 1], p[2] - rows[k, POS + 2]
    d2 = dx * dx + dy * dy + dz * dz
    if kind == POINT or kind == SPOT:
        r = rows[k, RADIUS]
        if r <= 0.0:
            return _lum(rows, k) / max(d2, 1e-12)             # intensity / d^2
        return _lum(rows, k) * math.pi * r * r / max(d2, r * r)
    area = rows[k, AREA]
    if kind == TRIANGLES:
        return _lum(rows, k) * area / max(d2, area)
    front = dx * rows[k, DIR] + dy * rows[k, DIR + 1] + dz * rows[k, DIR + 2]
    if not front > 0.0:
        return 0.0                                            # behind the lamp's plane: no light at all
    cos = front / math.sqrt(d2)
    return _lum(rows, k) * area * max(cos, 0.05) / max(d2, area)


@njit
def total(tag, rows, p):
    s = 0.0
    for k in range(tag.shape[0]):
        s += irradiance_estimate(tag, rows, k, p)
    return s


@njit(inline="always")
def _share(tag, rows, k, p, t, n):
    """Light k's probability given the estimates' total t (0: uniform)."""
    if not t > 0.0:
        return 1.0 / n                  # the uniform pick: no estimate needed
    return tree.defensive_share(irradiance_estimate(tag, rows, k, p), t, 1.0, n)


@njit
def _tree_total(lights, p):
    """(the tree's estimate at p, that plus every distant light's)."""
    w_tree = tree.importance(lights.tree_nodes, 0, p)
    t = w_tree
    for j in range(lights.tree_distant.shape[0]):
        t += irradiance_estimate(lights.tag, lights.rows, lights.tree_distant[j], p)
    return w_tree, t


@njit(inline="always")
def probability(lights, k, p):
    """The pick's probability of light k at p."""
    tag, rows = lights.tag, lights.rows
    n = tag.shape[0]
    if n == 1:
        return 1.0
    if lights.tree_leaf.shape[0] == 0:        # the tree does not pick (Light Tree off, or few lights)
        return _share(tag, rows, k, p, total(tag, rows, p) if n <= MAX_LIGHTS else 0.0, n)
    w_tree, t = _tree_total(lights, p)
    leaf = lights.tree_leaf[k]
    if leaf >= 0:
        in_tree = tree.probability(lights.tree_nodes, lights.tree_links, leaf, p)
        return tree.defensive_share(w_tree, t, lights.tree_nodes[0, NODE_COUNT], n) * in_tree
    return tree.defensive_share(irradiance_estimate(tag, rows, k, p), t, 1.0, n)


@njit
def _choose_beside_tree(lights, p, u):
    tag, rows, n = lights.tag, lights.rows, lights.tag.shape[0]
    w_tree, t = _tree_total(lights, p)
    pt = tree.defensive_share(w_tree, t, lights.tree_nodes[0, NODE_COUNT], n)
    if u < pt or lights.tree_distant.shape[0] == 0:
        k, pk, u = tree.choose(lights.tree_nodes, lights.tree_links, p, min(u / pt, 1.0 - 1e-16))
        return k, pt * pk, u
    cdf = pt
    m = lights.tree_distant.shape[0]
    for j in range(m):
        k = lights.tree_distant[j]
        pk = tree.defensive_share(irradiance_estimate(tag, rows, k, p), t, 1.0, n)
        if u < cdf + pk or j == m - 1:
            return k, pk, min(max((u - cdf) / pk, 0.0), 1.0 - 1e-16) if pk > 0.0 else 0.0
        cdf += pk
    return lights.tree_distant[m - 1], 1.0 / n, u


@njit(inline="always")
def choose(lights, p, u):
    """(k, its probability, u rescaled within k's interval) for u in [0, 1)."""
    tag, rows = lights.tag, lights.rows
    n = tag.shape[0]
    if n == 1:
        return 0, 1.0, u
    if lights.tree_leaf.shape[0] > 0:
        return _choose_beside_tree(lights, p, u)
    t = total(tag, rows, p) if n <= MAX_LIGHTS else 0.0
    cdf = 0.0
    for k in range(n):
        pk = _share(tag, rows, k, p, t, n)
        if u < cdf + pk or k == n - 1:
            return k, pk, min(max((u - cdf) / pk, 0.0), 1.0 - 1e-16) if pk > 0.0 else 0.0
        cdf += pk
    return n - 1, 1.0 / n, u
