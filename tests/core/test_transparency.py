"""Transparent surfaces (Transparent BSDF, Principled Alpha; core/kernel/integrator/transparency.py),
against closed forms.

Scenes: an orthographic camera looking down at a white ground lit by a sun straight above (or by
a uniform world), with cards of transparency T over part of it. A camera ray through k cards carries
T^k, and so does the shadow ray back up through them: the ground under them is rho E / pi T^(2k).
Pure transparency has no randomness (the pass is certain), so those pixels are exact; a card that
is partly diffuse is a mixture, tested within standard errors.
"""
import numpy as np
import pytest

from ovtigre.core import Camera, Material, RenderSettings, Scene, SunLight, render
from ovtigre.testkit.shapes import merge, quad

RES = 16
RHO, E = 0.5, 3.0
T = np.array([0.9, 0.6, 0.3])
LIT = RHO * E / np.pi


def _scene(cards, card=None, world=(0.0, 0.0, 0.0), sun=True):
    """The ground z = 0 over [-1, 1]^2, and ``cards`` cards over its left half (x < 0) at z = 1, 1.1, ..."""
    parts = [quad((0, 0, 0), (4, 0, 0), (0, 4, 0))]
    parts += [quad((-1.0, 0, 1 + 0.1 * i), (2, 0, 0), (0, 4, 0)) for i in range(cards)]
    v, t = merge(*parts)
    ids = np.array([0, 0] + [1, 1] * cards)
    card = card or Material("Card", diffuse=(0.0,) * 3, lobes={"transparent": {"weight": tuple(T)}})
    cam = np.eye(4)
    cam[:3, 3] = (0, 0, 5)
    return Scene(v, t, material_ids=ids, materials=[Material("Ground", diffuse=(RHO,) * 3), card],
                 lights=[SunLight((0, 0, -1), (E,) * 3)] if sun else [], world=world,
                 camera=Camera(cam, projection="ORTHO", ortho_scale=2.0))


def _halves(film):
    img = film.mean()
    x = (np.arange(RES) + 0.5) / RES * 2 - 1
    left, right = x < -2 / RES, x > 2 / RES          # off the filter's reach of the cards' edge
    return img[:, left], img[:, right]


@pytest.mark.parametrize("mode", ["MIS", "LIGHTS"])
def test_light_through_transparent_cards_is_their_transparency_squared_per_card(mode):
    for cards in (1, 2):
        film = render(_scene(cards), RenderSettings(samples=4, light_sampling=mode, max_bounces=2), RES, RES)
        under, beside = _halves(film)
        assert np.allclose(beside, LIT, rtol=1e-6)
        assert np.allclose(under, LIT * T ** (2 * cards), rtol=1e-6), (cards, under.mean(axis=(0, 1)))


def test_transparent_max_bounces_is_cycles_limit_for_paths_and_shadow_rays():
    """Two cards: the path passes through 2 and its shadow ray 2 more. Cycles' rule: 4 allowed is the
    full answer; at 3 the shadow ray's second card is opaque; at 2 the ground (the surface after
    the last allowed pass) ends the path; at 1 the second card does."""
    expected = {4: LIT * T ** 4, 3: 0.0 * T, 2: 0.0 * T, 1: 0.0 * T}
    for limit, value in expected.items():
        film = render(_scene(2), RenderSettings(samples=2, transparent_max_bounces=limit), RES, RES)
        under, beside = _halves(film)
        assert np.allclose(under, value, rtol=1e-6, atol=1e-12), (limit, under.mean(axis=(0, 1)))
        assert np.allclose(beside, LIT, rtol=1e-6)


def test_the_world_seen_through_a_card_and_its_alpha():
    """A card in front of a uniform world (no ground below it: the camera looks up through it):
    colour T Lw; with Film > Transparent the world is transparent and alpha is 1 - avg(T)."""
    lw = np.array([0.2, 0.5, 1.0])
    v, t = quad((0, 0, 1), (4, 0, 0), (0, 4, 0))
    cam = np.eye(4)
    cam[:3, 3] = (0, 0, 5)
    scene = Scene(v, t, materials=[Material("Card", diffuse=(0.0,) * 3, lobes={"transparent": {"weight": tuple(T)}})],
                  world=lw, camera=Camera(cam, projection="ORTHO", ortho_scale=2.0))
    film = render(scene, RenderSettings(samples=2), 8, 8)
    assert np.allclose(film.mean(), T * lw, rtol=1e-6)
    clear = render(scene, RenderSettings(samples=2, film_transparent=True), 8, 8)
    assert np.allclose(clear.mean(), 0.0) and np.allclose(clear.alpha(), 1.0 - T.mean(), rtol=1e-6)


