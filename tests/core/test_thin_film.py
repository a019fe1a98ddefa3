"""Thin-film interference (closure/thin_film.py) against closed forms: the Fourier-space series
against the textbook Airy reflectance integrated over the CIE matching functions, a film that
vanishes optically (its IOR the air's or the base's) against the bare Fresnel term, and the film's
reach into what the lobes scatter (filmed glass: test_materials)."""
import numpy as np
import pytest

from ovtigre.core.colorimetry import XYZ_TO_REC709
from ovtigre.core.kernel.closure.conductor import conductor_fresnel
from ovtigre.core.kernel.closure.microfacet import fresnel_dielectric
from ovtigre.core.kernel.closure.thin_film import iridescence
from ovtigre.core.kernel.shader import spectral
from ovtigre.core.materials import Material, MaterialTable
from ovtigre.core.materials.thin_film import colour_table

TABLE = colour_table()
WAVELENGTHS = 380.0 + 5.0 * np.arange(len(spectral._CIE_XYZ))
RGB_MATCHING = np.asarray(spectral._CIE_XYZ) @ np.array(XYZ_TO_REC709).T    # (wavelengths, 3)


def airy_reflectance(thickness, film_ior, base_ior, cos_1):
    """The unpolarised reflectance of a film on a dielectric at each wavelength, from the amplitude
    sum r = (r12 + r23 e^{i delta}) / (1 + r12 r23 e^{i delta}), delta = 2 pi 2 n_f d cos theta_2 / lambda."""
    sin_1 = np.sqrt(1.0 - cos_1 * cos_1)
    cos_2 = np.sqrt(1.0 - (sin_1 / film_ior) ** 2)
    cos_3 = np.sqrt(1.0 - (sin_1 / base_ior) ** 2 + 0j)
    phase = np.exp(1j * 4.0 * np.pi * film_ior * thickness * cos_2 / WAVELENGTHS)
    amplitudes = (((cos_1 - film_ior * cos_2) / (cos_1 + film_ior * cos_2),
                   (film_ior * cos_2 - base_ior * cos_3) / (film_ior * cos_2 + base_ior * cos_3)),
                  ((film_ior * cos_1 - cos_2) / (film_ior * cos_1 + cos_2),
                   (base_ior * cos_2 - film_ior * cos_3) / (base_ior * cos_2 + film_ior * cos_3)))
    return sum(0.5 * np.abs((r12 + r23 * phase) / (1.0 + r12 * r23 * phase)) ** 2 for r12, r23 in amplitudes)


def spectral_colour(reflectance):
    """The colour of a reflectance spectrum, each channel normalised so that a flat spectrum keeps its value."""
    return (reflectance[:, None] * RGB_MATCHING).sum(axis=0) / RGB_MATCHING.sum(axis=0)


# (thickness nm, film IOR, base IOR, cos theta): soap on glass, oil on water, a film denser than its
# base, a film over air (a bubble's wall seen from outside), grazing light, a thin dense film, a thick
# one (its colours wash out towards the incoherent sum).
FILMS = [(300, 1.33, 1.5, 1.0), (500, 1.33, 1.5, 0.6), (250, 1.8, 1.5, 0.9), (800, 1.45, 1.0, 0.8),
         (400, 1.3, 2.0, 0.3), (120, 2.0, 1.5, 1.0), (1500, 1.5, 1.2, 0.7)]


@pytest.mark.parametrize("thickness,film_ior,base_ior,cos", FILMS)
def test_interference_matches_the_airy_sum_over_the_matching_functions(thickness, film_ior, base_ior, cos):
    """The series over path differences (three terms, the matching functions' transforms from the
    table) against brute-force spectral integration of the exact Airy reflectance at 5 nm steps. The
    differences allowed are the series' cut (the fourth term is (R12 R23)^2 small) and the two
    matching-function tables' sampling; a sign error in a phase, a wrong path difference or a
    mis-scaled table is off by ten times more."""
    ours = np.array([iridescence(TABLE, ch, (float(thickness), film_ior), cos, base_ior, 0.0, 0.0, False)
                     for ch in range(3)])
    reference = spectral_colour(airy_reflectance(thickness, film_ior, base_ior, cos))
    np.testing.assert_allclose(ours, reference, atol=1.5e-3)
    # Each case is ten tolerances from the bare base: the test sees the film.
    assert np.abs(reference - fresnel_dielectric(cos, base_ior)).max() > 0.015


@pytest.mark.parametrize("cos", [1.0, 0.7, 0.2])
@pytest.mark.parametrize("thickness", [50.0, 400.0])
def test_a_film_of_the_bases_or_the_airs_index_is_no_film(cos, thickness):
    """A film of the base's IOR or of IOR 1 has no inner interface: the reflectance is the bare
    dielectric's at every thickness, and the bare F82 metal's (conductor.py's Fresnel) over a metal,
    whose n and k Gulbrandsen's mapping takes from F0 and F(1/7)."""
    for ch in range(3):
        for film_ior in (1.5, 1.0):
            got = iridescence(TABLE, ch, (thickness, film_ior), cos, 1.5, 0.0, 0.0, False)
            assert got == pytest.approx(fresnel_dielectric(cos, 1.5), abs=1e-9)
    f0, tint = (0.9, 0.6, 0.3), (0.8, 1.0, 0.5)
    with_film = conductor_fresnel(f0, tint, 1.0, cos, (thickness, 1.0), TABLE)
    np.testing.assert_allclose(with_film, conductor_fresnel(f0, tint, 1.0, cos, (0.0, 1.0), TABLE), atol=1e-6)


@pytest.mark.parametrize("lobe", ["conductor", "specular"])
def test_a_film_colours_the_lobes_albedo(lobe):
    """The mean sample weight (the lobe's albedo from wo) under 350 nm of film against the bare
    lobe's: the film reaches what the lobes scatter (samples against eval: test_materials)."""
    params = {"weight": (1, 1, 1), "roughness": 0.4, "film_ior": 1.6}
    if lobe == "conductor":
        params["f0"] = (0.9, 0.7, 0.5)
    mats = [Material(f"{t} nm", diffuse=(0, 0, 0), lobes={lobe: {**params, "film_thickness": t}}) for t in (350.0, 0.0)]
    n, rng = 20000, np.random.default_rng(3)
    wo = np.tile([0.6, 0.0, 0.8], (n, 1))
    table = MaterialTable(mats)
    albedo = [table.bsdf(np.full(n, m), wo).sample(wo, rng.random((n, 3)))[1].mean(axis=0) for m in (0, 1)]
    assert np.abs(albedo[0] - albedo[1]).max() > 0.02

