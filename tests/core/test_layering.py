"""The Principled BSDF's dielectric specular layer over its diffuse base, in Cycles' convention.

Cycles weights the base by 1 - A(mu), A the layer's albedo as it estimates it from the outgoing
direction (closure_layering_weight over bsdf_albedo, the largest channel):
A = (E + F_ms (1 - E)) mix(F0 tint, 1, s), E the single-scatter GGX albedo, F_ms the Fresnel of
the extra bounces, s the mean over visible normals of (F(wo.h) - F0) / (1 - F0) with reflections
below the horizon counted 0 (not weighted by G2/G1). A is not the layer's true albedo, so a white
furnace returns E_layer(mu) + 1 - A(mu): a little under 1 at grazing angles, as in Cycles.
"""
import numpy as np
import pytest

from ovtigre.core.kernel.closure.microfacet import fresnel_dielectric, ggx_lambda, reflect, sample_visible_normal
from ovtigre.core.kernel.jit import njit
from ovtigre.core.materials import Material, MaterialTable
from ovtigre.core.rng import Sampler

N = 1 << 18
TABLE_ERROR = 3e-4      # E read from its 32 x 32 table instead of quadrature (see test_materials)


def uniforms(n, seed):
    s = Sampler(seed, "random")
    key, idx = np.zeros(n, np.uint32), np.arange(n, dtype=np.uint32)
    return np.concatenate([s.get2d(0, key, idx), s.get2d(1, key, idx)], axis=1)


@njit(cache=False, allocates=True)
def vndf_quadrature(mu, alpha, eta, n=256):
    """Means over visible normals on an n x n midpoint grid, where wi = reflect(wo, h) is above the
    horizon (0 elsewhere): (G2/G1, F G2/G1, the Fresnel blend clip((F - F0) / (1 - F0), 0, 1))."""
    wo = (np.sqrt(1 - mu * mu), 0.0, mu)
    f0 = ((eta - 1) / (eta + 1)) ** 2
    e = fg = s = 0.0
    for i in range(n):
        for j in range(n):
            h = sample_visible_normal(wo, alpha, alpha, (i + 0.5) / n, (j + 0.5) / n)
            wi = reflect(wo, h)
            if wi[2] > 0:
                lo, li = ggx_lambda(wo[2], alpha * alpha), ggx_lambda(wi[2], alpha * alpha)
                g = (1 + lo) / (1 + lo + li)
                f = fresnel_dielectric(min(max(wo[0] * h[0] + wo[1] * h[1] + wo[2] * h[2], 0.0), 1.0), eta)
                e += g
                fg += f * g
                s += min(max((f - f0) / (1 - f0), 0.0), 1.0)
    return e / (n * n), fg / (n * n), s / (n * n)


def cycles_furnace(roughness, eta, mu, coat=False):
    """E_layer(mu) + 1 - A(mu) for a white base, every term by quadrature (a coat's A leaves out the
    multiscatter energy: Cycles estimates it as F0 + (1 - F0) s alone)."""
    alpha = roughness * roughness
    e, fg, s = vndf_quadrature(mu, alpha, eta)
    f0 = ((eta - 1) / (eta + 1)) ** 2
    e_avg = 2 * np.mean([m * vndf_quadrature(m, alpha, eta, 64)[0] for m in (np.arange(32) + 0.5) / 32])
    f_ss = (eta - 1) / (4.08567 + 1.00071 * eta)          # Kulla & Conty's fit of 2 int F mu dmu
    f_ms = f_ss * e_avg / (1 - f_ss * (1 - e_avg))
    layer = fg * (1 + f_ms * (1 - e) / e)                 # the multiscatter layer's own albedo
    return layer + 1 - (1 if coat else e + f_ms * (1 - e)) * (f0 + (1 - f0) * s)


@pytest.mark.parametrize("roughness, mu", [(0.5, 0.15), (0.5, 0.4), (0.2, 0.2), (1.0, 0.3), (0.5, 0.9)])
def test_white_furnace_of_the_layered_principled_is_cycles(roughness, mu):
    """The mean BSDF sample weight (mixture sampling of layer and base) equals Cycles' convention."""
    mat = Material("White", diffuse=(1, 1, 1), lobes={"specular": {"weight": (1, 1, 1), "roughness": roughness,
                                                                   "eta": 1.5, "multiscatter": 1.0}})
    wo = np.tile([np.sqrt(1 - mu * mu), 0.0, mu], (N, 1))
    _, w, _, _ = MaterialTable([mat]).bsdf(np.zeros(N, int), wo).sample(wo, uniforms(N, 11))
    m, se = w[:, 0].mean(), w[:, 0].std() / np.sqrt(N)
    expected = cycles_furnace(roughness, 1.5, mu)
    assert abs(m - expected) <= 4 * se + TABLE_ERROR, (m, expected, se)


@pytest.mark.parametrize("roughness, mu", [(0.5, 0.15), (0.5, 0.6), (0.1, 0.3), (1.0, 0.3), (0.03, 0.9)])
def test_white_furnace_of_a_clear_coat_is_cycles(roughness, mu):
    """A full clear coat over a white base: the coat's own reflection plus the base through it,
    1 - A(mu), by mixture sampling of the two, equals Cycles' convention (a little under 1 at
    grazing angles)."""
    mat = Material("Coated", diffuse=(1, 1, 1), lobes={"coat": {"weight": (1, 1, 1), "roughness": roughness,
                                                                "eta": 1.5, "amount": 1.0}})
    wo = np.tile([np.sqrt(1 - mu * mu), 0.0, mu], (N, 1))
    _, w, _, _ = MaterialTable([mat]).bsdf(np.zeros(N, int), wo).sample(wo, uniforms(N, 13))
    m, se = w[:, 0].mean(), w[:, 0].std() / np.sqrt(N)
    expected = cycles_furnace(roughness, 1.5, mu, coat=True)
    assert abs(m - expected) <= 4 * se + TABLE_ERROR, (m, expected, se)


def test_layering_takes_the_largest_channel_of_a_tinted_layer():
    """Cycles' base stays uncoloured under a tinted layer: 1 - max over channels of A."""
    tint = (1.0, 0.4, 0.1)
    mats = [Material("Tinted", diffuse=(1, 1, 1), lobes={"specular": {"weight": (1, 1, 1), "roughness": 0.5,
                                                                      "eta": 1.5, "tint": tint}}),
            Material("Clear", diffuse=(1, 1, 1), lobes={"specular": {"weight": (1, 1, 1), "roughness": 0.5,
                                                                     "eta": 1.5}})]
    mu = np.array([0.2, 0.5, 0.95])
    wo = np.stack([np.sqrt(1 - mu * mu), np.zeros(3), mu], -1)
    table = MaterialTable(mats)
    tinted = table.bsdf(np.zeros(3, int), wo).lobe_weight("diffuse")
    clear = table.bsdf(np.ones(3, int), wo).lobe_weight("diffuse")
    assert np.allclose(tinted, tinted[:, :1]) and np.allclose(tinted, clear)     # red is untinted


# Through Blender: Cycles' Diffuse Color pass is the weight it gives the base under the layer.
