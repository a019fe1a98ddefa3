"""GGX lobes: chi^2 of the samplers, white furnace, the single-scatter loss, reciprocity, layering."""
import numpy as np
import pytest
from stats_util import chi2_test

from ovtigre.core.kernel.closure.microfacet import fresnel_dielectric, ggx_albedo
from ovtigre.core.materials import Material, MaterialTable
from ovtigre.core.materials import microfacet as mf
from ovtigre.core.rng import Sampler

N = 200_000


def lobe_bsdf(lobe, wo, **params):
    """The BSDF of a material made of this one lobe (through the closure kernels) at len(wo) points."""
    if lobe == "diffuse":
        mat = Material("Lobe", diffuse=params["weight"])
    else:
        mat = Material("Lobe", diffuse=(0, 0, 0), lobes={lobe: params})
    return MaterialTable([mat]).bsdf(np.zeros(len(wo), int), wo)


def wo_at(mu, n):
    return np.tile([np.sqrt(1 - mu * mu), 0.0, mu], (n, 1))


def uniforms(n, seed):
    """(n, 4): a direction pair and the two discrete choices a BSDF sample takes."""
    s = Sampler(seed, "random")
    key, idx = np.zeros(n, np.uint32), np.arange(n, dtype=np.uint32)
    return np.concatenate([s.get2d(0, key, idx), s.get2d(1, key, idx)], axis=1)


@pytest.mark.parametrize("lobe", ["conductor", "specular", "coat"])
@pytest.mark.parametrize("roughness", [0.224, 0.5, 1.0])          # 0.224: alpha = 0.05, near specular
@pytest.mark.parametrize("mu", [1.0, 0.6, 0.1])                   # 0.1: grazing
def test_sampler_matches_pdf(lobe, roughness, mu):
    check_sampler(lobe, wo_at(mu, N), roughness=roughness, weight=(1, 1, 1))


@pytest.mark.parametrize("lobe", ["conductor", "specular"])
@pytest.mark.parametrize("aspect", [3.0, 0.3])                    # stretched along the tangent, across it
@pytest.mark.parametrize("mu", [0.8, 0.2])
def test_anisotropic_sampler_matches_pdf(lobe, aspect, mu):
    """The stretched visible-normal sampler against the anisotropic D and Lambda that eval's pdf reads,
    from a viewer off both axes (azimuth 0.6 rad)."""
    s = np.sqrt(1 - mu * mu)
    wo = np.tile([s * np.cos(0.6), s * np.sin(0.6), mu], (N, 1))
    check_sampler(lobe, wo, roughness=0.5, aspect=aspect, weight=(1, 1, 1))


@pytest.mark.parametrize("roughness,aspect", [(0.3, 1.0), (0.6, 1.0), (1.0, 1.0), (0.5, 2.5)])
@pytest.mark.parametrize("mu", [0.9, 0.3])
def test_beckmann_sampler_matches_pdf(roughness, aspect, mu):
    """The Beckmann conductor's normals from D cos (Gaussian slopes) against the pdf eval reports."""
    s = np.sqrt(1 - mu * mu)
    wo = np.tile([s * np.cos(0.6), s * np.sin(0.6), mu], (N, 1))
    check_sampler("conductor", wo, roughness=roughness, aspect=aspect, beckmann=1.0, multiscatter=0.0,
                  weight=(1, 1, 1), f0=(1, 1, 1))


def test_beckmann_normals_are_normalised_and_lose_energy_to_single_scatter():
    """D cos integrates to 1 (its pdf is what the sampler draws), and a white Beckmann conductor
    reflects at most what it receives, less at high roughness (no multiscatter, as in Cycles)."""
    from ovtigre.core.kernel.closure.microfacet import beckmann_d
    n = 400
    c = (np.arange(n) + 0.5) / n
    p = (np.arange(2 * n) + 0.5) / (2 * n) * 2 * np.pi
    cc, pp = np.meshgrid(c, p, indexing="ij")
    ss = np.sqrt(1 - cc ** 2)
    for ax, ay in ((0.3, 0.3), (0.5, 0.2)):
        d = np.array([beckmann_d((x, y, z), ax, ay) for x, y, z in
                      zip((ss * np.cos(pp)).ravel(), (ss * np.sin(pp)).ravel(), cc.ravel(), strict=True)])
        assert abs((d * cc.ravel()).sum() * (1 / n) * (2 * np.pi / (2 * n)) - 1) < 0.01, (ax, ay)
    for roughness in (0.3, 0.9):
        wo = wo_at(0.7, N)
        bsdf = lobe_bsdf("conductor", wo, roughness=roughness, beckmann=1.0, multiscatter=0.0, weight=(1, 1, 1),
                         f0=(1, 1, 1))
        albedo = bsdf.sample(wo, uniforms(N, 13))[1][:, 0].mean()
        assert 0.5 < albedo <= 1.005, (roughness, albedo)
        if roughness > 0.5:
            assert albedo < 0.97


