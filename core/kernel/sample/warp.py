"""Maps from the unit square (u0, u1) to points and directions, with their densities; scalar kernels.

Directions are local to a frame whose +z is the axis (a normal, a cone's axis); ``math.to_world``
takes them to world space.
"""
import math

from ..jit import njit
from ..math import PI, TWO_PI, orthonormal_basis, to_world

UNIFORM_SPHERE_PDF = 1.0 / (4.0 * math.pi)


@njit(inline="always")
def concentric_disk(u0, u1):
    """Uniform point (x, y) on the unit disk (Shirley-Chiu), continuous in u."""
    a, b = 2.0 * u0 - 1.0, 2.0 * u1 - 1.0
    if a == 0.0 and b == 0.0:
        return 0.0, 0.0
    if abs(a) > abs(b):
        r, phi = a, (PI / 4.0) * (b / a)
    else:
        r, phi = b, PI / 2.0 - (PI / 4.0) * (a / b)
    return r * math.cos(phi), r * math.sin(phi)


@njit(inline="always")
def regular_polygon(u0, u1, blades, rotation):
    """Uniform point in a regular polygon of ``blades`` corners inscribed in the unit circle."""
    k = min(int(u0 * blades), blades - 1)
    s = u0 * blades - k
    su = math.sqrt(s)
    b1, b2 = su * (1.0 - u1), su * u1          # uniform in the triangle (centre, corner k, corner k+1)
    a0 = rotation + TWO_PI * k / blades
    a1 = rotation + TWO_PI * (k + 1) / blades
    return b1 * math.cos(a0) + b2 * math.cos(a1), b1 * math.sin(a0) + b2 * math.sin(a1)


@njit(inline="always")
def cosine_hemisphere(u0, u1):
    """Direction around +z with density cos(theta) / pi."""
    x, y = concentric_disk(u0, u1)
    return (x, y, math.sqrt(max(0.0, 1.0 - (x * x + y * y))))


@njit(inline="always")
def cosine_hemisphere_pdf(cos_theta):
    return max(cos_theta, 0.0) / PI


@njit(inline="always")
def uniform_sphere(u0, u1):
    z = 1.0 - 2.0 * u0
    r = math.sqrt(max(0.0, 1.0 - z * z))
    phi = TWO_PI * u1
    return (r * math.cos(phi), r * math.sin(phi), z)


@njit(inline="always")
def uniform_cone(u0, u1, one_minus_cos_max):
    """Direction within acos(1 - one_minus_cos_max) of +z, uniform in solid angle. Takes 1 - cos so that
    tiny cones (a sun of 1e-3 degrees) keep their precision."""
    one_minus_cos = u0 * one_minus_cos_max
    sin_t = math.sqrt(max(0.0, one_minus_cos * (2.0 - one_minus_cos)))
    phi = TWO_PI * u1
    return (sin_t * math.cos(phi), sin_t * math.sin(phi), 1.0 - one_minus_cos)


@njit(inline="always")
def uniform_cone_pdf(one_minus_cos_max):
    return 1.0 / (TWO_PI * one_minus_cos_max)


@njit(inline="always")
def uniform_triangle(u0, u1):
    """Barycentrics (b1, b2) of the second and third corner, uniform over a triangle."""
    su = math.sqrt(u0)
    return su * (1.0 - u1), su * u1


# -- batch forms for host code (core/warp.py): one launch per call, numpy's float semantics --

DISK, POLYGON, COSINE_HEMISPHERE, UNIFORM_SPHERE, UNIFORM_CONE, UNIFORM_TRIANGLE = range(6)
COSINE_HEMISPHERE_PDF, UNIFORM_CONE_PDF = range(2)


@njit(error_model="numpy")
def warp_batch(kind, u, one_minus_cos_max, blades, rotation, out):
    """out[i] = warp ``kind`` of u[i]: (x, y) for DISK and POLYGON, (b1, b2) for UNIFORM_TRIANGLE,
    a direction (x, y, z) otherwise. ``one_minus_cos_max`` is per point (UNIFORM_CONE only)."""
    for i in range(len(u)):
        u0, u1 = u[i, 0], u[i, 1]
        if kind == DISK:
            out[i, 0], out[i, 1] = concentric_disk(u0, u1)
        elif kind == POLYGON:
            out[i, 0], out[i, 1] = regular_polygon(u0, u1, blades, rotation)
        elif kind == UNIFORM_TRIANGLE:
            out[i, 0], out[i, 1] = uniform_triangle(u0, u1)
        else:
            if kind == COSINE_HEMISPHERE:
                w = cosine_hemisphere(u0, u1)
            elif kind == UNIFORM_SPHERE:
                w = uniform_sphere(u0, u1)
            else:
                w = uniform_cone(u0, u1, one_minus_cos_max[i])
            out[i, 0], out[i, 1], out[i, 2] = w


@njit(error_model="numpy")
def pdf_batch(kind, x, out):
    """out[i] = cosine_hemisphere_pdf(x[i]) or uniform_cone_pdf(x[i]) (x = 1 - cos_max)."""
    for i in range(len(x)):
        out[i] = cosine_hemisphere_pdf(x[i]) if kind == COSINE_HEMISPHERE_PDF else uniform_cone_pdf(x[i])


@njit(error_model="numpy")
def frame_batch(n, local, t_out, b_out, world_out):
    """Frames (t, b) around unit normals n[i] into t_out, b_out (when they have rows), and
    local[i] taken to world space into world_out (when it has rows)."""
    for i in range(len(n)):
        ni = (n[i, 0], n[i, 1], n[i, 2])
        t, b = orthonormal_basis(ni)
        if len(t_out):
            t_out[i, 0], t_out[i, 1], t_out[i, 2] = t
            b_out[i, 0], b_out[i, 1], b_out[i, 2] = b
        if len(world_out):
            v = (local[i, 0], local[i, 1], local[i, 2])
            world_out[i, 0], world_out[i, 1], world_out[i, 2] = to_world(v, t, b, ni)
