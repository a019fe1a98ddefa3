"""A texture node's own Texture Mapping (Blender's sidebar, Cycles' TextureMapping): the 3 x 4
matrix [M | t] its Vector goes through before the texture reads it, from the mapping's type,
translation, rotation (XYZ Euler), scale and axis projection, as Cycles composes them."""
import numpy as np

AXES = {"NONE": -1, "X": 0, "Y": 1, "Z": 2}


def _euler_xyz(r):
    """Blender's XYZ Euler: rotate about x, then y, then z."""
    (cx, cy, cz), (sx, sy, sz) = np.cos(r), np.sin(r)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def is_identity(kind, translation, rotation, scale, axes):
    return (not np.any(translation) and not np.any(rotation) and np.all(np.asarray(scale) == 1.0)
            and tuple(axes) == ("X", "Y", "Z"))


def matrix(kind, translation, rotation, scale, axes):
    """[M | t] (3, 4) for ``kind`` POINT (T R S), TEXTURE (its inverse), VECTOR (R S) or NORMAL (the
    inverse transpose of R S), applied after the axis projection ``axes`` (each output axis the input
    axis it takes, or NONE for 0)."""
    s = np.array(scale, np.float64)
    if kind in ("TEXTURE", "NORMAL"):            # keep the matrix invertible, as Cycles does
        s = np.where(np.abs(s) < 1e-5, np.where(s < 0.0, -1e-5, 1e-5), s)     # Cycles' signf(-0) is +1
    rs = _euler_xyz(np.asarray(rotation, np.float64)) @ np.diag(s)
    m = np.eye(4)
    if kind == "POINT" or kind == "TEXTURE":
        m[:3, :3], m[:3, 3] = rs, translation
        if kind == "TEXTURE":
            m = np.linalg.inv(m)
    elif kind == "VECTOR":
        m[:3, :3] = rs
    else:
        m[:3, :3] = np.linalg.inv(rs).T
    projection = np.zeros((4, 4))
    projection[3, 3] = 1.0
    for row, axis in enumerate(axes):
        if AXES[axis] >= 0:
            projection[row, AXES[axis]] = 1.0
    return (m @ projection)[:3]
