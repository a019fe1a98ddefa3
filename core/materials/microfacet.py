"""Host side of the GGX microfacet lobes: the single-scatter albedo tables the multiscatter
compensation reads, their grids, and the quadratures that build them (core/kernel/closure/
quadrature.py; the lobe math itself is in core/kernel/closure/microfacet.py).

``fresnel_blend`` is what Cycles' Principled BSDF uses to estimate the albedo of its dielectric
specular layer (the amount the diffuse below is attenuated by): the mean, over visible normals, of the
position of F(wo.h) between F0 and 1; ``FresnelBlendTable`` stores it for IORs 1..3 at the
programmed layers' roughness nodes. ``GlassAlbedoTable`` holds rough glass's albedo on Cycles'
16^3 grid of (roughness, mu, F0^(1/4)) for its multiscatter glass.
"""
from functools import lru_cache
from pathlib import Path

import numpy as np

# The kernels are imported where they are used: importing core does not import numba.

_TABLE_N = 32
_TABLE_FILE = Path(__file__).with_name("ggx_albedo.npy")      # written by tools/make_tables.py
_GLASS_N = 16
_GLASS_FILE = Path(__file__).with_name("ggx_glass_albedo.npz")   # written by tools/make_tables.py
BLEND_ROUGHNESS_NODES, _BLEND_Z, _BLEND_MU, _BLEND_MAX_IOR = 17, 65, 64, 3.0
_BLEND_FILE = Path(__file__).with_name("fresnel_blend.npy")   # written by tools/make_tables.py


def f0_from_ior(eta):
    """Normal-incidence reflectance of a dielectric of relative IOR eta (the closure kernel's)."""
    from ..kernel.closure import microfacet
    return microfacet.f0_from_ior(float(eta))


def _quadrature(kind, mu, alpha, eta, n):
    from ..kernel.closure import quadrature
    mu, alpha, eta = np.broadcast_arrays(*(np.asarray(v, np.float64).ravel() for v in (mu, alpha, eta)))
    out = np.empty(len(mu))
    quadrature.vndf_quadrature(getattr(quadrature, kind), np.ascontiguousarray(mu), np.ascontiguousarray(alpha),
                               np.ascontiguousarray(eta), int(n), out)
    return out


def single_scatter_albedo(mu, alpha, n=48):
    """E(mu, alpha) for F = 1 by midpoint quadrature of the VNDF estimator G2 / G1."""
    return _quadrature("GGX_ALBEDO", mu, alpha, 1.0, n)


def fresnel_blend(mu, alpha, eta, n=48):
    """Mean over visible normals of clip((F(wo.h) - F0) / (1 - F0), 0, 1), a reflection below the
    horizon counting 0 (not the albedo-weighted mean: the G2/G1 weight is left out, as in Cycles)."""
    return _quadrature("FRESNEL_BLEND", mu, alpha, eta, n)


def glass_single_scatter_albedo(mu, alpha, eta, n=48):
    """E(mu) of rough glass (reflection plus refraction, dielectric Fresnel, untinted) by midpoint
    quadrature over visible normals."""
    return _quadrature("GLASS_ALBEDO", mu, alpha, eta, n)


def albedo_grid():
    """The (mu, roughness) nodes of the albedo table."""
    g = np.linspace(0.0, 1.0, _TABLE_N)
    return np.maximum(g, 0.02), np.maximum(g, 1e-3)


def compute_albedo_table(n=64):
    """(The quadrature's error is O(1/n), from the horizon cutting the VNDF samples: n = 96 leaves
    ~1.5e-3 at low roughness and grazing mu, n = 384 ~3e-4.)"""
    mu, r = albedo_grid()
    return np.stack([single_scatter_albedo(mu, np.full(_TABLE_N, rj * rj), n) for rj in r], axis=1)


class AlbedoTable:
    """E(mu, r), r = roughness = sqrt(alpha), on a 32 x 32 grid (read bilinearly by the kernels),
    and E_avg(r) = 2 int E(mu, r) mu dmu on the roughness nodes."""
    _table = None
    _avg = None

    @classmethod
    def table(cls):
        if cls._table is None:
            t = np.load(_TABLE_FILE) if _TABLE_FILE.exists() else compute_albedo_table()
            cls._table = np.ascontiguousarray(t, np.float64)
        return cls._table

    @classmethod
    def average(cls):
        if cls._avg is None:
            mu, _ = albedo_grid()
            w = 2.0 * mu
            cls._avg = _trapezoid(cls.table() * w[:, None], mu) / _trapezoid(w, mu)
        return cls._avg


def blend_mu_nodes(n_mu=_BLEND_MU):
    """The mu nodes of a Fresnel-blend curve, uniform on [0, 1], the first at 1e-4."""
    return np.maximum(np.linspace(0.0, 1.0, n_mu), 1e-4)


def blend_table_grid():
    """The (roughness, z = F0^(1/4)) nodes of the Fresnel-blend table: the roughness nodes of the
    programmed layers' curves (i / 16, core/shader/tables.py), and 65 z from IOR 1 to IOR 3."""
    return np.linspace(0.0, 1.0, BLEND_ROUGHNESS_NODES), np.linspace(0.0, f0_from_ior(_BLEND_MAX_IOR) ** 0.25, _BLEND_Z)


def compute_fresnel_blend_table(n=96):
    """fresnel_blend on the (roughness, z, mu) grid: (17, 65, 64)."""
    r, z = blend_table_grid()
    rr, zz, mm = np.meshgrid(r, z, blend_mu_nodes(), indexing="ij")
    return fresnel_blend(mm.ravel(), (rr * rr).ravel(), ior_from_f0(zz ** 4).ravel(), n).reshape(rr.shape)


