"""What the world's translation reads: its node graph as a program (a constant graph folds to a
colour), Cycles' world sampling settings, and a warning naming the world and the node for what it
drops (a BSDF in the world, an unsupported node), and the ray visibility it reads."""
import pytest

pytestmark = pytest.mark.blender


def _world(bpy):
    world = bpy.data.worlds.new("Sky")
    tree = world.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputWorld")
    bpy.context.scene.world = world
    return world, tree, out


def _sync(bpy):
    from ovtigre.addon.sync import sync_scene
    bpy.context.view_layer.update()
    return sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)


@pytest.fixture
def scene(bpy_module):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs._empty()
    bs._camera(scene, (0, 0, 5), (0, 0, 0))
    return scene


def test_a_constant_world_graph_folds_to_its_colour(bpy_module, scene):
    world, tree, out = _world(bpy_module)
    bg = tree.nodes.new("ShaderNodeBackground")
    bg.inputs["Color"].default_value = (0.2, 0.3, 0.4, 1.0)
    bg.inputs["Strength"].default_value = 2.0
    rgb = tree.nodes.new("ShaderNodeRGB")
    rgb.outputs[0].default_value = (0.5, 0.5, 0.5, 1.0)
    mix = tree.nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.25
    bg2 = tree.nodes.new("ShaderNodeBackground")
    tree.links.new(rgb.outputs[0], bg2.inputs["Color"])
    tree.links.new(bg.outputs[0], mix.inputs[1])
    tree.links.new(bg2.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    core_scene, log = _sync(bpy_module)
    assert log.warnings == []
    assert core_scene.background.program is None
    assert core_scene.world == pytest.approx([0.75 * 0.4 + 0.25 * 0.5, 0.75 * 0.6 + 0.125, 0.75 * 0.8 + 0.125])


def test_an_environment_texture_is_a_program_sampled_at_its_resolution(bpy_module, scene):
    from ovtigre.testkit import blender_scenes as bs
    bs.SCENES["hdri_spheres"]()
    core_scene, log = _sync(bpy_module)
    assert log.warnings == []
    w = core_scene.background
    assert w.program is not None and w.sampling == "AUTOMATIC" and w.resolution == (256, 128)
    world = bpy_module.context.scene.world
    world.cycles.sampling_method = "MANUAL"
    world.cycles.sample_map_resolution = 512
    world.update_tag()                      # add-on properties do not tag the depsgraph themselves
    assert _sync(bpy_module)[0].background.resolution == (512, 256)
    world.cycles.sampling_method = "NONE"
    world.update_tag()
    assert not _sync(bpy_module)[0].background.sampled()


@pytest.mark.parametrize("sky_type", ["MULTIPLE_SCATTERING", "SINGLE_SCATTERING", "PREETHAM", "HOSEK_WILKIE"])
def test_a_sky_texture_is_a_program_whose_map_finds_the_sun(bpy_module, scene, sky_type):
    """Each sky model compiles without a warning; the physical ones store their radiance table once
    however many nodes show the same sky; the world's light-sampling map is brightest towards the
    sun (the disc itself for the atmospheres; for the analytic models, which have no disc, a cell at
    the sun's azimuth)."""
    import math

    import numpy as np
    world, tree, out = _world(bpy_module)
    bg = tree.nodes.new("ShaderNodeBackground")
    add = tree.nodes.new("ShaderNodeMixRGB")
    add.blend_type, add.inputs["Fac"].default_value = "ADD", 1.0
    elevation, rotation = math.radians(30), math.radians(-50)
    sun = np.array([math.cos(elevation) * math.sin(rotation), math.cos(elevation) * math.cos(rotation),
                    math.sin(elevation)])
    for k in range(2):
        sky = tree.nodes.new("ShaderNodeTexSky")
        sky.sky_type, sky.sun_elevation, sky.sun_rotation, sky.sun_direction = sky_type, elevation, rotation, sun
        tree.links.new(sky.outputs["Color"], add.inputs[1 + k])
    tree.links.new(add.outputs[0], bg.inputs["Color"])
    tree.links.new(bg.outputs[0], out.inputs["Surface"])
    core_scene, log = _sync(bpy_module)
    assert log.warnings == []
    physical = sky_type.endswith("SCATTERING")
    w = core_scene.background
    assert w.program.library.names == (["Sky Texture (sky table)"] if physical else [])
    assert w.program is not None and w.sampling == "AUTOMATIC" and w.resolution == (1024, 512)
    lum = w.importance_map().radiance @ np.array([0.2126, 0.7152, 0.0722])
    row, col = np.unravel_index(np.argmax(lum), lum.shape)
    h, wd = lum.shape
    theta, phi = math.pi * (1.0 - (row + 0.5) / h), math.pi * (1.0 - 2.0 * (col + 0.5) / wd)
    brightest = np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)])
    if physical:
        assert math.degrees(math.acos(min(brightest @ sun, 1.0))) < 1.0
    else:                                   # no disc: the brightest sky (circumsolar or the horizon) is under the sun
        azimuth = math.degrees(math.atan2(brightest[1], brightest[0]) - math.atan2(sun[1], sun[0]))
        assert abs((azimuth + 180.0) % 360.0 - 180.0) < 1.0


def test_what_the_world_drops_is_named(bpy_module, scene):
    world, tree, out = _world(bpy_module)
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    add = tree.nodes.new("ShaderNodeAddShader")
    bg = tree.nodes.new("ShaderNodeBackground")
    wire = tree.nodes.new("ShaderNodeWireframe")
    path = tree.nodes.new("ShaderNodeLightPath")
    bg2 = tree.nodes.new("ShaderNodeBackground")
    tree.links.new(wire.outputs["Fac"], bg.inputs["Color"])
    tree.links.new(path.outputs["Is Diffuse Ray"], bg2.inputs["Strength"])
    tree.links.new(diffuse.outputs[0], add.inputs[0])
    tree.links.new(bg.outputs[0], add.inputs[1])
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(add.outputs[0], mix.inputs[1])
    tree.links.new(bg2.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    world.cycles_visibility.glossy = False
    core_scene, log = _sync(bpy_module)
    text = "\n".join(log.warnings)
    assert "World 'Sky' / node 'Diffuse BSDF': a BSDF in the world emits nothing" in text
    assert "node 'Background (Background)': Color is driven by Wireframe, which is not supported yet" in text
    assert len(log.warnings) == 2, log.warnings          # Light Path's outputs and ray visibility are read
    assert core_scene.background.visible_to == {"camera", "diffuse", "transmission"}
