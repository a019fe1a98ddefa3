"""Maps from the unit square to directions and points, with their densities.

Every function takes u of shape (N, 2) in [0, 1)^2 and is vectorised.
"""
import numpy as np

TWO_PI = 2.0 * np.pi


def orthonormal_basis(n):
    """Tangent frames (t, b) for unit normals n (Duff et al. 2017)."""
    sign = np.where(n[:, 2] >= 0.0, 1.0, -1.0)
    a = -1.0 / (sign + n[:, 2])
    b = n[:, 0] * n[:, 1] * a
    t = np.stack([1.0 + sign * n[:, 0] ** 2 * a, sign * b, -sign * n[:, 0]], axis=-1)
    bt = np.stack([b, sign + n[:, 1] ** 2 * a, -n[:, 1]], axis=-1)
    return t, bt


def to_world(local, n):
    t, b = orthonormal_basis(n)
    return local[:, :1] * t + local[:, 1:2] * b + local[:, 2:3] * n


def concentric_disk(u):
    """Uniform unit disk (Shirley-Chiu), shape (N, 2)."""
    a = 2.0 * u - 1.0
    x, y = a[:, 0], a[:, 1]
    use_x = np.abs(x) > np.abs(y)
    r = np.where(use_x, x, y)
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = np.where(use_x, (np.pi / 4) * (y / x), np.pi / 2 - (np.pi / 4) * (x / y))
    phi = np.where((x == 0) & (y == 0), 0.0, phi)
    return np.stack([r * np.cos(phi), r * np.sin(phi)], axis=-1)


def regular_polygon(u, blades, rotation=0.0):
    """Uniform point in a regular polygon inscribed in the unit circle."""
    k = np.minimum((u[:, 0] * blades).astype(np.int64), blades - 1)
    s = u[:, 0] * blades - k
    t = u[:, 1]
    # Uniform in triangle (centre, corner k, corner k+1).
    su = np.sqrt(s)
    b1, b2 = su * (1.0 - t), su * t
    a0 = rotation + TWO_PI * k / blades
    a1 = rotation + TWO_PI * (k + 1) / blades
    return (b1[:, None] * np.stack([np.cos(a0), np.sin(a0)], -1)
            + b2[:, None] * np.stack([np.cos(a1), np.sin(a1)], -1))


def cosine_hemisphere(u):
    """Local direction around +z with pdf cos(theta)/pi."""
    d = concentric_disk(u)
    z = np.sqrt(np.maximum(0.0, 1.0 - (d ** 2).sum(-1)))
    return np.concatenate([d, z[:, None]], axis=-1)


def cosine_hemisphere_pdf(cos_theta):
    return np.maximum(cos_theta, 0.0) / np.pi


def uniform_sphere(u):
    z = 1.0 - 2.0 * u[:, 0]
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = TWO_PI * u[:, 1]
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)


UNIFORM_SPHERE_PDF = 1.0 / (4.0 * np.pi)


def uniform_cone(u, cos_max):
    """Local direction within angle acos(cos_max) of +z, uniform in solid angle.

    Written with 1 - cos to stay accurate for tiny cones (sun of 1e-3 degrees).
    """
    one_minus_cos_max = np.asarray(1.0 - cos_max, dtype=np.float64)
    one_minus_cos = u[:, 0] * one_minus_cos_max
    cos_t = 1.0 - one_minus_cos
    sin_t = np.sqrt(np.maximum(0.0, one_minus_cos * (2.0 - one_minus_cos)))
    phi = TWO_PI * u[:, 1]
    return np.stack([sin_t * np.cos(phi), sin_t * np.sin(phi), cos_t], axis=-1)


def uniform_cone_pdf(one_minus_cos_max):
    return 1.0 / (TWO_PI * one_minus_cos_max)


def uniform_triangle(u):
    """Barycentrics (b1, b2) uniform over a triangle."""
    su = np.sqrt(u[:, 0])
    return su * (1.0 - u[:, 1]), su * u[:, 1]
