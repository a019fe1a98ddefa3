"""The Oren-Nayar diffuse lobe (Fujii's model with OpenPBR's energy compensation, as Cycles): white
furnace, reciprocity, the sample weight against eval / pdf, Lambert at roughness 0, and the chi^2 of
its sampler against its pdf."""
import numpy as np
import pytest
from stats_util import chi2_test

from ovtigre.core.materials import Material, MaterialTable

N = 200_000


def _bsdf(wo, roughness, color=(1.0, 1.0, 1.0), weight=None):
    mat = Material("ON", diffuse=weight or color, lobes={"diffuse": {"roughness": roughness, "color": color}})
    return MaterialTable([mat]).bsdf(np.zeros(len(wo), int), wo)


def _wo(mu, n):
    return np.tile([np.sqrt(1 - mu * mu), 0.0, mu], (n, 1))


@pytest.mark.parametrize("roughness", [0.5, 1.0])
@pytest.mark.parametrize("mu", [0.95, 0.5, 0.1])
def test_white_oren_nayar_reflects_what_it_receives(roughness, mu):
    """rho = 1: single scattering plus the compensation term is 1 at every view angle (the model's
    E_avg is a fit; measured within 1e-3)."""
    wo = _wo(mu, N)
    _, w, pdf, _ = _bsdf(wo, roughness).sample(wo, np.random.default_rng(1).random((N, 3)))
    albedo = w[:, 0]
    se = albedo.std() / np.sqrt(N)
    assert abs(albedo.mean() - 1.0) < 4 * se + 1e-3, (albedo.mean(), se)     # 1e-3: the fitted E_avg
    assert np.all(pdf > 0)


def test_weight_is_eval_over_pdf_and_eval_is_reciprocal():
    rng = np.random.default_rng(2)
    n = 20_000
    wo = rng.normal(size=(n, 3))
    wo[:, 2] = np.abs(wo[:, 2])
    wo /= np.linalg.norm(wo, axis=1, keepdims=True)
    color = (0.8, 0.4, 0.1)
    bsdf = _bsdf(wo, 0.7, color)
    wi, w, pdf, _ = bsdf.sample(wo, rng.random((n, 3)))
    ok = pdf > 0
    f, pdf_eval = bsdf.eval(wo, wi)
    np.testing.assert_allclose(w[ok], f[ok] / pdf_eval[ok, None], rtol=1e-10)
    np.testing.assert_allclose(pdf[ok], pdf_eval[ok], rtol=1e-12)
    back, _ = _bsdf(wi, 0.7, color).eval(wi, wo)
    cos_i, cos_o = wi[:, 2], wo[:, 2]
    np.testing.assert_allclose(f[ok] / cos_i[ok, None], back[ok] / cos_o[ok, None], rtol=1e-9)  # f_r symmetric


def test_roughness_zero_is_lambert_and_roughness_darkens_head_on():
    wo = _wo(1.0, 4)
    wi = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, 0.6, 0.8], [0.8, 0.0, 0.6]])
    lambert, _ = _bsdf(wo, 0.0, (0.5, 0.5, 0.5)).eval(wo, wi)
    np.testing.assert_allclose(lambert[:, 0], 0.5 * wi[:, 2] / np.pi, rtol=1e-12)
    rough, _ = _bsdf(wo, 1.0, (0.5, 0.5, 0.5)).eval(wo, wi)
    assert rough[0, 0] < lambert[0, 0]      # a rough surface seen and lit head-on is darker than Lambert


def test_sampler_matches_cosine_pdf():
    """Its directions against the cosine density it reports, in (cos theta, phi) bins."""
    wo = _wo(0.4, N)
    wi, w, pdf, _ = _bsdf(wo, 1.0).sample(wo, np.random.default_rng(3).random((N, 3)))
    np.testing.assert_allclose(pdf, wi[:, 2] / np.pi, rtol=1e-12)
    c_edges, phi_edges = np.linspace(0, 1, 11), np.linspace(0, 2 * np.pi, 9)
    hist, _, _ = np.histogram2d(wi[:, 2], np.arctan2(wi[:, 1], wi[:, 0]) % (2 * np.pi), bins=[c_edges, phi_edges])
    expected = np.outer(np.diff(c_edges ** 2) / 2, np.diff(phi_edges) / np.pi) * N
    _, _, pval = chi2_test(hist, expected)
    assert pval > 1e-4, pval
