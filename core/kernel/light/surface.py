"""Where a lamp's node graph is evaluated: the normal and the UV of lamp k at a point q on it, reached
along d (from the viewer to the lamp), as Cycles sets them for a lamp's shader:

* rectangles and ellipses: the emitting normal, UV the point's place on the lamp's X and Y extent
  (0..1 over the rectangle the lamp fills);
* points and spots: the sphere's outward normal for a point light without soft falloff, else -d;
  a point's UV is the sphere map of that normal in the lamp's own axes, a spot's the projection of
  -d through its cone, (0..1)^2 over the square that holds the cone's circle;
* suns: -d, UV the direction's place on the sun's disc, (0..1)^2 over the square round it.
"""
import math

from ..jit import njit
from ..math import dot3, map_to_sphere, neg3, normalize3, sub3, to_local
from .layout import (
    DIR,
    EDGE_U,
    EDGE_V,
    ELLIPSE,
    LOCAL,
    POS,
    RADIUS,
    RECT,
    SOFT,
    SPOT,
    SPOT_COS_HALF,
    SUN,
    SUN_ONE_MINUS_COS,
)
from .row import col3


@njit(inline="always")
def _local(rows, k, v):
    """Direction v in lamp k's own axes."""
    return to_local(v, col3(rows, k, LOCAL), col3(rows, k, LOCAL + 3), col3(rows, k, LOCAL + 6))


@njit
def normal_uv(tag, rows, k, q, d):
    """(normal, (u, v)) of lamp k at q seen along d."""
    kind = tag[k]
    if kind == RECT or kind == ELLIPSE:
        rel = sub3(q, col3(rows, k, POS))
        eu, ev = col3(rows, k, EDGE_U), col3(rows, k, EDGE_V)
        u = min(max(dot3(rel, eu) / max(dot3(eu, eu), 1e-300), -0.5), 0.5)
        v = min(max(dot3(rel, ev) / max(dot3(ev, ev), 1e-300), -0.5), 0.5)
        return col3(rows, k, DIR), (u + 0.5, v + 0.5)
    back = neg3(d)
    if kind == SUN:
        # The disc's half angle h from 1 - cos h = 2 sin^2(h / 2); the square round the disc spans
        # 1 / sin(h / 2) in units of the distance from its centre towards the sun.
        omc = rows[k, SUN_ONE_MINUS_COS]
        travel = neg3(col3(rows, k, DIR))
        gap = math.sqrt(dot3(sub3(d, travel), sub3(d, travel)))
        fac = 0.5 / math.sqrt(0.5 * omc) / gap if omc > 0.0 and gap > 0.0 else 0.0
        local = _local(rows, k, d)
        return back, (local[0] * fac + 0.5, local[1] * fac + 0.5)
    sphere = rows[k, RADIUS] > 0.0 and rows[k, SOFT] == 0.0
    n = normalize3(sub3(q, col3(rows, k, POS))) if sphere else back
    if kind == SPOT:
        x, y, z = normalize3(_local(rows, k, back))
        z = -z                              # along the cone: a lamp shines down its -Z
        cos_half = rows[k, SPOT_COS_HALF]
        half_cot = 0.5 * cos_half / max(math.sqrt(max(1.0 - cos_half * cos_half, 0.0)), 1e-300)
        f = half_cot / z if z != 0.0 else 0.0
        return n, (x * f + 0.5, y * f + 0.5)
    x, y, z = _local(rows, k, n)
    return n, map_to_sphere(x, y, z)
