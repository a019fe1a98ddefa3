"""Ovtigre against converged Cycles references (make references), through Blender.

Claim: each 4x4 block mean of Ovtigre's image equals Cycles' within noise.
Both sides are rendered with two seeds. Ours uses independent random numbers
so each film's sum of squares estimates the variance of its mean honestly;
the reference's variance comes from the difference of its two halves. With
z = (ours - ref) / sqrt(var_ours + var_ref), at least 98% of the 144 blocks
must have |z| <= 4 (at most 2 outliers; under the null hypothesis even 1 is
unlikely), and the image mean must agree within 1.5% per channel.
"""
import json
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.blender

REFS = Path(__file__).resolve().parents[2] / "references"
SAMPLES = 128
# Scenes whose light reaches diffuse surfaces off sharp glossy spheres or through glass (caustic
# paths only BSDF sampling finds): their estimator is heavy-tailed, and at 128 spp a block's
# variance estimate misses the rare bright paths (ours comes out low beyond 4 sigma in 3-7 blocks of
# 144; across 12 seeds the mean agrees). 512 spp brings every seed pair tried within the rule.
CAUSTIC_SAMPLES = 512
CAUSTICS = {"glossy_spheres", "mirrored_glass_cylinder", "transparent_film", "coated_spheres", "glass_spheres",
            "coat_normals", "filmed_glass", "beckmann_glass", "specular_tints"}


def _render_ours(bpy_module, name, tmp_path, seed, tweak=None, samples=None):
    """The written EXR's Combined image and the film's per-pixel variance of the mean."""
    from ovtigre.addon import engine
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.SCENES[name]()
    if tweak:
        tweak(scene)
    bs.configure_ovtigre(scene, samples or (CAUSTIC_SAMPLES if name in CAUSTICS else SAMPLES), seed)
    img = read_exr_rgb(bs.render_exr(scene, tmp_path / f"{name}_{seed}.exr"))
    return img, engine.last_result().film.variance_of_mean()


def compare(bpy_module, name, tmp_path, tweak=None, samples=None, block=4):
    """Two seeds of ours (variance from each film's sum of squares, 128 dof per pixel)
    against the two Cycles halves (variance from their difference), in block x block means."""
    from ovtigre.core import read_exr_rgb
    from ovtigre.core.metrics import block_ztest, two_seed_variance
    a, va = _render_ours(bpy_module, name, tmp_path, 1, tweak, samples)
    b, vb = _render_ours(bpy_module, name, tmp_path, 2, tweak, samples)
    ra, rb = read_exr_rgb(REFS / f"{name}_a.exr"), read_exr_rgb(REFS / f"{name}_b.exr")
    return block_ztest(0.5 * (a + b), 0.25 * (va + vb), 0.5 * (ra + rb), two_seed_variance(ra, rb), b=block)


def test_references_are_recorded():
    manifest = json.loads((REFS / "manifest.json").read_text())
    from ovtigre.testkit import blender_scenes as bs
    for name in bs.SCENES:
        entry = manifest["scenes"][name]
        assert entry["engine"] == "CYCLES" and entry["adaptive"] is False and entry["denoise"] is False
        assert (REFS / f"{name}_a.exr").exists() and (REFS / f"{name}_b.exr").exists()


COMPARED = ["cornell", "cornell_emissive", "sun_plane", "uniform_world", "depth_of_field", "orthographic",
            "instances", "glossy_spheres", "low_poly_gloss", "principled_spheres", "point_lights", "spot_lights",
            "emissive_sphere_wall", "ceiling_panel", "mirrored_glass_cylinder", "principled_cube",
            "transparent_film", "disk_lamps", "image_textures", "procedural_textures", "bumped_spheres", "node_zoo",
            "rough_diffuse", "hdri_spheres", "camera_backdrop",
               "noise_textures", "window_room", "lamp_room", "lamp_options", "world_visibility", "light_path_rays",
               "lamp_visibility", "transparent_glass", "transparent_cards",
               "shadowless_sphere", "mesh_attributes", "coated_spheres", "textured_emission", "object_info",
               "lamp_nodes", "anisotropic_spheres", "camera_spaces", "light_groups", "translucent_leaves",
               "holdout_matte", "object_visibility", "beckmann_spheres", "coated_emitters", "sheen_fabrics",
               "coat_normals", "thin_films", "filmed_glass", "beckmann_glass",
               "specular_tints", "sky_noon", "sky_low_sun", "sky_hosek", "sky_preetham",
               "emitter_visibility", "camera_lamps", "lamp_textures"]