def test_anisotropy_swaps_with_the_tangent():
    """aspect a along the tangent is aspect 1 / a with the tangent turned a quarter turn: f and pdf at
    (wo, wi) equal those at both directions turned by 90 degrees about the normal."""
    n = 4000
    u = uniforms(2 * n, 11)

    def dirs(uu):
        s = np.sqrt(1 - uu[:, 0] ** 2)
        return np.stack([s * np.cos(2 * np.pi * uu[:, 1]), s * np.sin(2 * np.pi * uu[:, 1]), uu[:, 0]], -1)

    def quarter(d):
        return np.stack([-d[:, 1], d[:, 0], d[:, 2]], -1)

    wo, wi = dirs(u[:n]), dirs(u[n:])
    for lobe in ("conductor", "specular"):
        f, pdf = lobe_bsdf(lobe, wo, roughness=0.6, aspect=2.5, weight=(1, 1, 1)).eval(wo, wi)
        g, pdg = lobe_bsdf(lobe, wo, roughness=0.6, aspect=0.4, weight=(1, 1, 1)).eval(quarter(wo), quarter(wi))
        iso = lobe_bsdf(lobe, wo, roughness=0.6, weight=(1, 1, 1)).eval(wo, wi)[0]
        assert np.allclose(f, g, rtol=1e-9, atol=1e-12) and np.allclose(pdf, pdg, rtol=1e-9, atol=1e-12)
        assert np.abs(f - iso).max() > 0.05 * iso.max()        # the stretch changes the lobe


