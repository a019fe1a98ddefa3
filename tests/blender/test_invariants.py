"""Invariants on every scene of the Blender test set: bugs one strategy has and another has not.

No reference is needed. For each scene in blender_scenes.SCENES:
* the estimators agree: MIS, lights-only and BSDF-only images are equal blockwise within noise
  (BSDF-only is left out where a delta light, which only a light sample can reach, is in the scene);
* mirroring changes nothing: the scene mirrored in x, with its camera mirrored to match, renders the
  left-right flip of the original image.
Each claim is the block z-test of the Cycles comparisons between two Ovtigre films with their own
variance estimates (random sampler, independent seeds).
"""
import numpy as np
import pytest

pytestmark = pytest.mark.blender

SAMPLES = 64
SCENE_NAMES = ["cornell", "cornell_emissive", "sun_plane", "uniform_world", "depth_of_field", "orthographic",
               "instances", "glossy_spheres", "low_poly_gloss", "principled_spheres", "glass_spheres", "point_lights",
               "spot_lights", "emissive_sphere_wall", "ceiling_panel", "mirrored_glass_cylinder",
               "principled_cube", "transparent_film", "disk_lamps", "image_textures", "procedural_textures",
               "bumped_spheres", "node_zoo", "rough_diffuse", "hdri_spheres", "camera_backdrop",
               "noise_textures", "window_room", "lamp_room", "lamp_options", "world_visibility", "light_path_rays",
               "lamp_visibility", "transparent_glass", "transparent_cards",
               "shadowless_sphere", "mesh_attributes", "coated_spheres", "textured_emission", "object_info",
               "lamp_nodes", "anisotropic_spheres", "camera_spaces", "light_groups", "translucent_leaves",
               "holdout_matte", "object_visibility", "beckmann_spheres", "coated_emitters", "sheen_fabrics",
               "coat_normals", "thin_films", "filmed_glass", "beckmann_glass",
               "specular_tints", "sky_noon", "sky_low_sun", "sky_hosek", "sky_preetham",
               "emitter_visibility", "camera_lamps", "lamp_textures"]
# Scenes whose strategies differ by Cycles' own definition, left out of the estimators' agreement
# (the mirror check still runs): a light sample of a world invisible to glossy rays leaves the glossy
# lobes out of its evaluation, while a BSDF ray is judged by the lobe that sampled it and carries the
# whole mixture's weight, so a diffuse-sampled ray off a coated surface still sees the world (and a
# lamp invisible to glossy rays still lights the coat through it). Likewise a shader that is
# transparent to shadow rays only (Is Shadow Ray) is a different surface to each strategy, and so is
# an object whose Shadow visibility is off (a shadow ray passes it, a diffuse ray does not).
STRATEGY_DEPENDENT = {"world_visibility", "lamp_visibility", "shadowless_sphere", "object_visibility",
                      "emitter_visibility"}
# Scenes textured in the camera's own coordinates (Camera, Window, Camera Data), left out of the mirror
# check: the mirrored camera's x axis is reversed, so such a texture is not mirrored with the scene.
MIRROR_DEPENDENT = {"camera_spaces"}


_RENDERS = {}


def _render(name, seed, mode="MIS", mirrored=False, samples=SAMPLES):
    """(image, variance of the mean, scene has delta lights) of one Ovtigre render, cached per call."""
    key = (name, seed, mode, mirrored, samples)
    if key not in _RENDERS:
        import tempfile
        from pathlib import Path

        from ovtigre.addon import engine
        from ovtigre.core import read_exr_rgb
        from ovtigre.testkit import blender_scenes as bs
        scene = bs.SCENES[name]()
        if mirrored:
            bs.mirror_x(scene)
        bs.configure_ovtigre(scene, samples, seed)
        scene.ovtigre.light_sampling = mode
        with tempfile.TemporaryDirectory() as d:
            img = read_exr_rgb(bs.render_exr(scene, Path(d) / "image.exr"))
        _RENDERS[key] = (img, engine.last_result().film.variance_of_mean(), bs.has_delta_lights(scene))
    return _RENDERS[key]


