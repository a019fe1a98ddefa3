"""Lambertian reflection: f_r = rho / pi."""
import numpy as np

from .. import warp
from .lobe import Lobe


class Lambertian(Lobe):
    name = "diffuse"

    def eval(self, weight, wo, wi):
        same_side = (wi[:, 2] * wo[:, 2]) > 0
        cos_i = np.abs(wi[:, 2])
        return weight * (np.where(same_side, cos_i, 0.0) / np.pi)[:, None]

    def pdf(self, wo, wi):
        same_side = (wi[:, 2] * wo[:, 2]) > 0
        return np.where(same_side, np.abs(wi[:, 2]) / np.pi, 0.0)

    def sample(self, weight, wo, u):
        wi = warp.cosine_hemisphere(u)
        wi[:, 2] *= np.where(wo[:, 2] < 0, -1.0, 1.0)
        pdf = np.abs(wi[:, 2]) / np.pi
        return wi, weight.copy(), pdf