def check_sampler(lobe, wo, **params):
    bsdf = lobe_bsdf(lobe, wo, **params)
    wi, w, pdf, delta = bsdf.sample(wo, uniforms(N, 3))
    assert not delta.any() and np.all(np.isfinite(w)) and np.all(w >= 0)
    up = wi[:, 2] > 0
    nt, nphi = 10, 20
    ct = wi[up, 2]
    phi = np.arctan2(wi[up, 1], wi[up, 0]) % (2 * np.pi)
    hist, _, _ = np.histogram2d(ct, phi, bins=[np.linspace(0, 1, nt + 1), np.linspace(0, 2 * np.pi, nphi + 1)])
    # Expected counts: the pdf integrated over each (cos theta, phi) bin by a fine midpoint rule
    # (fine enough for the alpha = 0.05 peak, and an anisotropic lobe's sharper axis).
    aspect = params.get("aspect", 1.0)
    sharpest = params["roughness"] ** 2 * min(aspect, 1 / aspect)
    sc, sp = (128, 96) if sharpest < 0.12 else (32, 16)
    c = (np.arange(nt * sc) + 0.5) / (nt * sc)
    f = (np.arange(nphi * sp) + 0.5) / (nphi * sp) * 2 * np.pi
    cc, ff = np.meshgrid(c, f, indexing="ij")
    s = np.sqrt(1 - cc ** 2)
    dirs = np.stack([s * np.cos(ff), s * np.sin(ff), cc], -1).reshape(-1, 3)
    wo_d = np.tile(wo[0], (len(dirs), 1))
    dens = lobe_bsdf(lobe, wo_d, **params).eval(wo_d, dirs)[1].reshape(nt * sc, nphi * sp)
    cell = (1.0 / (nt * sc)) * (2 * np.pi / (nphi * sp))
    expected = dens.reshape(nt, sc, nphi, sp).sum(axis=(1, 3)) * cell * N
    _, _, pval = chi2_test(hist, expected)
    assert pval > 1e-4, pval
    # The sample weight is f cos / pdf: check it against eval / pdf at the sampled directions.
    f_eval = bsdf.eval(wo, wi)[0]
    ok = pdf > 0
    assert np.allclose(w[ok], f_eval[ok] / pdf[ok, None], rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("roughness", [0.1, 0.3, 0.6, 1.0])
@pytest.mark.parametrize("mu", [1.0, 0.5, 0.2])
def test_multiscatter_white_furnace(roughness, mu):
    """A conductor with F = 1 reflects all the energy: mean sample weight 1 within 1%."""
    wo = wo_at(mu, N)
    bsdf = lobe_bsdf("conductor", wo, roughness=roughness, weight=(1, 1, 1), f0=(1, 1, 1))
    _, w, _, _ = bsdf.sample(wo, uniforms(N, 4))
    assert abs(w[:, 0].mean() - 1.0) < 0.01, w[:, 0].mean()


def test_single_scatter_loss_at_alpha_one():
    """Independent estimate (uniform hemisphere, no VNDF) of the single-scatter albedo: ~0.31."""
    u = uniforms(N, 5)
    z = u[:, 0]
    r = np.sqrt(1 - z * z)
    wi = np.stack([r * np.cos(2 * np.pi * u[:, 1]), r * np.sin(2 * np.pi * u[:, 1]), z], -1)
    # alpha = 1: D = 1 / pi; Smith Lambda(wo = normal) = 0, Lambda(mu) = (1 / mu - 1) / 2.
    g2 = 1 / (1 + 0.5 * (1 / wi[:, 2] - 1))
    f_cos = (1 / np.pi) * g2 / 4.0                           # F = 1, wo = normal
    e = (f_cos * 2 * np.pi).mean()
    assert abs(e - 0.307) < 0.01, e
    assert abs(ggx_albedo(mf.AlbedoTable.table(), 1.0, 1.0) - e) < 0.01


def test_stored_albedo_table_matches_quadrature():
    t = mf.AlbedoTable.table()
    mu, r = mf.albedo_grid()
    for i, j in ((31, 31), (5, 20), (16, 3), (1, 28)):
        assert abs(t[i, j] - mf.single_scatter_albedo([mu[i]], [r[j] ** 2], n=64)[0]) < 2e-3


@pytest.mark.parametrize("ior", [1.02, 1.33, 1.5, 1.77, 2.42, 2.95])
def test_fresnel_blend_table_matches_quadrature(ior):
    """The stored Fresnel-blend curves, linear between IOR nodes, agree with the quadrature they
    replace at every roughness node within 5e-4: below that quadrature's own error at n = 96 (up to
    8e-4 against n = 384 at low roughness). IORs past the table's 3 are the quadrature's."""
    r, _ = mf.blend_table_grid()
    table = mf.FresnelBlendTable.curves(ior)
    assert table is not None
    quadrature = np.stack([mf.fresnel_blend_curve(float(x), ior)[1] for x in r])
    assert np.abs(table - quadrature).max() <= 5e-4, np.abs(table - quadrature).max()
    assert mf.FresnelBlendTable.curves(3.5) is None and mf.FresnelBlendTable.curves(0.9) is None
    np.testing.assert_array_equal(mf.fresnel_blend_curves(3.5)[4], mf.fresnel_blend_curve(0.25, 3.5)[1])


@pytest.mark.parametrize("mu", [0.9, 0.3])
def test_translucent_sampler_and_furnace(mu):
    """Lambertian transmission: the samples go below, cosine-distributed (chi^2 against the pdf eval
    reports), each of weight rho (a white one passes all it receives); eval is 0 above."""
    wo = wo_at(mu, N)
    bsdf = lobe_bsdf("translucent", wo, weight=(1, 1, 1))
    wi, w, pdf, delta = bsdf.sample(wo, uniforms(N, 12))
    assert not delta.any() and np.all(wi[:, 2] <= 0) and np.allclose(w, 1.0)
    nt, nphi = 10, 12
    hist, _, _ = np.histogram2d(-wi[:, 2], np.arctan2(wi[:, 1], wi[:, 0]) % (2 * np.pi),
                                bins=[np.linspace(0, 1, nt + 1), np.linspace(0, 2 * np.pi, nphi + 1)])
    edges = np.linspace(0, 1, nt + 1)
    expected = np.repeat(((edges[1:] ** 2 - edges[:-1] ** 2) / nphi * N)[:, None], nphi, axis=1)
    assert chi2_test(hist, expected)[2] > 1e-4
    f, p = bsdf.eval(wo, wi)
    assert np.allclose(p, -wi[:, 2] / np.pi) and np.allclose(f[:, 0], p)
    assert np.all(bsdf.eval(wo, wi * [1, 1, -1])[0] == 0)


def _off_axis(mu, n, azimuth=0.6):
    s = np.sqrt(1 - mu * mu)
    return np.tile([s * np.cos(azimuth), s * np.sin(azimuth), mu], (n, 1))


@pytest.mark.parametrize("roughness", [0.1, 0.5, 1.0])
@pytest.mark.parametrize("mu", [0.9, 0.4, 0.1])
def test_sheen_sampler_matches_pdf(roughness, mu):
    """The transformed-cosine sampler against the density eval reports (chi^2), from a viewer off
    both axes, so the lobe's frame turns with it."""
    check_sampler("sheen", _off_axis(mu, N), roughness=roughness, weight=(1, 1, 1))


@pytest.mark.parametrize("roughness", [0.25, 0.5, 0.75, 1.0])
@pytest.mark.parametrize("mu", [1.0, 0.5, 0.15])
def test_sheen_density_is_normalised_and_weighs_its_albedo(roughness, mu):
    """The LTC density integrates to 1 over the hemisphere (its samples all lie above), so f cos
    integrates to the fitted albedo: a midpoint quadrature of eval against the table's value."""
    from ovtigre.core.materials.sheen import ltc_table
    nt, nphi = 400, 200
    c = (np.arange(nt) + 0.5) / nt
    f = (np.arange(nphi) + 0.5) / nphi * 2 * np.pi
    cc, ff = np.meshgrid(c, f, indexing="ij")
    s = np.sqrt(1 - cc ** 2)
    dirs = np.stack([s * np.cos(ff), s * np.sin(ff), cc], -1).reshape(-1, 3)
    wo = _off_axis(mu, len(dirs))
    fr, pdf = lobe_bsdf("sheen", wo, roughness=roughness, weight=(1, 1, 1)).eval(wo, dirs)
    cell = (1.0 / nt) * (2 * np.pi / nphi)
    table = ltc_table()
    i, j = roughness * 31, mu * 31
    i0, j0 = min(int(i), 30), min(int(j), 30)
    ti, tj = i - i0, j - j0
    albedo = ((1 - ti) * ((1 - tj) * table[2, i0, j0] + tj * table[2, i0, j0 + 1])
              + ti * ((1 - tj) * table[2, i0 + 1, j0] + tj * table[2, i0 + 1, j0 + 1]))
    assert albedo > 0.0
    assert abs(pdf.sum() * cell - 1.0) < 5e-3, pdf.sum() * cell
    assert abs(fr[:, 0].sum() * cell - albedo) < 5e-3 * albedo, (fr[:, 0].sum() * cell, albedo)


@pytest.mark.parametrize("roughness", [0.5, 0.9])
@pytest.mark.parametrize("mu", [0.7, 0.25])
def test_principled_sheen_over_white_diffuse_conserves_energy(roughness, mu):
    """Cycles' layering: the sheen dims the base by its albedo, so white sheen over a white
    Lambertian base reflects everything (white furnace: mean sample weight 1), and a sheen that
    covers nothing (the Sheen BSDF) adds its albedo on top. (Each lobe's f cos is its albedo times
    its pdf and lobes are picked by albedo, so the weights are constant: the floor is round-off.)"""
    wo = _off_axis(mu, N)
    sheen = {"weight": (1, 1, 1), "roughness": roughness}
    layered = MaterialTable([Material("Velvet", diffuse=(1, 1, 1), lobes={"sheen": {**sheen, "cover": (1, 1, 1)}})])
    _, w, _, _ = layered.bsdf(np.zeros(N, int), wo).sample(wo, uniforms(N, 21))
    se = w[:, 0].std() / np.sqrt(N)
    assert abs(w[:, 0].mean() - 1.0) < max(4 * se, 1e-9), (w[:, 0].mean(), se)
    added = MaterialTable([Material("Added", diffuse=(1, 1, 1), lobes={"sheen": sheen})])
    _, w2, _, _ = added.bsdf(np.zeros(N, int), wo).sample(wo, uniforms(N, 22))
    _, ws, _, _ = lobe_bsdf("sheen", wo, **sheen).sample(wo, uniforms(N, 23))
    expected = 1.0 + ws[:, 0].mean()
    se2 = np.hypot(w2[:, 0].std(), ws[:, 0].std()) / np.sqrt(N)
    assert ws[:, 0].mean() > 0.01 and abs(w2[:, 0].mean() - expected) < max(4 * se2, 1e-9), (w2[:, 0].mean(), expected)


def test_reciprocity_and_non_negativity():
    n = 20000
    u = uniforms(2 * n, 6)
    def dirs(uu):
        z = uu[:, 0]
        s = np.sqrt(1 - z * z)
        return np.stack([s * np.cos(2 * np.pi * uu[:, 1]), s * np.sin(2 * np.pi * uu[:, 1]), z], -1)
    a, b = dirs(u[:n]), dirs(u[n:])
    for lobe, kw in (("conductor", {"f0": (0.8, 0.6, 0.3)}), ("specular", {}), ("diffuse", {}), ("coat", {}),
                     ("conductor", {"aspect": 2.0}), ("specular", {"aspect": 0.5})):
        # Cycles' energy compensation depends on wo only: it is left out (multiscatter 0).
        kw = dict(kw, weight=(0.9, 0.5, 0.2)) if lobe == "diffuse" else dict(kw, roughness=0.4, weight=(0.9, 0.5, 0.2),
                                                                              multiscatter=0.0)
        fab = lobe_bsdf(lobe, a, **kw).eval(a, b)[0] / b[:, 2:3]
        fba = lobe_bsdf(lobe, b, **kw).eval(b, a)[0] / a[:, 2:3]
        assert np.all(fab >= 0) and np.all(np.isfinite(fab)) and fab.max() > 0
        assert np.allclose(fab, fba, rtol=1e-6, atol=1e-12)


def test_specular_layer_over_white_diffuse_conserves_energy():
    """A white base under a clear dielectric coat: reflected energy ~1 at every angle, never more."""
    mat = Material("Layered", diffuse=(1, 1, 1), lobes={"specular": {"weight": (1, 1, 1), "roughness": 0.3,
                                                                     "eta": 1.5}})
    table = MaterialTable([mat])
    for mu in (1.0, 0.5, 0.15):
        wo = wo_at(mu, N)
        _, w, _, _ = table.bsdf(np.zeros(N, int), wo).sample(wo, uniforms(N, 7))
        assert 0.985 < w[:, 0].mean() < 1.01, (mu, w[:, 0].mean())


def test_coat_tint_and_amount_weight_the_layers_below():
    """What lies under the coat is (1 - amount) + amount (1 - E) tint^(1 / cos theta_t), E the coat's
    albedo estimate: a smooth coat's is the Fresnel term itself at mu, so the factor is closed form."""
    from ovtigre.core.kernel.closure.microfacet import fresnel_dielectric
    eta, amount, tint = 1.6, 0.7, np.array([0.9, 0.5, 0.1])
    mat = Material("Tinted", diffuse=(1, 1, 1), lobes={
        "coat": {"weight": (amount,) * 3, "roughness": 0.0, "eta": eta, "amount": amount, "tint": tuple(tint)},
        "conductor": {"weight": (1, 1, 1), "roughness": 0.3, "f0": (1, 1, 1)}})
    mu = np.array([1.0, 0.7, 0.4, 0.2])
    wo = np.stack([np.sqrt(1 - mu * mu), np.zeros(4), mu], -1)
    bsdf = MaterialTable([mat]).bsdf(np.zeros(4, int), wo)
    e = np.array([fresnel_dielectric(m, eta) for m in mu])
    depth = 1 / np.sqrt(1 - (1 - mu ** 2) / eta ** 2)
    expected = 1 - amount + amount * (1 - e)[:, None] * tint[None, :] ** depth[:, None]
    for lobe in ("diffuse", "conductor"):
        assert np.allclose(bsdf.lobe_weight(lobe), expected, rtol=2e-3), (lobe, bsdf.lobe_weight(lobe), expected)
    assert np.allclose(bsdf.lobe_weight("coat"), amount)


def test_mirror_is_a_delta():
    wo = wo_at(0.6, 4)
    bsdf = lobe_bsdf("conductor", wo, roughness=0.0, weight=(1, 1, 1), f0=(1, 1, 1))
    wi, w, pdf, delta = bsdf.sample(wo, uniforms(4, 1))
    assert delta.all() and np.allclose(wi, wo * [-1, -1, 1]) and np.allclose(w, 1.0)
    assert np.all(bsdf.eval(wo, wi)[0] == 0)


@pytest.mark.parametrize("roughness,beckmann", [(0.224, 0.0), (0.5, 0.0), (0.3, 1.0), (0.6, 1.0)])
@pytest.mark.parametrize("eta", [1.5, 1 / 1.5])                 # entering and leaving
@pytest.mark.parametrize("mu", [0.95, 0.3])
def test_glass_sampler_matches_pdf(roughness, beckmann, eta, mu):
    """GGX's visible normals and Beckmann's D cos, through reflection and refraction, against eval's pdf."""
    wo = wo_at(mu, N)
    bsdf = lobe_bsdf("glass", wo, roughness=roughness, weight=(1, 1, 1), eta=eta, beckmann=beckmann)
    wi, w, pdf, delta = bsdf.sample(wo, uniforms(N, 8))
    assert not delta.any() and np.all(np.isfinite(w)) and np.all(w >= 0)
    nt, nphi = 20, 16
    phi = np.arctan2(wi[:, 1], wi[:, 0]) % (2 * np.pi)
    hist, _, _ = np.histogram2d(wi[:, 2], phi, bins=[np.linspace(-1, 1, nt + 1), np.linspace(0, 2 * np.pi, nphi + 1)])
    sc, sp = (96, 64) if roughness < 0.3 else (24, 16)
    c = -1 + 2 * (np.arange(nt * sc) + 0.5) / (nt * sc)
    f = (np.arange(nphi * sp) + 0.5) / (nphi * sp) * 2 * np.pi
    cc, ff = np.meshgrid(c, f, indexing="ij")
    s = np.sqrt(1 - cc ** 2)
    dirs = np.stack([s * np.cos(ff), s * np.sin(ff), cc], -1).reshape(-1, 3)
    wo_d = wo_at(mu, len(dirs))
    dens = lobe_bsdf("glass", wo_d, roughness=roughness, weight=(1, 1, 1), eta=eta,
                     beckmann=beckmann).eval(wo_d, dirs)[1]
    dens = dens.reshape(nt * sc, nphi * sp)
    cell = (2.0 / (nt * sc)) * (2 * np.pi / (nphi * sp))
    expected = dens.reshape(nt, sc, nphi, sp).sum(axis=(1, 3)) * cell * N
    valid = w[:, 0] > 0                                       # samples the pdf accounts for
    hist_valid, _, _ = np.histogram2d(wi[valid, 2], phi[valid], bins=[np.linspace(-1, 1, nt + 1),
                                                                      np.linspace(0, 2 * np.pi, nphi + 1)])
    _, _, pval = chi2_test(hist_valid, expected)
    assert pval > 1e-4, pval
    ok = (pdf > 0) & valid
    assert np.allclose(w[ok], bsdf.eval(wo, wi)[0][ok] / pdf[ok, None], rtol=1e-5, atol=1e-9)


# One of each lobe as scenes set them: tinted, under a film (0.5 nm: its IOR fading), refracting only.
LOBE_CASES = [
    ("conductor", {"roughness": 0.4, "f0": (0.9, 0.7, 0.5), "f82": (0.8, 0.9, 1.0)}),
    ("conductor", {"roughness": 0.4, "f0": (0.9, 0.7, 0.5), "film_thickness": 350.0, "film_ior": 1.6}),
    ("specular", {"roughness": 0.4, "tint": (1.0, 0.7, 0.4)}),
    ("specular", {"roughness": 0.4, "film_thickness": 0.5, "film_ior": 1.6}),
    ("specular", {"roughness": 0.4, "tint": (1.0, 0.7, 0.4), "film_thickness": 350.0, "film_ior": 1.6}),
    ("glass", {"roughness": 0.5, "eta": 1.5}),
    ("glass", {"roughness": 0.5, "eta": 1 / 1.5}),
    ("glass", {"roughness": 0.5, "eta": 1.5, "refract_only": 1.0}),
    ("glass", {"roughness": 0.5, "eta": 1 / 1.5, "refract_only": 1.0}),
    ("glass", {"roughness": 0.5, "eta": 1.5, "film_thickness": 400.0, "film_ior": 1.33}),
    ("glass", {"roughness": 0.3, "eta": 1.0, "film_thickness": 500.0, "film_ior": 1.33}),     # a bubble
    ("glass", {"roughness": 0.4, "eta": 1.5, "beckmann": 1.0}),
    ("glass", {"roughness": 0.4, "eta": 1 / 1.5, "beckmann": 1.0}),
    ("glass", {"roughness": 0.4, "eta": 1.5, "beckmann": 1.0, "refract_only": 1.0}),
    ("glass", {"roughness": 0.4, "eta": 1.5, "f0_tint": (1.0, 0.4, 0.1)}),
    ("glass", {"roughness": 0.4, "eta": 1 / 1.5, "f0_tint": (1.0, 0.4, 0.1), "film_thickness": 300.0}),
    ("coat", {"roughness": 0.3}),
    ("sheen", {"roughness": 0.5}),
    ("translucent", {}),
]


@pytest.mark.parametrize("lobe,params", LOBE_CASES)
@pytest.mark.parametrize("mu", [0.8, 0.3])
def test_each_lobe_samples_what_it_evaluates(lobe, params, mu):
    """A sample's weight times its pdf is eval's f cos at its direction, and its pdf eval's: what
    BSDF samples carry is what light samples and MIS weigh (the Refraction BSDF has no Fresnel term,
    as in Cycles: its eval must not have one either)."""
    n = 4000
    wo = _off_axis(mu, n)
    bsdf = lobe_bsdf(lobe, wo, weight=(1, 1, 1), **params)
    wi, w, pdf, delta = bsdf.sample(wo, uniforms(n, 13))
    ok = (pdf > 0) & ~delta
    assert ok.sum() > 100        # few: refracting only from inside at 0.3 (mostly total reflection), a bubble
    f, pdf_eval = bsdf.eval(wo, wi)
    np.testing.assert_allclose(w[ok] * pdf[ok, None], f[ok], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(pdf_eval[ok], pdf[ok], rtol=1e-9)


@pytest.mark.parametrize("eta", [1.5, 1 / 1.5, 1.0])
def test_smooth_glass_conserves_energy_and_ior_one_is_invisible(eta):
    wo = wo_at(0.4, N)
    wi, w, pdf, delta = lobe_bsdf("glass", wo, roughness=0.0, weight=(1, 1, 1), eta=eta).sample(wo, uniforms(N, 9))
    assert delta.all() and np.allclose(w, 1.0)
    if eta == 1.0:
        assert np.allclose(wi, -wo)                           # straight through
    refracted = wi[:, 2] < 0
    f = fresnel_dielectric(0.4, eta)
    assert abs((~refracted).mean() - f) < 4 * np.sqrt(f * (1 - f) / N) + 1e-12


def _tinted_fresnel(mu, eta, tint):
    """Cycles' generalised Schlick with the real term: mix(F0 tint, 1, s), s = (F - F0) / (1 - F0)."""
    f0 = ((eta - 1) / (eta + 1)) ** 2
    s = (fresnel_dielectric(mu, eta) - f0) / (1 - f0)
    return np.clip(f0 * np.asarray(tint), 0, 1) * (1 - s) + s


def _film_fresnel(mu, eta, tint):
    from ovtigre.core.kernel.closure.thin_film import film_over_dielectric
    from ovtigre.core.materials.thin_film import colour_table
    f0 = ((eta - 1) / (eta + 1)) ** 2
    return np.array(film_over_dielectric(colour_table(), (450.0, 1.33), eta, tuple(f0 * np.asarray(tint)), mu))


@pytest.mark.parametrize("eta,tint,film,fresnel", [
    (1.5, (1.0, 0.4, 0.1), 0.0, _tinted_fresnel),        # Principled Specular Tint on its transmission
    (1.5, (1.0, 1.0, 1.0), 450.0, _film_fresnel),         # a thin film
    (1.5, (0.3, 0.6, 1.0), 450.0, _film_fresnel),         # a film scaled towards the tint
    (1.0, (1.0, 1.0, 1.0), 450.0, _film_fresnel),         # a soap bubble: straight through, reflecting the film
])
def test_coloured_glass_reflects_its_fresnel_colour_and_transmits_the_rest(eta, tint, film, fresnel):
    """Smooth white glass whose Fresnel term F is coloured: the reflected part's mean sample weight is
    F at the viewing angle and the refracted part's 1 - F per channel (the choice is binomial, by F's
    mean: within four standard errors)."""
    n, mu = 100_000, 0.6
    wo = wo_at(mu, n)
    bsdf = lobe_bsdf("glass", wo, roughness=0.0, weight=(1, 1, 1), eta=eta, f0_tint=tint, film_thickness=film,
                     film_ior=1.33)
    wi, w, pdf, delta = bsdf.sample(wo, uniforms(n, 14))
    assert delta.all() and (pdf > 0).all()
    reflected = wi[:, 2] > 0
    if eta == 1.0:
        np.testing.assert_allclose(wi[~reflected], -wo[~reflected])
    f = fresnel(mu, eta, tint)
    assert np.ptp(f) > 0.02                                          # coloured
    for part, expected in ((reflected, f), (~reflected, 1 - f)):
        got = (w * part[:, None]).mean(axis=0)
        se = (w * part[:, None]).std(axis=0) / np.sqrt(n)
        assert np.all(np.abs(got - expected) < 4 * se + 1e-12), (got, expected, se)
    p = f.mean()
    assert abs(reflected.mean() - p) < 4 * np.sqrt(p * (1 - p) / n)


@pytest.mark.parametrize("roughness", [0.3, 0.5])
def test_rough_glass_never_gains_energy(roughness):
    """Single-scatter rough dielectric: total weight <= 1 (within 3 SE), losing < 10% by r = 0.5."""
    wo = wo_at(0.7, N)
    _, w, _, _ = lobe_bsdf("glass", wo, roughness=roughness, weight=(1, 1, 1), eta=1.5).sample(wo, uniforms(N, 10))
    m, se = w[:, 0].mean(), w[:, 0].std() / np.sqrt(N)
    assert m <= 1 + 3 * se and m > 0.9, m


@pytest.mark.parametrize("mu", [0.18, 0.6])
def test_mixture_sampling_estimates_the_integral_of_eval(mu):
    """E[sample weight] = integral of f cos over the hemisphere, for a mixture whose lobes can
    return weight 0 for a valid direction (an F82 tint of 0 clips the Fresnel term to 0) and fail
    for invalid ones (reflections below the horizon). Independent estimate: uniform directions."""
    from ovtigre.core import warp
    mats = [Material("Edge", diffuse=(0.3, 0.3, 0.3),
                     lobes={"conductor": {"weight": (1, 1, 1), "roughness": 0.4, "f0": (0.04,) * 3,
                                          "f82": (0.0,) * 3}}),
            Material("Black", diffuse=(0, 0, 0),
                     lobes={"conductor": {"weight": (1, 1, 1), "roughness": 0.4, "f0": (0.04,) * 3,
                                          "f82": (0.0,) * 3}})]
    table = MaterialTable(mats)
    for mid in (0, 1):
        wo = wo_at(mu, N)
        bsdf = table.bsdf(np.full(N, mid), wo)
        _, w, _, _ = bsdf.sample(wo, uniforms(N, 11))
        wi = warp.uniform_sphere(uniforms(N, 12)[:, :2])
        wi[:, 2] = np.abs(wi[:, 2])
        f, _ = bsdf.eval(wo, wi)
        e = 2 * np.pi * f[:, 0]
        se = np.hypot(w[:, 0].std(), e.std()) / np.sqrt(N)
        assert abs(w[:, 0].mean() - e.mean()) <= 4 * se, (mid, w[:, 0].mean(), e.mean(), se)