def _card_alone(card, world, **kw):
    """A card z = 1 filling the view, nothing else, under a uniform world."""
    v, t = quad((0, 0, 1), (4, 0, 0), (0, 4, 0))
    cam = np.eye(4)
    cam[:3, 3] = (0, 0, 5)
    return Scene(v, t, materials=[card], world=world, camera=Camera(cam, projection="ORTHO", ortho_scale=2.0))


@pytest.mark.parametrize("mode", ["MIS", "LIGHTS", "BSDF"])
def test_a_half_transparent_diffuse_card_under_a_uniform_world(mode):
    """A card of diffuse weight a and transparency T alone under a uniform world Lw: from above, it
    reflects a Lw (its upper hemisphere is all world) and shows T Lw through. The path picks one of
    the two at random (transparency.pass_probability), so this is a z-test of the image mean."""
    a = 0.3
    lw = np.array([1.0, 0.5, 0.25])
    card = Material("Card", diffuse=(a,) * 3, lobes={"transparent": {"weight": tuple(T)}})
    spp = 64
    f = render(_card_alone(card, lw), RenderSettings(samples=spp, seed=5, light_sampling=mode, sampler="random"),
               RES, RES)
    img, var = f.mean(), f.variance_of_mean()
    n = RES * RES
    z = (img.mean(axis=(0, 1)) - (a + T) * lw) / np.sqrt(var.sum(axis=(0, 1)) / n ** 2)
    assert np.all(np.abs(z) < 4.0), z
    wrong = (img.mean(axis=(0, 1)) - (a + T * T) * lw) / np.sqrt(var.sum(axis=(0, 1)) / n ** 2)
    assert np.any(np.abs(wrong) > 4.0), wrong                  # the claim can fail



def test_a_textured_surface_is_shadowed_by_an_opaque_card_in_a_scene_with_transparency():
    """Shadow rays from a surface whose program runs per hit look the surfaces they cross up in the
    scene's closure table (not the vertex's one-row scratch). A slanted sun casts the shadows of two
    cards outside the view onto the textured ground: behind the opaque card it is black, behind the
    transparent one rho(x) E cos / pi T. The ground's albedo is rho (1 + x) / 2, from its position."""
    from ovtigre.core.kernel.closure.layout import COLUMNS
    from ovtigre.core.kernel.shader import ops as O
    from ovtigre.core.shader import ProgramBuilder, ShaderLibrary
    b = ProgramBuilder(ShaderLibrary())
    x = b.context(O.CTX_P, 3)
    albedo = b.math("MULTIPLY", b.math("ADD", x, b.const(1.0)), b.const(RHO / 2))
    b.lobe(1, COLUMNS["diffuse"]["weight"], [(b.block([(albedo, 1)] * 3), 3), (b.const(0.0), 1),
                                            (b.block([(albedo, 1)] * 3), 3)], b.const(1.0))
    ground = Material.from_program("Ramp", b.build())
    parts = [quad((0, 0, 0), (4, 0, 0), (0, 4, 0)),
             quad((-0.5, 3.6, 1.0), (1, 0, 0), (0, 5, 0)),        # opaque, shading -1 < x < 0
             quad((0.5, 3.6, 1.1), (1, 0, 0), (0, 5, 0))]         # transparent, shading 0 < x < 1
    v, t = merge(*parts)
    cam = np.eye(4)
    cam[:3, 3] = (0, 0, 5)
    scene = Scene(v, t, material_ids=np.array([0, 0, 1, 1, 2, 2]),
                  materials=[ground, Material("Opaque", diffuse=(0.5,) * 3),
                             Material("Card", diffuse=(0.0,) * 3, lobes={"transparent": {"weight": tuple(T)}})],
                  lights=[SunLight((0, -3, -1), (E,) * 3)], camera=Camera(cam, projection="ORTHO", ortho_scale=2.0))
    film = render(scene, RenderSettings(samples=4, max_bounces=0, filter_type="BOX", filter_width=0.01), RES, RES)
    img = film.mean()
    px = (np.arange(RES) + 0.5) / RES * 2 - 1
    left, right = px < -2 / RES, px > 2 / RES
    assert np.allclose(img[:, left], 0.0, atol=1e-12), img[:, left].max()
    expected = (E / np.pi / np.sqrt(10)) * (RHO * (1 + px[right]) / 2)[None, :, None] * T[None, None, :]
    assert np.allclose(img[:, right], expected, rtol=1e-4), (img[:, right][0], expected[0])    # float32 hit points
