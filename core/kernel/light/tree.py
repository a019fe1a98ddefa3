"""The light tree's pick (core/device/light_tree.py builds the tree): from the root, each step goes to
a child with probability in proportion to its importance at the shading point p, mixed with the
children's shares of the lights (DEFENSIVE), so no light has probability 0 whatever the bounds say.

A node's importance at p (Conty Estevez and Kulla 2018, eq. 3): power x cos(theta') / d^2, where d is
the distance from p to the centre of the node's box (at least its half diagonal), theta the angle
between the cone's axis and the direction from the centre to p, theta_u the half angle the box
subtends at p, and theta' = max(theta - theta_o - theta_u, 0); 0 where theta' >= theta_e, which no
light of the node can send light to. Where p has an orientation n (importance.py), that is times
cos(max(theta_i - theta_u, 0)), theta_i the angle between n and the direction to the centre, and 0
where the box lies wholly below p's horizon, as in Cycles. The same
product of step probabilities, walked up from a light's leaf, is that light's probability for MIS."""
import math

from ..jit import njit
from .horizon import cos_sin_less, incidence
from .layout import (
    LINK_LEFT,
    LINK_LIGHT,
    LINK_PARENT,
    LINK_RIGHT,
    NODE_AXIS,
    NODE_COS_E,
    NODE_COS_O,
    NODE_COUNT,
    NODE_ENERGY,
    NODE_MAX,
    NODE_MIN,
    NODE_SIN_O,
)

DEFENSIVE = 0.1       # of every pick, tree or not: the share spread by light count


@njit(inline="always")
def defensive_share(w, total_w, count, n):
    """The probability of an entry of estimate w among entries of total estimate total_w, holding
    ``count`` of the n lights: in proportion to w, mixed with its share of the lights (that share
    alone where no entry has an estimate)."""
    if not total_w > 0.0:
        return count / n
    return (1.0 - DEFENSIVE) * w / total_w + DEFENSIVE * count / n


@njit
def importance(nodes, i, p, n):
    cx = 0.5 * (nodes[i, NODE_MIN] + nodes[i, NODE_MAX])
    cy = 0.5 * (nodes[i, NODE_MIN + 1] + nodes[i, NODE_MAX + 1])
    cz = 0.5 * (nodes[i, NODE_MIN + 2] + nodes[i, NODE_MAX + 2])
    hx = 0.5 * (nodes[i, NODE_MAX] - nodes[i, NODE_MIN])
    hy = 0.5 * (nodes[i, NODE_MAX + 1] - nodes[i, NODE_MIN + 1])
    hz = 0.5 * (nodes[i, NODE_MAX + 2] - nodes[i, NODE_MIN + 2])
    r2 = hx * hx + hy * hy + hz * hz
    vx, vy, vz = p[0] - cx, p[1] - cy, p[2] - cz
    d2 = vx * vx + vy * vy + vz * vz
    energy = nodes[i, NODE_ENERGY]
    if d2 <= r2:
        return energy / max(r2, 1e-30)        # p inside the bounding sphere: every direction is possible
    d = math.sqrt(d2)
    sin_u = min(math.sqrt(r2) / d, 1.0)
    facing = incidence(n, (-vx / d, -vy / d, -vz / d), sin_u)
    if not facing > 0.0:
        return 0.0
    # cos(theta'), by the angle-difference identities: theta - theta_u, then less theta_o.
    cos_u = math.sqrt(max(1.0 - sin_u * sin_u, 0.0))
    cos_t = min(max((vx * nodes[i, NODE_AXIS] + vy * nodes[i, NODE_AXIS + 1] + vz * nodes[i, NODE_AXIS + 2]) / d,
                    -1.0), 1.0)
    cos_a, sin_a = cos_sin_less(cos_t, math.sqrt(max(1.0 - cos_t * cos_t, 0.0)), cos_u, sin_u)
    cos_p, _ = cos_sin_less(cos_a, sin_a, nodes[i, NODE_COS_O], nodes[i, NODE_SIN_O])
    if cos_p <= nodes[i, NODE_COS_E]:
        return 0.0
    return energy * cos_p / d2 * facing


@njit
def left_probability(nodes, links, i, p, n):
    """The probability of stepping from node i to its left child at p, oriented by n."""
    left, right = links[i, LINK_LEFT], links[i, LINK_RIGHT]
    a, b = importance(nodes, left, p, n), importance(nodes, right, p, n)
    na = nodes[left, NODE_COUNT]
    return defensive_share(a, a + b, na, na + nodes[right, NODE_COUNT])


@njit
def choose(nodes, links, p, n, u):
    """(light row, its probability within the tree, u rescaled) for u in [0, 1)."""
    i, prob = 0, 1.0
    while links[i, LINK_LEFT] >= 0:
        pl = left_probability(nodes, links, i, p, n)
        if u < pl:
            u = u / pl
            prob *= pl
            i = links[i, LINK_LEFT]
        else:
            u = (u - pl) / (1.0 - pl)
            prob *= 1.0 - pl
            i = links[i, LINK_RIGHT]
    return links[i, LINK_LIGHT], prob, min(max(u, 0.0), 1.0 - 1e-16)


@njit
def probability(nodes, links, leaf, p, n):
    """The probability within the tree of the light at node ``leaf``."""
    prob, i = 1.0, leaf
    while links[i, LINK_PARENT] >= 0:
        parent = links[i, LINK_PARENT]
        pl = left_probability(nodes, links, parent, p, n)
        prob *= pl if links[parent, LINK_LEFT] == i else 1.0 - pl
        i = parent
    return prob


@njit(inline="always")
def _box_crossed(nodes, i, o, inv, tmin, tmax):
    """Whether the ray o + t d, t in [tmin, tmax], meets node i's box (slabs; inv = 1 / d)."""
    t0, t1 = tmin, tmax
    for a in range(3):
        near = (nodes[i, NODE_MIN + a] - o[a]) * inv[a]
        far = (nodes[i, NODE_MAX + a] - o[a]) * inv[a]
        if near > far:
            near, far = far, near
        t0, t1 = max(t0, near), min(t1, far)
        if t0 > t1:
            return False
    return True


@njit
def next_crossed(nodes, links, i, o, inv, tmin, tmax):
    """The next leaf at or after node i (pre-order) whose box the ray crosses between tmin and tmax, or -1.

    The builder lays nodes out in pre-order: a node's left child follows it, and its subtree spans
    2 x NODE_COUNT - 1 entries, so a missed box is skipped without a stack."""
    m = nodes.shape[0]
    while i < m:
        if _box_crossed(nodes, i, o, inv, tmin, tmax):
            if links[i, LINK_LEFT] < 0:
                return i
            i += 1
        else:
            i += 2 * int(nodes[i, NODE_COUNT]) - 1
    return -1
