"""Cycles' Vector Transform between world, object and camera space, and the camera's normalised
device coordinates (Texture Coordinate Window), scalar kernels.

The object's transform comes per hit as three rows of [M | t] (object to world); the camera's from
Shaders.space (the renderer's camera parameters, integrator/params.CAM_*). Cycles' camera space
looks down +z: Blender's camera frame with its z axis flipped. Points move with the translation,
vectors do not; normals go by the inverse transpose and are normalised, as in Cycles. A world shader
has no object: its object space is world space (identity rows)."""
from ..integrator import params as P
from ..jit import njit
from ..math import normalize3
from .layout import SPACE_CAMERA
from .ops import SPACE, SPACE_WINDOW, XFORM

WORLD, OBJECT, CAMERA = SPACE["WORLD"], SPACE["OBJECT"], SPACE["CAMERA"]
POINT, VECTOR, NORMAL = XFORM["POINT"], XFORM["VECTOR"], XFORM["NORMAL"]


@njit(inline="always")
def _rows(r, i):
    """M (rows) and t of three rows of [M | t] at r[i:i + 12]."""
    return ((r[i], r[i + 1], r[i + 2]), (r[i + 4], r[i + 5], r[i + 6]), (r[i + 8], r[i + 9], r[i + 10])), \
        (r[i + 3], r[i + 7], r[i + 11])


@njit(inline="always")
def _mul(m, v):
    return (m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2])


@njit(inline="always")
def _mul_transposed(m, v):
    return (m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2], m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2])


@njit
def _inverse(m):
    """The inverse of a 3 x 3 matrix (0 for a singular one)."""
    a, b, c = m[0]
    d, e, f = m[1]
    g, h, k = m[2]
    c0, c1, c2 = e * k - f * h, f * g - d * k, d * h - e * g
    det = a * c0 + b * c1 + c * c2
    if det == 0.0:
        return ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    s = 1.0 / det
    return ((c0 * s, (c * h - b * k) * s, (b * f - c * e) * s),
            (c1 * s, (a * k - c * g) * s, (c * d - a * f) * s),
            (c2 * s, (b * g - a * h) * s, (a * e - b * d) * s))


@njit
def _object_to_world(kind, v, m, t):
    if kind == NORMAL:
        return normalize3(_mul_transposed(_inverse(m), v))
    w = _mul(m, v)
    return (w[0] + t[0], w[1] + t[1], w[2] + t[2]) if kind == POINT else w


@njit
def _world_to_object(kind, v, m, t):
    if kind == NORMAL:
        return normalize3(_mul_transposed(m, v))
    if kind == POINT:
        v = (v[0] - t[0], v[1] - t[1], v[2] - t[2])
    return _mul(_inverse(m), v)


@njit
def _camera_axes(space):
    """Cycles' camera-to-world rotation (rows) and the camera's position (absolute)."""
    c = SPACE_CAMERA + P.CAM_ROT
    r = space
    rot = ((r[c], r[c + 1], -r[c + 2]), (r[c + 3], r[c + 4], -r[c + 5]), (r[c + 6], r[c + 7], -r[c + 8]))
    p = SPACE_CAMERA + P.CAM_POS
    return rot, (r[p] + r[0], r[p + 1] + r[1], r[p + 2] + r[2])


@njit
def _world_to_camera(space, kind, v):
    rot, pos = _camera_axes(space)
    if kind == POINT:
        v = (v[0] - pos[0], v[1] - pos[1], v[2] - pos[2])
    c = _mul_transposed(rot, v)
    return normalize3(c) if kind == NORMAL else c


@njit
def _camera_to_world(space, kind, v):
    rot, pos = _camera_axes(space)
    w = _mul(rot, v)
    if kind == NORMAL:
        return normalize3(w)
    return (w[0] + pos[0], w[1] + pos[1], w[2] + pos[2]) if kind == POINT else w


@njit
def world_to_ndc(space, p):
    """The camera's normalised device coordinates of world point p ((0, 0) to (1, 1) over the frame,
    z = 0), as Cycles' Window coordinates."""
    c = _world_to_camera(space, POINT, p)
    if space[SPACE_CAMERA + P.CAM_ORTHO] != 0.0:
        half = space[SPACE_CAMERA + P.CAM_ORTHO_HALF]
        sx, sy = c[0] / half, c[1] / half
    else:
        k = 1.0 / (c[2] * space[SPACE_CAMERA + P.CAM_TAN_HALF_FOV]) if c[2] != 0.0 else 0.0
        sx, sy = c[0] * k, c[1] * k
    plane, shift = SPACE_CAMERA + P.CAM_PLANE, SPACE_CAMERA + P.CAM_SHIFT
    ax, ay = space[plane], space[plane + 1]
    x = 0.5 * ((sx - 2.0 * space[shift]) / ax + 1.0) if ax != 0.0 else 0.0
    y = 0.5 * ((sy - 2.0 * space[shift + 1]) / ay + 1.0) if ay != 0.0 else 0.0
    return (x, y, 0.0)


@njit
def vector_transform(space, frm, to, kind, v, rows, first):
    """v (a POINT, VECTOR or NORMAL) from space ``frm`` to space ``to`` (SPACE_*, or SPACE_WINDOW),
    the object's [M | t] rows at rows[first:first + 12]. To the window a VECTOR is a world shader's
    direction: Cycles takes it from the camera's position for a perspective camera, as a point for
    an orthographic one."""
    if frm == to:
        return v
    m, t = _rows(rows, first)
    if frm == OBJECT:
        v = _object_to_world(kind, v, m, t)
    elif frm == CAMERA:
        v = _camera_to_world(space, kind, v)
    if to == OBJECT:
        return _world_to_object(kind, v, m, t)
    if to == CAMERA:
        return _world_to_camera(space, kind, v)
    if to == SPACE_WINDOW:
        if kind == VECTOR and space[SPACE_CAMERA + P.CAM_ORTHO] == 0.0:     # a world's direction, from the camera
            pos = _camera_axes(space)[1]
            v = (v[0] + pos[0], v[1] + pos[1], v[2] + pos[2])
        return world_to_ndc(space, v)
    return v