class Agreement:
    """Two independent renders of one image agree: an 8x8-block z-test and the image mean's z.

    Blocks are larger than in the Cycles tests and only blocks that both renders resolve enter the
    block test: relative standard error at most 1/4 (about 16 effective samples), because BSDF-only
    sampling of a small lamp finds it in few samples per block, where a block's own variance estimate
    is unreliable (or 0, when no sample hit). Of those blocks at most 3% may lie beyond 4 sigma, and
    they must be at least half of the image. The image mean must agree within 4 standard errors per
    channel; it sees what the skipped blocks would hide."""

    def __init__(self, a, b, block=8, max_relative_se=0.25, min_resolved=0.5):
        from ovtigre.core.metrics import block_means, block_var
        means = [block_means(x[0], block) for x in (a, b)]
        variances = [block_var(x[1], block) for x in (a, b)]
        resolved = np.ones(means[0].shape[:2], bool)
        for m, v in zip(means, variances, strict=True):
            resolved &= ((m > 0) & (np.sqrt(v) <= max_relative_se * m)).all(axis=-1)
        z = (means[0] - means[1]) / np.sqrt(np.maximum(variances[0] + variances[1], 1e-30))
        self.z = z
        self.resolved = float(resolved.mean())
        self.min_resolved = min_resolved
        self.pass_fraction = float((np.abs(z[resolved]) <= 4.0).all(axis=-1).mean()) if resolved.any() else 1.0
        n = a[0].shape[0] * a[0].shape[1]
        diff = a[0].reshape(-1, 3).mean(0) - b[0].reshape(-1, 3).mean(0)
        se = np.sqrt(a[1].reshape(-1, 3).sum(0) + b[1].reshape(-1, 3).sum(0)) / n
        self.mean_z = diff / np.maximum(se, 1e-12 * np.abs(b[0]).mean())

    @property
    def passed(self):
        return (self.resolved >= self.min_resolved and self.pass_fraction >= 0.97
                and bool(np.all(np.abs(self.mean_z) <= 4.0)))

    def __str__(self):
        return (f"{100 * self.pass_fraction:.1f}% of the resolved blocks ({100 * self.resolved:.0f}% of all) "
                f"within 4 sigma, worst |z| {np.abs(self.z).max():.1f}; "
                f"image-mean z {np.array2string(self.mean_z, precision=2)}")


def test_the_invariants_cover_every_scene():
    from ovtigre.testkit import blender_scenes as bs
    assert sorted(SCENE_NAMES) == sorted(n for n in bs.SCENES if n not in bs.CLAMPS and n not in bs.BOUNCES)


@pytest.mark.parametrize("name", SCENE_NAMES)
def test_estimators_agree(bpy_module, name):
    """Each single strategy is heavy-tailed where the other one is needed (lights only: highlights of
    glossy lobes and light through glass; BSDF only: small lamps), so each takes 4 x the samples."""
    if name in STRATEGY_DEPENDENT:
        pytest.skip("the strategies differ by Cycles' definition of ray visibility")
    mis = _render(name, 11, "MIS")
    lights = _render(name, 12, "LIGHTS", samples=4 * SAMPLES)
    t = Agreement(lights, mis)
    assert t.passed, f"{name}, lights only vs MIS: {t}"
    if not mis[2]:
        t = Agreement(_render(name, 13, "BSDF", samples=4 * SAMPLES), mis, max_relative_se=0.1, min_resolved=0.0)
        assert t.passed, f"{name}, BSDF only vs MIS: {t}"


@pytest.mark.parametrize("name", SCENE_NAMES)
def test_mirrored_scene_renders_the_mirrored_image(bpy_module, name):
    if name in MIRROR_DEPENDENT:
        pytest.skip("textured in camera coordinates, which the mirror reverses")
    img, var, _ = _render(name, 11)
    m_img, m_var, _ = _render(name, 22, mirrored=True)
    t = Agreement((m_img[:, ::-1], m_var[:, ::-1]), (img, var))
    assert t.passed, f"{name} mirrored: {t}"


def test_the_mirror_check_can_fail(bpy_module):
    """A mirrored scene whose image is not flipped back differs (the check sees left from right)."""
    img, var, _ = _render("cornell", 11)
    m_img, m_var, _ = _render("cornell", 22, mirrored=True)
    assert not Agreement((m_img, m_var), (img, var)).passed


def _panel_at(gap, brighter=1.0):
    def move(scene):
        import bpy
        panel = bpy.data.objects["Panel"]
        panel.location.z += 0.05 - gap                  # ceiling_panel hangs its panel 5 cm below the ceiling
        panel.data.materials[0].node_tree.nodes["Emission"].inputs["Strength"].default_value *= brighter
    return move


def _image_mean(name, seed, adjust, samples=4 * SAMPLES):
    import tempfile
    from pathlib import Path

    from ovtigre.addon import engine
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.SCENES[name]()
    adjust(scene)
    bs.configure_ovtigre(scene, samples, seed)
    with tempfile.TemporaryDirectory() as d:
        img = read_exr_rgb(bs.render_exr(scene, Path(d) / "image.exr"))
    n = img.shape[0] * img.shape[1]
    variance = engine.last_result().film.variance_of_mean()
    return img.reshape(-1, 3).sum(1).mean(), np.sqrt(variance.reshape(-1, 3).sum(1).sum()) / n


def _second_difference(means):
    (a, sa), (b, sb), (c, sc) = means
    return (a - 2 * b + c) / np.sqrt(sa ** 2 + 4 * sb ** 2 + sc ** 2)


def test_moving_a_lamp_by_a_centimetre_changes_the_image_smoothly(bpy_module):
    """The ceiling panel 4, 5 and 6 cm below the ceiling: the image mean is a smooth function of the
    gap, so its second difference is 0 within noise (a step, such as shadow rays that start failing at
    some distance, is not). Control: the same test sees a 6% step in the panel's power."""
    means = [_image_mean("ceiling_panel", 31 + i, _panel_at(gap)) for i, gap in enumerate((0.04, 0.05, 0.06))]
    assert abs(_second_difference(means)) <= 4.0, means
    stepped = means[:2] + [_image_mean("ceiling_panel", 33, _panel_at(0.06, brighter=1.06))]
    assert abs(_second_difference(stepped)) > 4.0, stepped