class FresnelBlendTable:
    """fresnel_blend over (roughness node, z = F0^(1/4), mu), so that a programmed layer's 17 curves
    cost a lookup instead of 17 quadratures of 96^2 visible normals per mu node (about 1.1 s). Linear
    in z: the clip at 0 in the integrand puts kinks in z at low roughness, where a cubic overshoots.
    Over IOR 1.1..3 it is within 3.4e-4 of the quadrature (5e-4 tested down to 1.02), below the
    quadrature's own error at n = 96 (up to 8e-4 against n = 384 at low roughness)."""
    _table = None

    @classmethod
    def table(cls):
        if cls._table is None:
            t = np.load(_BLEND_FILE) if _BLEND_FILE.exists() else None
            cls._table = t if t is not None and t.shape == (BLEND_ROUGHNESS_NODES, _BLEND_Z, _BLEND_MU) else None
        return cls._table

    @classmethod
    def curves(cls, eta):
        """(17, 64): the curves at every roughness node for this eta; None without the table or
        outside it (eta below 1 or above 3: past 3 the Brewster dip's kink in z is too sharp for
        its spacing at low roughness)."""
        t = cls.table()
        if t is None or not 1.0 <= eta <= _BLEND_MAX_IOR:
            return None
        _, z = blend_table_grid()
        x = min(f0_from_ior(eta) ** 0.25 / z[-1], 1.0) * (_BLEND_Z - 1)
        i = min(int(x), _BLEND_Z - 2)
        f = x - i
        return (1.0 - f) * t[:, i] + f * t[:, i + 1]


@lru_cache(maxsize=1024)
def fresnel_blend_curve(roughness, eta, n_mu=_BLEND_MU, n=96):
    """fresnel_blend at n_mu mu nodes (blend_mu_nodes): (nodes, s), read-only. (n = 96 keeps the
    quadrature's error, largest at grazing mu, near 1e-4.)"""
    mu = blend_mu_nodes(n_mu)
    s = fresnel_blend(mu, np.full(n_mu, roughness * roughness), np.full(n_mu, eta), n)
    mu.flags.writeable = s.flags.writeable = False
    return mu, s


@lru_cache(maxsize=256)
def fresnel_blend_curves(eta):
    """fresnel_blend_curve at each of the table's roughness nodes for this eta, (17, 64), read-only:
    from the table, or by quadrature where it does not hold eta."""
    s = FresnelBlendTable.curves(eta)
    if s is None:
        s = np.stack([fresnel_blend_curve(float(r), eta)[1] for r in blend_table_grid()[0]])
    s = np.array(s, np.float64)
    s.flags.writeable = False
    return s


def ior_from_f0(f0):
    s = np.sqrt(np.clip(f0, 0.0, 0.9999))
    return (1.0 + s) / (1.0 - s)


def glass_table_grid():
    """Cycles' nodes: roughness and mu at i/15 (at least 1e-4), F0^(1/4) at i/15 in [1e-4, 0.99]."""
    g = np.linspace(0.0, 1.0, _GLASS_N)
    return np.clip(g, 1e-4, 1.0), np.clip(g, 1e-4, 1.0), np.clip(g, 1e-4, 0.99)


def compute_glass_albedo_tables(n=64, n_avg=32, m_avg=32):
    """Cycles' ggx_glass_E / ggx_glass_inv_E on its grid, (2, 16, 16, 16) over
    (entering / leaving, roughness, mu, F0^(1/4)), and their averages 2 int E mu dmu, (2, 16, 16)
    over (entering / leaving, roughness, F0^(1/4)), the mean over mu taken at m_avg midpoints."""
    r, mu, z = glass_table_grid()
    ior = ior_from_f0(z ** 4)
    e = np.zeros((2, _GLASS_N, _GLASS_N, _GLASS_N))
    e_avg = np.zeros((2, _GLASS_N, _GLASS_N))
    mu_avg = (np.arange(m_avg) + 0.5) / m_avg
    for side, eta in enumerate((ior, 1.0 / ior)):
        for i, ri in enumerate(r):
            mm, ee = np.meshgrid(mu, eta, indexing="ij")
            e[side, i] = glass_single_scatter_albedo(mm.ravel(), ri * ri, ee.ravel(), n).reshape(_GLASS_N, _GLASS_N)
            mm, ee = np.meshgrid(mu_avg, eta, indexing="ij")
            ea = glass_single_scatter_albedo(mm.ravel(), ri * ri, ee.ravel(), n_avg)
            e_avg[side, i] = (2.0 * mm * ea.reshape(m_avg, _GLASS_N)).mean(axis=0)
    return e, e_avg


class GlassAlbedoTable:
    """E(roughness, mu, z) and E_avg(roughness, z) of rough glass, z = F0^(1/4) of the IOR taken
    above 1; the leaving side (eta < 1) has its own tables, as in Cycles."""
    _tables = None

    @classmethod
    def tables(cls):
        if cls._tables is None:
            if _GLASS_FILE.exists():
                with np.load(_GLASS_FILE) as f:
                    e, e_avg = f["e"], f["e_avg"]
            else:
                e, e_avg = compute_glass_albedo_tables(n=24, n_avg=16, m_avg=16)
            cls._tables = np.ascontiguousarray(e, np.float64), np.ascontiguousarray(e_avg, np.float64)
        return cls._tables


def _trapezoid(y, x):
    """The trapezoid rule along the first axis (numpy < 2 has no np.trapezoid; Blender 4.2 ships 1.26)."""
    dx = np.diff(x).reshape((-1,) + (1,) * (np.ndim(y) - 1))
    return (0.5 * (y[1:] + y[:-1]) * dx).sum(axis=0)
