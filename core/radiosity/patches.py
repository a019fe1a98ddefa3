"""Patches: every triangle cut into m x m congruent sub-triangles, each with two sides.

m = ceil(longest edge / patch size). In a triangle's barycentric (u, v) grid of
step 1/m, cell (i, j) holds a "lower" patch (i, j), (i+1, j), (i, j+1) and,
where i + j <= m - 2, an "upper" one (i+1, j), (i+1, j+1), (i, j+1). Lower
patches are numbered row by row first, then upper ones, so a ray hit (prim, u, v)
finds its patch in closed form. Side 0 faces along the geometric normal, side 1
against it; side index = 2 * patch + side.
"""
import numpy as np


def _lower_index(i, j, m):
    return j * m - j * (j - 1) // 2 + i


def _upper_index(i, j, m):
    return m * (m + 1) // 2 + j * (m - 1) - j * (j - 1) // 2 + i


class Patches:
    def __init__(self, corners, normals, patch_size):
        corners = np.asarray(corners, np.float64)
        self.m = self.subdivisions(corners, patch_size)
        per_tri = self.m * self.m
        self.offset = np.concatenate([[0], np.cumsum(per_tri)[:-1]]).astype(np.int64)
        self.count = int(per_tri.sum())
        self.triangle = np.repeat(np.arange(len(corners)), per_tri)
        self.corners = np.zeros((self.count, 3, 3))
        for m in np.unique(self.m):
            tris = np.flatnonzero(self.m == m)
            bary = self._sub_triangles(int(m))                         # (m*m, 3, 2) in (u, v)
            c = corners[tris]
            e1, e2 = c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]
            pts = (c[:, None, None, 0] + bary[None, :, :, :1] * e1[:, None, None]
                   + bary[None, :, :, 1:] * e2[:, None, None])          # (T, m*m, 3, 3)
            ids = self.offset[tris][:, None] + np.arange(m * m)[None]
            self.corners[ids.ravel()] = pts.reshape(-1, 3, 3)
        cross = np.cross(self.corners[:, 1] - self.corners[:, 0], self.corners[:, 2] - self.corners[:, 0])
        self.area = 0.5 * np.linalg.norm(cross, axis=1)
        self.triangle_normal = np.asarray(normals, np.float64)
        self.normal = self.triangle_normal[self.triangle]

    @staticmethod
    def subdivisions(corners, patch_size):
        """m per triangle: its longest edge over the patch size, rounded up."""
        corners = np.asarray(corners, np.float64)
        edges = np.stack([np.linalg.norm(corners[:, (k + 1) % 3] - corners[:, k], axis=1) for k in range(3)], 1)
        longest = edges.max(axis=1) if len(corners) else np.zeros(0)
        return np.maximum(np.ceil(longest / patch_size - 1e-9), 1).astype(np.int64)

    @property
    def sides(self):
        return 2 * self.count

    @staticmethod
    def _sub_triangles(m):
        j, i = (a.ravel() for a in np.meshgrid(np.arange(m), np.arange(m), indexing="ij"))
        out = np.zeros((m * m, 3, 2))
        lo = i + j <= m - 1
        il, jl = i[lo], j[lo]
        out[_lower_index(il, jl, m)] = np.stack([np.stack([il, jl], -1), np.stack([il + 1, jl], -1),
                                                 np.stack([il, jl + 1], -1)], 1)
        up = i + j <= m - 2
        iu, ju = i[up], j[up]
        out[_upper_index(iu, ju, m)] = np.stack([np.stack([iu + 1, ju], -1), np.stack([iu + 1, ju + 1], -1),
                                                 np.stack([iu, ju + 1], -1)], 1)
        return out / m

    def locate(self, prim, u, v):
        """Patch index of hit points (prim, u, v) (embree's barycentrics)."""
        m = self.m[prim]
        x, y = np.asarray(u, np.float64) * m, np.asarray(v, np.float64) * m
        j = np.clip(np.floor(y).astype(np.int64), 0, m - 1)
        i = np.clip(np.floor(x).astype(np.int64), 0, m - 1 - j)
        upper = ((x - i) + (y - j) > 1.0) & (i + j <= m - 2)
        local = np.where(upper, _upper_index(i, j, m), _lower_index(i, j, m))
        return self.offset[prim] + local

    def side_index(self, prim, u, v, back):
        """Side hit by a ray: ``back`` where it arrives against the geometric normal."""
        return 2 * self.locate(prim, u, v) + np.asarray(back, np.int64)
