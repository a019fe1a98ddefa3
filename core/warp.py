"""Maps from the unit square to directions and points, with their densities: batch forms.

Every function takes u of shape (N, 2) in [0, 1)^2. Each is one launch of a batch kernel over
the scalar kernels of ``kernel/sample/warp.py`` (the one implementation, which kernels call
directly) with a numpy API for host code and tests. The kernel module (and numba)
is imported at the first call, not with ovtigre.core.
"""
import math

import numpy as np

TWO_PI = 2.0 * np.pi
UNIFORM_SPHERE_PDF = 1.0 / (4.0 * math.pi)      # kernel.sample.warp's, without importing numba
_NONE = np.empty((0, 3))


def _kernels():
    from .kernel.sample import warp
    return warp


def _rows(a, width):
    """The first ``width`` columns of a, as numpy's a[:, 0] ... a[:, width - 1] read them."""
    return np.ascontiguousarray(np.asarray(a)[:, :width], dtype=np.float64)


def _warp(kind, u, width, one_minus_cos_max=_NONE[:, 0], blades=0, rotation=0.0):
    k = _kernels()
    u = _rows(u, 2)
    out = np.empty((len(u), width))
    k.warp_batch(getattr(k, kind), u, one_minus_cos_max, int(blades), float(rotation), out)
    return out


def _pdf(kind, x):
    k = _kernels()
    x = np.asarray(x, dtype=np.float64)
    out = np.empty(x.size)
    k.pdf_batch(getattr(k, kind), np.ascontiguousarray(x).reshape(-1), out)
    return out.reshape(x.shape) if x.ndim else out[0]


def orthonormal_basis(n):
    """Tangent frames (t, b) for unit normals n (Duff et al. 2017)."""
    n = _rows(n, 3)
    t, b = np.empty_like(n), np.empty_like(n)
    _kernels().frame_batch(n, _NONE, t, b, _NONE)
    return t, b


def to_world(local, n):
    n = _rows(n, 3)
    world = np.empty_like(n)
    _kernels().frame_batch(n, _rows(local, 3), _NONE, _NONE, world)
    return world


def concentric_disk(u):
    """Uniform unit disk (Shirley-Chiu), shape (N, 2)."""
    return _warp("DISK", u, 2)


def regular_polygon(u, blades, rotation=0.0):
    """Uniform point in a regular polygon inscribed in the unit circle, shape (N, 2)."""
    return _warp("POLYGON", u, 2, blades=blades, rotation=rotation)


def cosine_hemisphere(u):
    """Local direction around +z with pdf cos(theta)/pi."""
    return _warp("COSINE_HEMISPHERE", u, 3)


def cosine_hemisphere_pdf(cos_theta):
    return _pdf("COSINE_HEMISPHERE_PDF", cos_theta)


def uniform_sphere(u):
    return _warp("UNIFORM_SPHERE", u, 3)


def uniform_cone(u, cos_max):
    """Local direction within angle acos(cos_max) of +z, uniform in solid angle (cos_max a scalar
    or one per point). Computed from 1 - cos to stay accurate for tiny cones (sun of 1e-3 degrees)."""
    one_minus_cos_max = np.ascontiguousarray(np.broadcast_to(1.0 - np.asarray(cos_max, np.float64), (len(u),)))
    return _warp("UNIFORM_CONE", u, 3, one_minus_cos_max)


def uniform_cone_pdf(one_minus_cos_max):
    return _pdf("UNIFORM_CONE_PDF", one_minus_cos_max)


def uniform_triangle(u):
    """Barycentrics (b1, b2) uniform over a triangle."""
    b = _warp("UNIFORM_TRIANGLE", u, 2)
    return np.ascontiguousarray(b[:, 0]), np.ascontiguousarray(b[:, 1])
