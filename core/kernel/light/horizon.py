"""How much of a light an oriented receiver can see: the incidence factor of Cycles' light tree, and
the angle arithmetic it and the tree's node importance share."""
import math

from ..jit import njit


@njit(inline="always")
def cos_sin_less(cos_a, sin_a, cos_b, sin_b):
    """cos and sin of max(a - b, 0) for angles a and b in [0, pi], by the angle-difference identities."""
    if cos_a >= cos_b:
        return 1.0, 0.0
    return cos_a * cos_b + sin_a * sin_b, max(sin_a * cos_b - cos_a * sin_b, 0.0)


@njit(inline="always")
def incidence(n, w, sin_u):
    """cos(max(theta_i - theta_u, 0)), theta_i the angle between the unit normal n and the unit direction
    w to a light's centre, theta_u the half-angle (sin_u its sine, theta_u <= 90 degrees) of a cone about w
    that holds the light; 0 where the cone lies wholly below n's horizon, 1 where n is (0, 0, 0)."""
    if n[0] == 0.0 and n[1] == 0.0 and n[2] == 0.0:
        return 1.0
    cos_i = min(max(n[0] * w[0] + n[1] * w[1] + n[2] * w[2], -1.0), 1.0)
    cos_p, _ = cos_sin_less(cos_i, math.sqrt(1.0 - cos_i * cos_i), math.sqrt(max(1.0 - sin_u * sin_u, 0.0)), sin_u)
    return max(cos_p, 0.0)