@pytest.mark.parametrize("name", COMPARED)
def test_matches_cycles(bpy_module, name, tmp_path):
    t = compare(bpy_module, name, tmp_path)
    assert t.passed(min_fraction=0.98, mean_tolerance=0.015), f"{name}: {t}"


def test_glossy_rims_of_coarse_smooth_meshes_match_cycles(bpy_module, tmp_path):
    """Where a coarse mesh's smooth normal would mirror the view below the facet (the low-poly spheres'
    rims), the glossy lobes shade on a normal lifted just enough, as Cycles' do. The rims are a pixel
    or two wide, so this compares 2 x 2 blocks at 1024 spp (a world-lit scene: no caustics, no heavy
    tails), and every block must lie within 5 sigma (under the null, all 1,728 channel-blocks do so
    with probability 0.999). Without the lift the rims came out dark, up to 14 sigma."""
    t = compare(bpy_module, "low_poly_gloss", tmp_path, samples=1024, block=2)
    assert np.abs(t.z).max() <= 5.0, f"low_poly_gloss: {t}"


def test_light_group_passes_match_cycles(bpy_module, tmp_path):
    """Each light group's pass (Cycles' Combined_<group>) against Cycles' own. A pass keeps no sum of
    squares: ours is 8 seeds of 32 samples, the variance of their mean from their spread (7 degrees of
    freedom a pixel); the reference's from its two halves. As for Combined, differences below 0.1% of
    the image's mean are not resolved: a pass is a part of that image (the rim lamp's light reaches
    the dim corners by rare paths, which 32 samples see too seldom to estimate their spread)."""
    from ovtigre.addon import engine
    from ovtigre.core import read_exr_rgb
    from ovtigre.core.imageio import read_exr_pass
    from ovtigre.core.metrics import block_ztest, two_seed_variance
    from ovtigre.testkit import blender_scenes as bs
    films = []
    for seed in range(1, 9):
        scene = bs.SCENES["light_groups"]()
        bs.configure_ovtigre(scene, SAMPLES // 4, seed)
        bs.render_exr(scene, tmp_path / f"light_groups_{seed}.exr")
        films.append(engine.last_result().film)
    assert films[0].light_groups == ("key", "rim", "ambient", "spare")
    image_mean = np.mean([read_exr_rgb(REFS / f"light_groups_{half}.exr").mean() for half in "ab"])
    for g, group in enumerate(films[0].light_groups):
        seeds = np.stack([f.light_group(g) for f in films])
        ra, rb = (read_exr_pass(REFS / f"light_groups_{half}.exr", f"Combined_{group}") for half in "ab")
        if group == "spare":
            assert seeds.max() == 0.0 and ra.max() == 0.0
            continue
        ref = 0.5 * (ra + rb)
        t = block_ztest(seeds.mean(0), seeds.var(0, ddof=1) / len(films), ref, two_seed_variance(ra, rb),
                        image_floor=1e-3 * image_mean / ref.mean())
        assert t.passed(min_fraction=0.98, mean_tolerance=0.015), f"{group}: {t}"


def test_direct_method_matches_cycles_at_no_bounces(bpy_module, tmp_path):
    """DIRECT (local illumination) is Cycles with max bounces 0; the full path tracer is not."""
    def direct(scene):
        scene.ovtigre.method = "DIRECT"
    t = compare(bpy_module, "cornell_direct", tmp_path, direct)
    assert t.passed(min_fraction=0.98, mean_tolerance=0.015), f"cornell_direct: {t}"

    def path(scene):
        scene["ovtigre_test_scene"] = "cornell"      # configured with the full 12 bounces
    assert not compare(bpy_module, "cornell_direct", tmp_path, path).passed(min_fraction=0.98,
                                                                             mean_tolerance=0.015)


def test_glass_matches_cycles(bpy_module, tmp_path):
    t = compare(bpy_module, "glass_spheres", tmp_path)
    assert t.passed(min_fraction=0.98, mean_tolerance=0.015), f"glass_spheres: {t}"


def _alpha(path):
    import numpy as np
    import OpenEXR
    with OpenEXR.File(str(path)) as f:
        return np.asarray(f.channels()["RGBA"].pixels, np.float64)[::-1, :, 3:].copy()


@pytest.mark.parametrize("name", ["transparent_film", "transparent_glass", "holdout_matte"])
def test_transparent_film_alpha_matches_cycles(bpy_module, tmp_path, name):
    """Coverage is a mean of per-sample values in [0, 1] (0 or 1, but for paths through transparent
    glass): its variance is at most a (1 - a), so ours is bounded by a (1 - a) / (n - 1); the
    reference's comes from its two halves; the same block test as the colours."""
    from ovtigre.addon import engine
    from ovtigre.core.metrics import block_ztest, two_seed_variance
    from ovtigre.testkit import blender_scenes as bs
    ours = []
    for seed in (1, 2):
        scene = bs.SCENES[name]()
        bs.configure_ovtigre(scene, SAMPLES, seed)
        bs.render_exr(scene, tmp_path / f"alpha_{seed}.exr")
        a = engine.last_result().film.alpha()[..., None]
        ours.append((a, a * (1 - a) / (SAMPLES - 1)))
    ra, rb = _alpha(REFS / f"{name}_a.exr"), _alpha(REFS / f"{name}_b.exr")
    assert 0.2 < (ra == 0).mean() < 0.9                # the reference has a transparent background
    if name == "transparent_glass":                    # and the clear glass partly transparent
        assert ((ra > 0.02) & (ra < 0.9)).mean() > 0.02
    a = 0.5 * (ours[0][0] + ours[1][0])
    t = block_ztest(a, 0.25 * (ours[0][1] + ours[1][1]), 0.5 * (ra + rb), two_seed_variance(ra, rb))
    assert t.passed(min_fraction=0.98, mean_tolerance=0.015), f"alpha: {t}"


def test_clamps_match_cycles(bpy_module, tmp_path):
    t = compare(bpy_module, "cornell_clamped", tmp_path)
    assert t.passed(min_fraction=0.98, mean_tolerance=0.015), f"cornell_clamped: {t}"


def test_a_ten_percent_brighter_light_fails(bpy_module, tmp_path):
    """The comparison is able to fail."""
    def brighter(scene):
        scene.objects["Light"].data.energy *= 1.1
    t = compare(bpy_module, "cornell", tmp_path, brighter)
    assert not t.passed(min_fraction=0.98, mean_tolerance=0.015), str(t)


def _node_types(tree, seen):
    for node in tree.nodes:
        seen.add(node.bl_idname)
        if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None:
            _node_types(node.node_tree, seen)


def test_every_compiled_node_type_is_held_against_cycles(bpy_module):
    """Each node type the translators compile (that this Blender has), in materials, worlds and
    lamps, is in a scene of the Cycles comparison above, or in glass_spheres (held against Cycles in
    test_glass_vs_cycles)."""
    from ovtigre.addon.sync.world import _WorldWalker
    from ovtigre.testkit import blender_scenes as bs
    compiled = {n.split("_", 1)[1] for n in dir(_WorldWalker) if n.startswith(("val_Shader", "node_Shader"))}
    compiled = {kind for kind in compiled if hasattr(bpy_module.types, kind)}
    seen = set()
    for name in COMPARED + ["glass_spheres"]:
        bs.SCENES[name]()
        trees = [x.node_tree for x in [*bpy_module.data.materials, *bpy_module.data.worlds, *bpy_module.data.lights]
                 if getattr(x, "use_nodes", True)]
        for tree in trees:
            if tree is not None:
                _node_types(tree, seen)
    assert len(compiled) >= 40
    assert compiled <= seen, sorted(compiled - seen)
