"""The lobe interface: every lobe is vectorised over N shading points.

Directions are in the local shading frame (normal = +z), wo.z > 0. ``params``
is a dict of per-point arrays; ``params["weight"]`` (N, 3) is the lobe's colour
weight, the others are listed in ``PARAMS`` with their defaults.

* ``eval(params, wo, wi)`` -> f_r(wi -> wo) |cos theta_i|, (N, 3); 0 where the lobe is a delta
* ``pdf(params, wo, wi)`` -> solid-angle density of ``sample``, (N,)
* ``sample(params, wo, u)`` -> (wi, f cos / pdf, pdf, delta mask); u is (N, 4): u[:, :2] for the
  direction, u[:, 2] is the mixture's lobe choice, u[:, 3] a lobe's own discrete choice; pdf 0
  marks a failed sample (a direction the lobe cannot produce, e.g. below the horizon)
* ``albedo_hint(params, wo)`` -> rough reflectance, (N, 3), used to choose between lobes
"""
import numpy as np


class Lobe:
    name = "lobe"
    PARAMS = {"weight": (0.0, 0.0, 0.0)}
    transmits = False          # True if the lobe scatters into the lower hemisphere

    def eval(self, params, wo, wi):
        raise NotImplementedError

    def pdf(self, params, wo, wi):
        raise NotImplementedError

    def sample(self, params, wo, u):
        raise NotImplementedError

    def albedo_hint(self, params, wo):
        return params["weight"]

    @staticmethod
    def no_delta(n):
        return np.zeros(n, bool)
