"""The lobe interface: every lobe is vectorised over N shading points.

Directions are in the local shading frame (normal = +z). ``weight`` is the
lobe's colour weight per point, shape (N, 3).

* ``eval(weight, wo, wi)`` -> f_r(wi -> wo) * |cos theta_i|, shape (N, 3)
* ``pdf(wo, wi)`` -> solid-angle density of ``sample``, shape (N,)
* ``sample(weight, wo, u)`` -> (wi, f*cos/pdf, pdf)
"""


class Lobe:
    name = "lobe"
    is_delta = False

    def eval(self, weight, wo, wi):
        raise NotImplementedError

    def pdf(self, wo, wi):
        raise NotImplementedError

    def sample(self, weight, wo, u):
        raise NotImplementedError
