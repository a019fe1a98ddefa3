"""Principled BSDF layering against Cycles itself: our diffuse weight under the dielectric layer (and
under the coat above it) equals Cycles' Diffuse Color pass, pixel by pixel."""
import numpy as np
import pytest

from ovtigre.core.materials import MaterialTable


def _cycles_sphere(tmp_path, roughness, ior, tint, coat=None, size=256):
    import bpy
    import OpenEXR
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=6, radius=1.0)
    sphere = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    mat = bpy.data.materials.new("Layered")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    p = nodes.new("ShaderNodeBsdfPrincipled")
    p.inputs["Base Color"].default_value = (1, 1, 1, 1)
    p.inputs["Roughness"].default_value = roughness
    p.inputs["IOR"].default_value = ior
    p.inputs["Specular Tint"].default_value = (*tint, 1)
    for name, value in (coat or {}).items():
        p.inputs[name].default_value = (*value, 1) if name == "Coat Tint" else value
    mat.node_tree.links.new(p.outputs[0], nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    sphere.data.materials.append(mat)
    cam = bpy.data.cameras.new("Camera")
    cam.type, cam.ortho_scale = "ORTHO", 2.2
    cam_obj = bpy.data.objects.new("Camera", cam)
    cam_obj.location, cam_obj.rotation_euler = (0, -5, 0), (np.pi / 2, 0, 0)
    scene.collection.objects.link(cam_obj)
    scene.camera = cam_obj
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.samples, c.use_denoising, c.use_adaptive_sampling = 1, False, False
    c.pixel_filter_type, c.filter_width = "BOX", 0.01      # one point per pixel, its centre
    layer = scene.view_layers[0]
    layer.use_pass_diffuse_color = layer.use_pass_normal = True
    s = scene.render.image_settings
    if hasattr(s, "media_type"):
        s.media_type = "MULTI_LAYER_IMAGE"
    s.file_format, s.color_depth = "OPEN_EXR_MULTILAYER", "32"
    scene.render.filepath, scene.render.use_file_extension = str(tmp_path / "layer.exr"), False
    bpy.ops.render.render(write_still=True)
    with OpenEXR.File(str(tmp_path / "layer.exr")) as f:
        ch = {k: np.asarray(c.pixels, float) for part in f.parts for k, c in part.channels.items()}
    normal = np.stack([ch[f"ViewLayer.Normal.{a}"] for a in "XYZ"], -1)
    return mat, -normal[..., 1], ch["ViewLayer.Diffuse Color"][..., :3]


class _Log:
    """Accepts any of the translation's warning calls."""
    def __getattr__(self, name):
        return lambda *args, **kwargs: None


@pytest.mark.blender
@pytest.mark.parametrize("roughness, ior, tint", [(0.5, 1.5, (1, 1, 1)), (0.2, 1.5, (1, 1, 1)),
                                                  (1.0, 1.8, (1, 1, 1)), (0.5, 1.5, (1.0, 0.4, 0.1))])
def test_base_weight_matches_cycles_diffuse_color_pass(bpy_module, tmp_path, roughness, ior, tint):
    """Pixel by pixel, with mu from Cycles' own normal pass: within 1e-3, our budget (E table 3e-4,
    the layer's Fresnel blend curve 2e-4, Cycles' tables and float32 the rest); the previous layering
    (the layer's true albedo) was 1e-2 off at roughness 0.5 and grazing mu."""
    _check_base_weight(tmp_path, roughness, ior, tint)


@pytest.mark.blender
@pytest.mark.parametrize("coat", [
    {"Coat Weight": 1.0, "Coat Roughness": 0.03, "Coat IOR": 1.5},
    {"Coat Weight": 1.0, "Coat Roughness": 0.4, "Coat IOR": 1.8},
    {"Coat Weight": 0.6, "Coat Roughness": 0.1, "Coat IOR": 1.5, "Coat Tint": (0.9, 0.5, 0.2)},
    {"Coat Weight": 1.0, "Coat Roughness": 0.0, "Coat IOR": 1.3, "Coat Tint": (0.3, 0.6, 1.0)},
])
def test_base_weight_under_a_coat_matches_cycles(bpy_module, tmp_path, coat):
    """Under a coat the layers below are the part it leaves uncovered plus the covered part, dimmed by
    the coat's albedo and tinted along the refracted outgoing direction, as Cycles layers them: the
    diffuse under both layers within the same budget as above (the coat's own blend curve adds 2e-4).
    Rendered as if uncoated, these differ from Cycles by 0.24-0.76."""
    _check_base_weight(tmp_path, 0.5, 1.5, (1, 1, 1), coat)


def _check_base_weight(tmp_path, roughness, ior, tint, coat=None):
    from ovtigre.addon.sync.materials import translate
    mat, mu, cycles = _cycles_sphere(tmp_path, roughness, ior, tint, coat)
    on = (mu >= 0.15) & (cycles.max(-1) > 0)
    mu, cycles = np.minimum(mu[on], 1.0), cycles[on]
    table = MaterialTable([translate(mat, _Log())])
    wo = np.stack([np.sqrt(1 - mu * mu), np.zeros_like(mu), mu], -1)
    ours = table.bsdf(np.zeros(len(mu), int), wo).lobe_weight("diffuse")
    assert on.sum() > 20000
    budget = 1e-3 if coat is None else 1.2e-3
    assert np.abs(ours - cycles).max() <= budget, np.abs(ours - cycles).max()
