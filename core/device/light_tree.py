"""The light tree over the table's local lights (points, spots, rectangles, ellipses, the emissive
triangles' row), for next-event estimation with many lights: Conty Estevez and Kulla 2018, the
importance-based tree Cycles uses. Each node bounds its lights' positions (a box), the directions
they emit in (a cone: axis, theta_o, plus theta_e for how far each emits beyond its normal) and
their total power; kernel/light/tree.py descends it by each child's importance at the shading point.

Built top-down: a node's lights are split at the median of their centres along the longest axis of
the centres' box, down to one light per leaf. Distant lights (suns, the world) have no position; they
are picked beside the tree (kernel/light/importance.py).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..kernel.light import layout as L
from ..vecmath import LUMINANCE

_FULL = (np.array([0.0, 0.0, 1.0]), math.pi, 0.5 * math.pi)     # a point: every direction


@dataclass
class LightTree:
    nodes: np.ndarray         # (M, NODE_WIDTH) float64
    links: np.ndarray         # (M, 4) int64: left, right, parent, light
    leaf: np.ndarray          # (L,) int64: each row's leaf node, -1 for lights outside the tree
    distant: np.ndarray       # (D,) int64: the rows picked beside the tree (suns, world)

    @classmethod
    def empty(cls, count=0):
        return cls(np.zeros((0, L.NODE_WIDTH)), np.zeros((0, 4), np.int64), np.full(count, -1, np.int64),
                   np.zeros(0, np.int64))


def _bounds_and_cone(tag, row, tris):
    """(box min, box max, (axis, theta_o, theta_e), power) of one local light."""
    c = row[L.POS:L.POS + 3]
    lum = float(LUMINANCE @ row[L.LE:L.LE + 3])
    if tag in (L.POINT, L.SPOT):
        r = row[L.RADIUS]
        power = lum * (math.pi * r * r if r > 0 else 1.0)      # the irradiance estimate's numerator
        cone = _FULL
        if tag == L.SPOT:
            cone = (row[L.DIR:L.DIR + 3].copy(), math.acos(min(max(row[L.SPOT_COS_HALF], -1.0), 1.0)), 0.5 * math.pi)
        return c - r, c + r, cone, power
    if tag in (L.RECT, L.ELLIPSE):
        u, v = 0.5 * row[L.EDGE_U:L.EDGE_U + 3], 0.5 * row[L.EDGE_V:L.EDGE_V + 3]
        corners = np.array([c + su * u + sv * v for su in (-1, 1) for sv in (-1, 1)])
        return corners.min(0), corners.max(0), (row[L.DIR:L.DIR + 3].copy(), 0.0, 0.5 * math.pi), lum * row[L.AREA]
    corners = tris[:, L.CORNER0:L.CORNER2 + 3].reshape(-1, 3)       # the emissive triangles: two-sided
    return corners.min(0), corners.max(0), _FULL, lum * row[L.AREA]


def _angle(a, b):
    return math.acos(min(max(float(a @ b), -1.0), 1.0))


def cone_union(a, b):
    """The smallest cone (axis, theta_o, theta_e) holding cones a and b (Conty and Kulla, Listing 1)."""
    if b[1] > a[1]:
        a, b = b, a
    theta_e = max(a[2], b[2])
    theta_d = _angle(a[0], b[0])
    if min(theta_d + b[1], math.pi) <= a[1]:
        return a[0], a[1], theta_e
    theta_o = 0.5 * (a[1] + theta_d + b[1])
    ortho = b[0] - a[0] * math.cos(theta_d)
    if theta_o >= math.pi or np.linalg.norm(ortho) < 1e-12:
        return a[0], math.pi, theta_e
    theta_r = theta_o - a[1]                 # rotate a's axis towards b's by theta_r
    axis = a[0] * math.cos(theta_r) + ortho / np.linalg.norm(ortho) * math.sin(theta_r)
    return axis / np.linalg.norm(axis), theta_o, theta_e


def build(table):
    """The tree over ``table``'s local lights (a core.device.light_table.LightTable)."""
    tag, rows = table.tag, table.rows
    local = [k for k in range(len(tag)) if tag[k] not in (L.SUN, L.WORLD)]
    distant = np.array([k for k in range(len(tag)) if tag[k] in (L.SUN, L.WORLD)], np.int64)
    if not local:
        tree = LightTree.empty(len(tag))
        tree.distant = distant
        return tree
    info = {k: _bounds_and_cone(tag[k], rows[k], table.tris) for k in local}
    nodes, links = [], []
    leaf = np.full(len(tag), -1, np.int64)

    def node(lights, parent):
        i = len(nodes)
        nodes.append(np.zeros(L.NODE_WIDTH))
        links.append([-1, -1, parent, -1])
        if len(lights) == 1:
            k = lights[0]
            lo, hi, cone, power = info[k]
            links[i][3] = k
            leaf[k] = i
        else:
            centres = np.array([0.5 * (info[k][0] + info[k][1]) for k in lights])
            axis = int(np.argmax(np.ptp(centres, axis=0)))
            order = [lights[j] for j in np.argsort(centres[:, axis], kind="stable")]
            half = len(order) // 2
            left, right = node(order[:half], i), node(order[half:], i)
            links[i][0], links[i][1] = left, right
            a, b = nodes[left], nodes[right]
            lo, hi = np.minimum(a[L.NODE_MIN:L.NODE_MIN + 3], b[L.NODE_MIN:L.NODE_MIN + 3]), \
                np.maximum(a[L.NODE_MAX:L.NODE_MAX + 3], b[L.NODE_MAX:L.NODE_MAX + 3])
            cone = cone_union(*((n[L.NODE_AXIS:L.NODE_AXIS + 3], n[L.NODE_THETA_O], n[L.NODE_THETA_E]) for n in (a, b)))
            power = a[L.NODE_ENERGY] + b[L.NODE_ENERGY]
        n = nodes[i]
        n[L.NODE_MIN:L.NODE_MIN + 3], n[L.NODE_MAX:L.NODE_MAX + 3] = lo, hi
        n[L.NODE_AXIS:L.NODE_AXIS + 3], n[L.NODE_THETA_O], n[L.NODE_THETA_E] = cone
        n[L.NODE_ENERGY] = power
        n[L.NODE_COUNT] = len(lights)
        return i

    node(local, -1)
    nodes = np.array(nodes)
    nodes[:, L.NODE_COS_O] = np.cos(nodes[:, L.NODE_THETA_O])
    nodes[:, L.NODE_SIN_O] = np.sin(nodes[:, L.NODE_THETA_O])
    nodes[:, L.NODE_COS_E] = np.cos(nodes[:, L.NODE_THETA_E])
    return LightTree(nodes, np.array(links, np.int64), leaf, distant)
