"""The Translucent BSDF: Lambertian transmission, f = rho / pi for light from the other side of the
surface, cosine-sampled there; scalar kernels on the cosine to the normal (nl < 0 below it)."""
from ..jit import njit
from ..math import INV_PI, scale3
from ..sample.warp import cosine_hemisphere


@njit(inline="always")
def translucent_eval(weight, nl):
    """(f_r |cos theta_i|, pdf)."""
    if not nl < 0.0:
        return (0.0, 0.0, 0.0), 0.0
    pdf = -nl * INV_PI
    return scale3(weight, pdf), pdf


@njit(inline="always")
def translucent_sample(weight, u0, u1):
    """(wi, f cos / pdf, pdf, delta), wi below the surface; pdf 0 on the horizon."""
    wi = cosine_hemisphere(u0, u1)
    return (wi[0], wi[1], -wi[2]), weight, wi[2] * INV_PI, False
