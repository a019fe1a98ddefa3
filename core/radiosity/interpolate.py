"""Patch radiosities interpolated over each triangle (Gouraud shading of the solution).

Every grid vertex (i, j) of a triangle's patch grid takes the mean of the
patches around it, per side. Grid vertices that coincide in space on
triangles of the same plane and orientation (the two triangles of a square)
are merged, so the field is continuous across them where their grids meet
(the same subdivision along the shared edge); across a crease, between the
facets of a curved mesh, or where the subdivisions differ, it is not. A hit point gets
the barycentric blend of its patch's three vertices.
"""
import numpy as np

from .patches import _lower_index, _upper_index


def _vertex_index(i, j, m):
    """Grid vertex (i, j), i + j <= m, numbered row by row."""
    return j * (m + 1) - j * (j - 1) // 2 + i


def _grid(m):
    j, i = (a.ravel() for a in np.meshgrid(np.arange(m + 1), np.arange(m + 1), indexing="ij"))
    keep = i + j <= m
    return i[keep], j[keep]


def _neighbours(i, j, m):
    """(V, 6) local patch indices around grid vertices (i, j); -1 where there is none."""
    out = []
    for di, dj, upper in ((0, 0, False), (-1, 0, False), (0, -1, False),
                          (-1, 0, True), (0, -1, True), (-1, -1, True)):
        a, b = i + di, j + dj
        limit = m - 2 if upper else m - 1
        ok = (a >= 0) & (b >= 0) & (a + b <= limit)
        idx = _upper_index(a, b, m) if upper else _lower_index(a, b, m)
        out.append(np.where(ok, idx, -1))
    return np.stack(out, 1)


class SmoothRadiance:
    """``values`` (sides, C) interpolated; ``values_at`` reads them at ray hits."""

    def __init__(self, patches, values):
        self.patches = patches
        channels = values.shape[1]
        per_tri = (patches.m + 1) * (patches.m + 2) // 2
        self.offset = np.concatenate([[0], np.cumsum(per_tri)[:-1]]).astype(np.int64)
        n_vert = int(per_tri.sum())
        pos = np.zeros((n_vert, 3))
        value = np.zeros((n_vert, 2, channels))
        count = np.zeros(n_vert)
        for m in np.unique(patches.m):
            m = int(m)
            tris = np.flatnonzero(patches.m == m)
            i, j = _grid(m)
            ids = self.offset[tris][:, None] + _vertex_index(i, j, m)[None]       # (T, V)
            first = patches.offset[tris]
            c = patches.corners[first, 0]                                          # triangle corner 0
            e1 = (patches.corners[first, 1] - c) * m                              # patch (0, 0) spans 1/m
            e2 = (patches.corners[first, 2] - c) * m
            pos[ids] = c[:, None] + (i[None, :, None] * e1[:, None] + j[None, :, None] * e2[:, None]) / m
            nb = _neighbours(i, j, m)                                              # (V, 6)
            valid = nb >= 0
            patch = first[:, None, None] + np.where(valid, nb, 0)[None]           # (T, V, 6)
            for side in (0, 1):
                vals = values[2 * patch + side] * valid[None, :, :, None]
                value[ids, side] = vals.sum(axis=2)
            count[ids] = valid.sum(axis=1)[None]
        # Merge coincident vertices of triangles that face the same way.
        scale = max(float(np.ptp(pos, axis=0).max()) if n_vert else 0.0, 1e-30)
        normal = patches.triangle_normal[np.repeat(np.arange(len(per_tri)), per_tri)]
        key = np.concatenate([np.round(pos / (1e-7 * scale)), np.round(normal * 1e3)], axis=1).astype(np.int64)
        self.vertex = np.unique(key, axis=0, return_inverse=True)[1].ravel() if n_vert else np.zeros(0, np.int64)
        n_merged = int(self.vertex.max()) + 1 if n_vert else 0
        merged = np.zeros((n_merged, 2, channels))
        weight = np.bincount(self.vertex, weights=count, minlength=n_merged)
        for side in (0, 1):
            for ch in range(channels):
                merged[:, side, ch] = np.bincount(self.vertex, weights=value[:, side, ch], minlength=n_merged)
        self.value = merged / np.maximum(weight, 1)[:, None, None]

    def values_at(self, prim, u, v, back):
        """(N, C) interpolated values of the side a ray hits."""
        m = self.patches.m[prim]
        x, y = np.asarray(u, np.float64) * m, np.asarray(v, np.float64) * m
        j = np.clip(np.floor(y).astype(np.int64), 0, m - 1)
        i = np.clip(np.floor(x).astype(np.int64), 0, m - 1 - j)
        fx, fy = x - i, y - j
        upper = (fx + fy > 1.0) & (i + j <= m - 2)
        # Lower patch: (i, j), (i+1, j), (i, j+1); upper: (i+1, j), (i+1, j+1), (i, j+1).
        corners = np.where(upper[:, None],
                           np.stack([_vertex_index(i + 1, j, m), _vertex_index(i + 1, j + 1, m),
                                     _vertex_index(i, j + 1, m)], 1),
                           np.stack([_vertex_index(i, j, m), _vertex_index(i + 1, j, m),
                                     _vertex_index(i, j + 1, m)], 1))
        w = np.where(upper[:, None], np.stack([1 - fy, fx + fy - 1, 1 - fx], 1),
                     np.stack([1 - fx - fy, fx, fy], 1))
        w = np.clip(w, 0.0, 1.0)
        w /= np.maximum(w.sum(axis=1, keepdims=True), 1e-300)
        vid = self.vertex[self.offset[prim][:, None] + corners]
        side = np.asarray(back, np.int64)
        vals = self.value[vid, side[:, None]]                                    # (N, 3, C)
        return np.einsum("nk,nkc->nc", w, vals)
