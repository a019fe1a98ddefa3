"""Triangle checks for scene validation (core/scene.py), one pass per triangle instead of numpy's
dozen passes over (F, 3, 3) temporaries: 1M triangles in tens of milliseconds.

``check_triangles`` classifies each triangle (TRI_* codes, the first problem found, in the order the
scene reports them) and writes its corners, the cross product of its edges and its length (twice
the area). ``unit_corner_normals`` normalises per-corner shading normals of the kept triangles,
replacing unusable ones by the face normal.
"""
import math

import numpy as np

from .jit import njit

TRI_OK, TRI_BAD_INDEX, TRI_NONFINITE, TRI_DEGENERATE = 0, 1, 2, 3
DEGENERATE_RATIO = 1e-12       # |e1 x e2| below this times the longer edge's squared length: no area


@njit(nogil=True)
def check_triangles(verts, tris, status, corners, cross, area2):
    n_v = verts.shape[0]
    for i in range(tris.shape[0]):
        ok_index = True
        for k in range(3):
            j = tris[i, k]
            if j < 0 or j >= n_v:
                ok_index = False
        if not ok_index:
            status[i] = TRI_BAD_INDEX
            for k in range(3):
                for c in range(3):
                    corners[i, k, c] = verts[0, c] if n_v else 0.0
            cross[i, 0] = cross[i, 1] = cross[i, 2] = 0.0
            area2[i] = 0.0
            continue
        finite = True
        for k in range(3):
            for c in range(3):
                x = verts[tris[i, k], c]
                corners[i, k, c] = x
                finite = finite and math.isfinite(x)
        e1x, e1y, e1z = (corners[i, 1, 0] - corners[i, 0, 0], corners[i, 1, 1] - corners[i, 0, 1],
                         corners[i, 1, 2] - corners[i, 0, 2])
        e2x, e2y, e2z = (corners[i, 2, 0] - corners[i, 0, 0], corners[i, 2, 1] - corners[i, 0, 1],
                         corners[i, 2, 2] - corners[i, 0, 2])
        cx, cy, cz = e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x
        cross[i, 0], cross[i, 1], cross[i, 2] = cx, cy, cz
        a2 = math.sqrt(cx * cx + cy * cy + cz * cz)
        area2[i] = a2
        scale2 = max(e1x * e1x + e1y * e1y + e1z * e1z, e2x * e2x + e2y * e2y + e2z * e2z)
        if not finite:
            status[i] = TRI_NONFINITE
        elif not (math.isfinite(a2) and a2 > DEGENERATE_RATIO * scale2 and a2 > 0.0):
            status[i] = TRI_DEGENERATE
        else:
            status[i] = TRI_OK


@njit(nogil=True)
def unit_corner_normals(normals, keep, ng, out):
    """out[j] = the normalised corner normals of the j-th kept triangle (ng[j] where a normal's length
    is not finite or below 1e-12); returns the number of replaced normals."""
    bad = 0
    j = 0
    for i in range(normals.shape[0]):
        if not keep[i]:
            continue
        for k in range(3):
            x, y, z = normals[i, k, 0], normals[i, k, 1], normals[i, k, 2]
            length = math.sqrt(x * x + y * y + z * z)
            if math.isfinite(length) and length > 1e-12:
                out[j, k, 0], out[j, k, 1], out[j, k, 2] = x / length, y / length, z / length
            else:
                bad += 1
                out[j, k, 0], out[j, k, 1], out[j, k, 2] = ng[j, 0], ng[j, 1], ng[j, 2]
        j += 1
    return bad


def empty(n):
    return (np.empty(n, np.int8), np.empty((n, 3, 3)), np.empty((n, 3)), np.empty(n))
