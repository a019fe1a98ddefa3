"""Vector math for kernels: 3-vectors are tuples (x, y, z) of float64, passed and returned by value.

Tuples keep a kernel's vectors in registers: no allocation per shading point. Arrays of vectors
(flat tables, batches) are (N, 3) float64 arrays; ``load3``/``store3`` move one row in and out.
"""
import math

import numpy as np

from .jit import njit

PI = math.pi
TWO_PI = 2.0 * math.pi
INV_PI = 1.0 / math.pi
LUMINANCE = (0.2126, 0.7152, 0.0722)       # Rec. 709 / linear sRGB luminance weights


@njit(inline="always")
def add3(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(inline="always")
def sub3(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(inline="always")
def mul3(a, b):
    """Component-wise product (colours, throughputs)."""
    return (a[0] * b[0], a[1] * b[1], a[2] * b[2])


@njit(inline="always")
def scale3(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


@njit(inline="always")
def madd3(a, b, s):
    """a + s b."""
    return (a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2])


@njit(inline="always")
def neg3(a):
    return (-a[0], -a[1], -a[2])


@njit(inline="always")
def dot3(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(inline="always")
def cross3(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(inline="always")
def length3(a):
    return math.sqrt(dot3(a, a))


@njit(inline="always")
def normalize3(a):
    """a / |a|, and the zero vector for a zero vector (no NaN)."""
    n = length3(a)
    return scale3(a, 1.0 / n) if n > 0.0 else (0.0, 0.0, 0.0)




@njit(inline="always")
def max3(a):
    return max(a[0], max(a[1], a[2]))


@njit(inline="always")
def round_f32(a):
    """a rounded to float32 precision, kept as float64 values (points stored as the scene stores them)."""
    f, d = np.float32, np.float64
    return (d(f(a[0])), d(f(a[1])), d(f(a[2])))


@njit(inline="always")
def luminance(c):
    return LUMINANCE[0] * c[0] + LUMINANCE[1] * c[1] + LUMINANCE[2] * c[2]


@njit(inline="always")
def orthonormal_basis(n):
    """Tangents (t, b) completing unit n to a right-handed frame (Duff et al. 2017), branch-free."""
    sign = 1.0 if n[2] >= 0.0 else -1.0
    a = -1.0 / (sign + n[2])
    b = n[0] * n[1] * a
    return (1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]), (b, sign + n[1] * n[1] * a, -n[1])



@njit(inline="always")
def to_local(v, t, b, n):
    return (dot3(v, t), dot3(v, b), dot3(v, n))


@njit(inline="always")
def to_world(v, t, b, n):
    return (v[0] * t[0] + v[1] * b[0] + v[2] * n[0],
            v[0] * t[1] + v[1] * b[1] + v[2] * n[1],
            v[0] * t[2] + v[1] * b[2] + v[2] * n[2])


@njit(inline="always")
def load3(array, i):
    return (array[i, 0], array[i, 1], array[i, 2])


@njit(inline="always")
def store3(array, i, v):
    array[i, 0] = v[0]
    array[i, 1] = v[1]
    array[i, 2] = v[2]


@njit
def zero_rows(array):
    """Set every row of an (N, 3) array to the zero vector."""
    for i in range(array.shape[0]):
        store3(array, i, (0.0, 0.0, 0.0))


@njit(inline="always")
def map_to_sphere(x, y, z):
    """Cycles' sphere map of direction (x, y, z): u the azimuth from +Y turning to -X, v from the -Z pole."""
    r2 = x * x + y * y + z * z
    if not r2 > 0.0:
        return 0.0, 0.0
    u = 0.0 if x == 0.0 and y == 0.0 else 0.5 - math.atan2(x, y) / (2.0 * math.pi)
    return u, 1.0 - math.acos(min(max(z / math.sqrt(r2), -1.0), 1.0)) / math.pi
