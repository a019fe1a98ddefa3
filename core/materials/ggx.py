"""GGX lobes: a conductor (Schlick Fresnel from f0; f0 = 1 is Blender's Glossy BSDF) and the
dielectric specular layer (exact Fresnel for a relative IOR), both with Cycles-style
multiple-scattering compensation."""
import numpy as np

from . import microfacet as mf
from .lobe import Lobe


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


class _GGX(Lobe):
    def fresnel(self, params, cos):
        raise NotImplementedError

    def fresnel_average(self, params):
        raise NotImplementedError

    def _alpha(self, params):
        r = np.clip(params["roughness"].reshape(-1), 0.0, 1.0)
        return r, r * r

    def _energy(self, params, wo, r):
        e = np.maximum(mf.AlbedoTable.lookup(wo[:, 2], r), 1e-3)
        return 1.0 + self.fresnel_average(params) * ((1.0 - e) / e)[:, None]

    def eval(self, params, wo, wi):
        r, a = self._alpha(params)
        a2 = a * a
        h = wo + wi
        h /= np.maximum(np.linalg.norm(h, axis=1, keepdims=True), 1e-300)
        lo, li = mf.ggx_lambda(wo[:, 2], a2), mf.ggx_lambda(wi[:, 2], a2)
        d = mf.ggx_d(h[:, 2], np.maximum(a2, 1e-300))
        f = self.fresnel(params, _dot(wo, h)) * self._energy(params, wo, r)
        val = d / (4.0 * np.maximum(wo[:, 2], 1e-12) * (1.0 + lo + li))
        ok = (wi[:, 2] > 0) & (wo[:, 2] > 0) & (a2 > mf.DELTA_ALPHA2)
        return params["weight"] * f * np.where(ok, val, 0.0)[:, None]

    def pdf(self, params, wo, wi):
        _, a = self._alpha(params)
        a2 = a * a
        h = wo + wi
        h /= np.maximum(np.linalg.norm(h, axis=1, keepdims=True), 1e-300)
        g1 = 1.0 / (1.0 + mf.ggx_lambda(wo[:, 2], a2))
        p = g1 * mf.ggx_d(h[:, 2], np.maximum(a2, 1e-300)) / (4.0 * np.maximum(wo[:, 2], 1e-12))
        return np.where((wi[:, 2] > 0) & (a2 > mf.DELTA_ALPHA2), p, 0.0)

    def sample(self, params, wo, u):
        r, a = self._alpha(params)
        a2 = a * a
        delta = a2 <= mf.DELTA_ALPHA2
        h = mf.sample_visible_normal(wo, np.maximum(a, 1e-6), u)
        h = np.where(delta[:, None], np.array([0.0, 0.0, 1.0]), h)
        wi = mf.reflect(wo, h)
        lo, li = mf.ggx_lambda(wo[:, 2], a2), mf.ggx_lambda(wi[:, 2], a2)
        g2_over_g1 = np.where(delta, 1.0, (1.0 + lo) / (1.0 + lo + li))
        weight = params["weight"] * self.fresnel(params, _dot(wo, h)) * self._energy(params, wo, r) \
            * np.where(wi[:, 2] > 0, g2_over_g1, 0.0)[:, None]
        pdf = np.where(delta, 1.0, self.pdf(params, wo, wi))
        return wi, weight, pdf, delta

    def albedo_hint(self, params, wo):
        return params["weight"] * self.fresnel(params, wo[:, 2])


class Conductor(_GGX):
    name = "conductor"
    PARAMS = {"weight": (0.0, 0.0, 0.0), "roughness": (0.5,), "f0": (1.0, 1.0, 1.0)}

    def fresnel(self, params, cos):
        return mf.schlick(params["f0"], cos)

    def fresnel_average(self, params):
        return params["f0"] + (1.0 - params["f0"]) / 21.0


class DielectricSpecular(_GGX):
    """Reflection off a dielectric of relative IOR ``eta`` (the Principled specular layer)."""
    name = "specular"
    PARAMS = {"weight": (0.0, 0.0, 0.0), "roughness": (0.5,), "eta": (1.5,)}

    def fresnel(self, params, cos):
        return mf.fresnel_dielectric(np.clip(cos, 0.0, 1.0), params["eta"].reshape(-1))[:, None]

    def fresnel_average(self, params):
        return dielectric_fresnel_average(params["eta"].reshape(-1))[:, None]


def dielectric_fresnel_average(eta, n=64):
    """2 * integral of F(mu) mu dmu: hemispherical average of the dielectric Fresnel term."""
    mu = (np.arange(n) + 0.5) / n
    f = mf.fresnel_dielectric(mu[None, :], np.asarray(eta, float).reshape(-1, 1))
    return (2.0 * f * mu[None, :]).mean(axis=1)


def specular_layer_albedo(eta, roughness, tint, n_mu=32, n=24):
    """Directional albedo of the specular layer, (M, n_mu, 3), for attenuating the base below it."""
    lobe = DielectricSpecular()
    mu = np.linspace(0.02, 1.0, n_mu)
    g = (np.arange(n) + 0.5) / n
    u = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    out = np.zeros((len(eta), n_mu, 3))
    for m in range(len(eta)):
        k = n_mu * len(u)
        wo = np.repeat(np.stack([np.sqrt(1 - mu * mu), np.zeros(n_mu), mu], -1), len(u), axis=0)
        params = {"weight": np.tile(tint[m], (k, 1)), "roughness": np.full((k, 1), roughness[m]),
                  "eta": np.full((k, 1), eta[m])}
        _, w, _, _ = lobe.sample(params, wo, np.tile(u, (n_mu, 1)))
        out[m] = w.reshape(n_mu, len(u), 3).mean(axis=1)
    return mu, np.clip(out, 0.0, 1.0)
