"""GGX microfacet reflection (isotropic): D, height-correlated Smith G2, visible-normal sampling.

Local frame, normal +z; alpha = roughness^2 as in Blender. The visible normals
are sampled after Heitz 2018, so the sample weight is F G2 / G1(wo).
Multiple scattering is compensated as Cycles' multiscatter GGX does: the
single-scatter lobe is scaled by 1 + F_ms (1 - E(mu_o)) / E(mu_o), with E the
single-scatter albedo for F = 1 (a stored table) and, after Kulla & Conty 2017,
F_ms = F_avg E_avg / (1 - F_avg (1 - E_avg)) the Fresnel of the extra bounces.

Below alpha^2 = 5e-7 a lobe is a mirror (a delta), as in Cycles.
"""
from pathlib import Path

import numpy as np

DELTA_ALPHA2 = 5e-7
_TABLE_N = 32
_TABLE_FILE = Path(__file__).with_name("ggx_albedo.npy")      # written by tools/make_tables.py


def ggx_d(hz, a2):
    c2 = hz * hz
    t = c2 * (a2 - 1.0) + 1.0
    return a2 / np.maximum(np.pi * t * t, 1e-300)


def ggx_lambda(z, a2):
    z2 = np.clip(z * z, 1e-12, 1.0)
    return 0.5 * (np.sqrt(1.0 + a2 * (1.0 - z2) / z2) - 1.0)


def sample_visible_normal(wo, alpha, u):
    """Heitz 2018: a half vector distributed as D_wo(h), for wo.z > 0."""
    a = alpha[:, None]
    vh = np.stack([a[:, 0] * wo[:, 0], a[:, 0] * wo[:, 1], wo[:, 2]], -1)
    vh /= np.linalg.norm(vh, axis=1, keepdims=True)
    lensq = vh[:, 0] ** 2 + vh[:, 1] ** 2
    inv = np.where(lensq > 0, 1.0 / np.sqrt(np.maximum(lensq, 1e-300)), 0.0)
    t1 = np.where((lensq > 0)[:, None], np.stack([-vh[:, 1] * inv, vh[:, 0] * inv, np.zeros(len(vh))], -1),
                  np.array([1.0, 0.0, 0.0]))
    t2 = np.cross(vh, t1)
    r = np.sqrt(u[:, 0])
    phi = 2.0 * np.pi * u[:, 1]
    p1, p2 = r * np.cos(phi), r * np.sin(phi)
    s = 0.5 * (1.0 + vh[:, 2])
    p2 = (1.0 - s) * np.sqrt(np.maximum(1.0 - p1 * p1, 0.0)) + s * p2
    nh = p1[:, None] * t1 + p2[:, None] * t2 + np.sqrt(np.maximum(1.0 - p1 * p1 - p2 * p2, 0.0))[:, None] * vh
    h = np.stack([a[:, 0] * nh[:, 0], a[:, 0] * nh[:, 1], np.maximum(nh[:, 2], 1e-9)], -1)
    return h / np.linalg.norm(h, axis=1, keepdims=True)


def reflect(wo, h):
    return 2.0 * np.einsum("ij,ij->i", wo, h)[:, None] * h - wo


def single_scatter_albedo(mu, alpha, n=48):
    """E(mu, alpha) for F = 1 by midpoint quadrature of the VNDF estimator G2 / G1."""
    mu = np.asarray(mu, float).ravel()
    alpha = np.asarray(alpha, float).ravel()
    g = (np.arange(n) + 0.5) / n
    u = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    k = len(u)
    wo = np.stack([np.sqrt(1 - mu * mu), np.zeros_like(mu), mu], -1)
    wo_r = np.repeat(wo, k, axis=0)
    a_r = np.repeat(alpha, k)
    h = sample_visible_normal(wo_r, a_r, np.tile(u, (len(mu), 1)))
    wi = reflect(wo_r, h)
    a2 = a_r * a_r
    g2_over_g1 = (1.0 + ggx_lambda(wo_r[:, 2], a2)) / (1.0 + ggx_lambda(wo_r[:, 2], a2) + ggx_lambda(wi[:, 2], a2))
    return np.where(wi[:, 2] > 0, g2_over_g1, 0.0).reshape(len(mu), k).mean(axis=1)


def albedo_grid():
    """The (mu, roughness) nodes of the albedo table."""
    g = np.linspace(0.0, 1.0, _TABLE_N)
    return np.maximum(g, 0.02), np.maximum(g, 1e-3)


def compute_albedo_table(n=64):
    mu, r = albedo_grid()
    mm, rr = np.meshgrid(mu, r, indexing="ij")
    return single_scatter_albedo(mm.ravel(), rr.ravel() ** 2, n).reshape(_TABLE_N, _TABLE_N)


class AlbedoTable:
    """E(mu, r), r = roughness = sqrt(alpha), on a 32 x 32 grid with bilinear lookup."""
    _table = None

    @classmethod
    def table(cls):
        if cls._table is None:
            cls._table = np.load(_TABLE_FILE) if _TABLE_FILE.exists() else compute_albedo_table()
        return cls._table

    @classmethod
    def average(cls, roughness):
        """E_avg(r) = 2 int E(mu, r) mu dmu."""
        if not hasattr(cls, "_avg"):
            mu, _ = albedo_grid()
            t = cls.table()
            w = 2.0 * mu
            cls._avg = np.trapezoid(t * w[:, None], mu, axis=0) / np.trapezoid(w, mu)
        g = np.linspace(0.0, 1.0, _TABLE_N)
        return np.interp(np.clip(roughness, 0.0, 1.0), g, cls._avg)

    @classmethod
    def lookup(cls, mu, roughness):
        t = cls.table()
        x = np.clip(mu, 0.0, 1.0) * (_TABLE_N - 1)
        y = np.clip(roughness, 0.0, 1.0) * (_TABLE_N - 1)
        i, j = np.minimum(x.astype(int), _TABLE_N - 2), np.minimum(y.astype(int), _TABLE_N - 2)
        fx, fy = x - i, y - j
        return ((t[i, j] * (1 - fx) + t[i + 1, j] * fx) * (1 - fy)
                + (t[i, j + 1] * (1 - fx) + t[i + 1, j + 1] * fx) * fy)


def fresnel_dielectric(cos_i, eta):
    """Unpolarised Fresnel reflectance for relative IOR eta, light arriving at cos_i > 0."""
    s2 = np.maximum(1.0 - cos_i * cos_i, 0.0) / (eta * eta)
    cos_t = np.sqrt(np.maximum(1.0 - s2, 0.0))
    rs = (cos_i - eta * cos_t) / np.maximum(cos_i + eta * cos_t, 1e-30)
    rp = (eta * cos_i - cos_t) / np.maximum(eta * cos_i + cos_t, 1e-30)
    return np.where(s2 >= 1.0, 1.0, np.minimum(0.5 * (rs * rs + rp * rp), 1.0))


def schlick(f0, cos):
    return f0 + (1.0 - f0) * ((1.0 - np.clip(cos, 0.0, 1.0)) ** 5)[:, None]
