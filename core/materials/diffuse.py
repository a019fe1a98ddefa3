"""Lambertian reflection: f_r = rho / pi."""
import numpy as np

from .. import warp
from .lobe import Lobe


class Lambertian(Lobe):
    name = "diffuse"

    def eval(self, params, wo, wi):
        return params["weight"] * (np.maximum(wi[:, 2], 0.0) / np.pi)[:, None]

    def pdf(self, params, wo, wi):
        return np.maximum(wi[:, 2], 0.0) / np.pi

    def sample(self, params, wo, u):
        wi = warp.cosine_hemisphere(u)
        return wi, params["weight"].copy(), wi[:, 2] / np.pi, self.no_delta(len(wo))
