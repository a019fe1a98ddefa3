"""Sync warnings a Blender user can act on: nodes named as the node editor titles them, the
material and the objects that use it, textures found through utility nodes and groups, every
dropped input mentioned, and each warning printed once."""
import numpy as np
import pytest

pytestmark = pytest.mark.blender

SQUARE = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
WHERE = "Material 'Wood' (used by Table)"


@pytest.fixture
def scene(bpy_module):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs._empty()
    bs._camera(scene, (0, 0, 5), (0, 0, 0))
    return scene


def _material(bpy, name="Wood", shader="ShaderNodeBsdfPrincipled"):
    """A material as a fresh one is in Blender: the shader into the Material Output's Surface."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    bsdf = tree.nodes.new(shader)
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(bsdf.outputs[0], out.inputs["Surface"])
    return mat, tree, bsdf, out


def _missing_image(bpy, name="wood.png"):
    image = bpy.data.images.new(name, 4, 4)
    image.source, image.filepath = "FILE", f"//no/such/dir/{name}"
    return image


def _warnings(bpy, scene, *materials, objects=("Table",)):
    """The sync warnings of ``scene`` with one square per object, all with ``materials``."""
    from ovtigre.addon.demo_scene import add_mesh
    from ovtigre.addon.sync import sync_scene
    for name in objects:
        obj = add_mesh(scene, name, SQUARE, [(0, 1, 2, 3)], None)
        for mat in materials:
            obj.data.materials.append(mat)
    _, log = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)
    return log.warnings


def test_missing_image_renders_magenta_and_is_named(bpy_module, scene):
    """An image that cannot be loaded renders magenta, as in Cycles, here through a Mix node."""
    from ovtigre.addon.sync import sync_scene
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy)
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.image = _missing_image(bpy)
    mix = tree.nodes.new("ShaderNodeMix")
    mix.data_type = "RGBA"
    tree.links.new(tex.outputs["Color"], mix.inputs["A"])
    tree.links.new(mix.outputs["Result"], bsdf.inputs["Base Color"])
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Image Texture 'wood.png': image 'wood.png' could not be loaded (//no/such/dir/wood.png); "
        "rendering magenta"]
    core_scene, _ = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)
    wood = next(m for m in core_scene.materials if m.name == "Wood")
    t = mix.inputs["Factor"].default_value
    expected = (1 - t) * np.array([1.0, 0.0, 1.0]) + t * np.array(mix.inputs["B"].default_value[:3])
    assert np.allclose(wood.diffuse, expected)


def test_supported_textures_compile_and_unsupported_ones_are_named(bpy_module, scene):
    """A Checker on a Diffuse colour is evaluated per hit, without a warning; a Wireframe node is
    named with the input it would drive, which keeps its own value."""
    from ovtigre.addon.sync import sync_scene
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy, shader="ShaderNodeBsdfDiffuse")
    tree.links.new(tree.nodes.new("ShaderNodeTexChecker").outputs["Color"], bsdf.inputs["Color"])
    brick_mat, brick_tree, brick_bsdf, _ = _material(bpy, "Bricks", shader="ShaderNodeBsdfDiffuse")
    brick_tree.links.new(brick_tree.nodes.new("ShaderNodeWireframe").outputs[0], brick_bsdf.inputs["Color"])
    assert _warnings(bpy, scene, mat, brick_mat) == [
        "Material 'Bricks' (used by Table), Diffuse BSDF: Color is driven by Wireframe, which is not "
        "supported yet; using the input's own value (0.8, 0.8, 0.8)"]
    core_scene, _ = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)
    by_name = {m.name: m for m in core_scene.materials}
    assert by_name["Wood"].program is not None and by_name["Bricks"].program is None


def test_bump_and_normal_map_compile_and_name_what_they_drop(bpy_module, scene):
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy)
    bump = tree.nodes.new("ShaderNodeBump")
    wire = tree.nodes.new("ShaderNodeWireframe")
    tree.links.new(wire.outputs[0], bump.inputs["Height"])
    tree.links.new(bump.outputs["Normal"], bsdf.inputs["Normal"])
    glossy_mat, glossy_tree, glossy, _ = _material(bpy, "Tiles", "ShaderNodeBsdfGlossy")
    normal_map = glossy_tree.nodes.new("ShaderNodeNormalMap")
    glossy_tree.links.new(normal_map.outputs["Normal"], glossy.inputs["Normal"])
    assert _warnings(bpy, scene, mat, glossy_mat) == [
        f"{WHERE}, Bump: Height is driven by Wireframe, which is not supported yet; using the input's "
        "own value 1"]


def _mix_with_diffuse(bpy, other):
    mat, tree, mix, _ = _material(bpy, shader="ShaderNodeMixShader")
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    tree.links.new(diffuse.outputs[0], mix.inputs[1])
    tree.links.new(tree.nodes.new(other).outputs[0], mix.inputs[2])
    return mat


def test_mix_shader_with_a_transparent_bsdf_is_supported(bpy_module, scene):
    assert _warnings(bpy_module, scene, _mix_with_diffuse(bpy_module, "ShaderNodeBsdfTransparent")) == []


def test_mix_shader_with_an_unsupported_bsdf(bpy_module, scene):
    assert _warnings(bpy_module, scene, _mix_with_diffuse(bpy_module, "ShaderNodeBsdfToon")) == [
        f"{WHERE}, Toon BSDF: this node is not supported yet; rendering it as grey diffuse"]


def test_texture_inside_a_node_group_is_found(bpy_module, scene):
    bpy = bpy_module
    group = bpy.data.node_groups.new("Grain", "ShaderNodeTree")
    group.interface.new_socket("Scale", in_out="INPUT", socket_type="NodeSocketFloat")
    group.interface.new_socket("Color", in_out="OUTPUT", socket_type="NodeSocketColor")
    g_in, g_out = group.nodes.new("NodeGroupInput"), group.nodes.new("NodeGroupOutput")
    wire = group.nodes.new("ShaderNodeWireframe")
    group.links.new(g_in.outputs["Scale"], wire.inputs["Size"])
    group.links.new(wire.outputs[0], g_out.inputs["Color"])
    mat, tree, bsdf, _ = _material(bpy)
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    value = tree.nodes.new("ShaderNodeValue")          # a value into the group, not its output: not named
    tree.links.new(value.outputs[0], node.inputs["Scale"])
    tree.links.new(node.outputs["Color"], bsdf.inputs["Base Color"])
    shader_group = bpy.data.node_groups.new("MyShader", "ShaderNodeTree")
    shader_group.interface.new_socket("BSDF", in_out="OUTPUT", socket_type="NodeSocketShader")
    group_mat, group_tree, diffuse, out = _material(bpy, "Grouped", "ShaderNodeBsdfDiffuse")
    shader_node = group_tree.nodes.new("ShaderNodeGroup")
    shader_node.node_tree = shader_group
    group_tree.links.new(shader_node.outputs[0], out.inputs["Surface"])
    assert _warnings(bpy, scene, mat, group_mat) == [
        f"{WHERE}, Principled BSDF: Base Color is driven by Wireframe in Group 'Grain', which is not "
        "supported yet; using the input's own value (0.8, 0.8, 0.8)",
        "Material 'Grouped' (used by Table), Group 'MyShader': node groups are not supported yet; rendering "
        "it as grey diffuse (Ungroup it to render the nodes inside)"]


def test_group_input_leads_back_out_of_the_group(bpy_module, scene):
    """A group that passes its input through: what drives it is the node outside."""
    bpy = bpy_module
    group = bpy.data.node_groups.new("Tint", "ShaderNodeTree")
    group.interface.new_socket("In", in_out="INPUT", socket_type="NodeSocketColor")
    group.interface.new_socket("Out", in_out="OUTPUT", socket_type="NodeSocketColor")
    g_in, g_out = group.nodes.new("NodeGroupInput"), group.nodes.new("NodeGroupOutput")
    invert = group.nodes.new("ShaderNodeInvert")
    group.links.new(g_in.outputs["In"], invert.inputs["Color"])
    group.links.new(invert.outputs["Color"], g_out.inputs["Out"])
    mat, tree, bsdf, _ = _material(bpy, shader="ShaderNodeBsdfDiffuse")
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    wire = tree.nodes.new("ShaderNodeWireframe")
    reroute = tree.nodes.new("NodeReroute")
    tree.links.new(wire.outputs[0], reroute.inputs[0])
    tree.links.new(reroute.outputs[0], node.inputs["In"])
    tree.links.new(node.outputs["Out"], bsdf.inputs["Color"])
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Invert Color in Group 'Tint': Color is driven by Wireframe, which is not supported yet; "
        "using the input's own value (0, 0, 0)"]


def test_labels_and_duplicate_titles(bpy_module, scene):
    bpy = bpy_module
    mat, tree, mix, _ = _material(bpy, shader="ShaderNodeMixShader")
    first, second = tree.nodes.new("ShaderNodeBsdfToon"), tree.nodes.new("ShaderNodeBsdfToon")
    tree.links.new(first.outputs[0], mix.inputs[1])
    tree.links.new(second.outputs[0], mix.inputs[2])
    mat2, tree2, bsdf, _ = _material(bpy, "Plank")
    tex = tree2.nodes.new("ShaderNodeWireframe")
    tex.label = "Wood grain"
    math = tree2.nodes.new("ShaderNodeMath")
    math.operation = "MULTIPLY"
    tree2.links.new(tex.outputs[0], math.inputs[0])
    tree2.links.new(math.outputs[0], bsdf.inputs["Roughness"])
    assert _warnings(bpy, scene, mat, mat2) == [
        f"{WHERE}, Toon BSDF (Toon BSDF): this node is not supported yet; rendering it as grey diffuse",
        f"{WHERE}, Toon BSDF (Toon BSDF.001): this node is not supported yet; rendering it as grey diffuse",
        "Material 'Plank' (used by Table), Multiply: Value is driven by Wood grain, which is not supported yet; "
        "using the input's own value 0.5"]


def test_shared_material_names_its_objects(bpy_module, scene):
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy, shader="ShaderNodeBsdfDiffuse")
    tree.links.new(tree.nodes.new("ShaderNodeWireframe").outputs[0], bsdf.inputs["Color"])
    message = ("Diffuse BSDF: Color is driven by Wireframe, which is not supported yet; "
               "using the input's own value (0.8, 0.8, 0.8)")
    assert _warnings(bpy, scene, mat, objects=("Table", "Chair")) == [
        f"Material 'Wood' (used by Chair and Table), {message}"]
    assert _warnings(bpy, scene, mat, objects=("A", "B", "C")) == [
        f"Material 'Wood' (used by A, B and 3 more objects), {message}"]


def test_output_volume_and_displacement(bpy_module, scene):
    bpy = bpy_module
    mat, tree, _, out = _material(bpy, shader="ShaderNodeBsdfDiffuse")
    tree.links.new(tree.nodes.new("ShaderNodeVolumePrincipled").outputs[0], out.inputs["Volume"])
    displacement = tree.nodes.new("ShaderNodeDisplacement")
    tree.links.new(tree.nodes.new("ShaderNodeTexVoronoi").outputs[0], displacement.inputs["Height"])
    tree.links.new(displacement.outputs[0], out.inputs["Displacement"])
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Material Output: Volume is driven by Principled Volume, which is not supported yet; "
        "the link is ignored",
        f"{WHERE}, Material Output: Displacement is driven by Displacement, which is not supported yet; "
        "the link is ignored"]


def test_set_but_unsupported_inputs_are_listed(bpy_module, scene):
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy)
    bsdf.inputs["Coat Weight"].default_value = 0.25
    tree.links.new(tree.nodes.new("ShaderNodeTexNoise").outputs["Fac"], bsdf.inputs["Subsurface Weight"])
    normal_map = tree.nodes.new("ShaderNodeNormalMap")
    tree.links.new(normal_map.outputs[0], bsdf.inputs["Coat Normal"])
    tree.links.new(tree.nodes.new("ShaderNodeTexWave").outputs[0], bsdf.inputs["Subsurface Radius"])
    tree.links.new(tree.nodes.new("ShaderNodeTexMagic").outputs[0], bsdf.inputs["Transmission Dispersion Abbe Number"])
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Principled BSDF: not supported yet, ignored: Subsurface Weight driven by Noise Texture",
        f"{WHERE}, Principled BSDF: Subsurface Radius is driven by Wave Texture, which is not supported yet; "
        "the link is ignored"]          # the Abbe number is moot: Dispersion Scale is 0, as in Cycles


def test_thin_films_compile_without_warnings(bpy_module, scene):
    """A textured film on the Principled BSDF, a film over its transmission (a soap bubble, IOR 1) and
    the Metallic and Glass BSDFs' films are supported."""
    bpy = bpy_module
    wood, tree, bsdf, _ = _material(bpy)
    tree.links.new(tree.nodes.new("ShaderNodeTexNoise").outputs["Fac"], bsdf.inputs["Thin Film Thickness"])
    bsdf.inputs["Thin Film IOR"].default_value = 1.8
    metal, _, bsdf, _ = _material(bpy, "Metal", "ShaderNodeBsdfMetallic")
    bsdf.inputs["Thin Film Thickness"].default_value = 300.0
    bubble, _, bsdf, _ = _material(bpy, "Bubble")
    for name, value in (("Thin Film Thickness", 500.0), ("Transmission Weight", 1.0), ("IOR", 1.0)):
        bsdf.inputs[name].default_value = value
    glass, _, bsdf, _ = _material(bpy, "Glass", "ShaderNodeBsdfGlass")
    bsdf.inputs["Thin Film Thickness"].default_value = 300.0
    assert _warnings(bpy, scene, wood, metal, bubble, glass) == []


def test_coat_normals_compile_without_warnings(bpy_module, scene):
    """Car paint's usual set-up, flakes on the Normal and a smooth coat (Cycles' unlinked Coat Normal
    is the smooth surface), and a coat with a Normal Map of its own: both are supported."""
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy)
    bsdf.inputs["Coat Weight"].default_value = 1.0
    bump = tree.nodes.new("ShaderNodeBump")
    tree.links.new(tree.nodes.new("ShaderNodeTexNoise").outputs["Fac"], bump.inputs["Height"])
    tree.links.new(bump.outputs[0], bsdf.inputs["Normal"])
    peel, peel_tree, peel_bsdf, _ = _material(bpy, "Peel")
    peel_bsdf.inputs["Coat Weight"].default_value = 1.0
    normal_map = peel_tree.nodes.new("ShaderNodeNormalMap")
    peel_tree.links.new(normal_map.outputs[0], peel_bsdf.inputs["Coat Normal"])
    assert _warnings(bpy, scene, mat, peel) == []


def test_a_coat_over_a_mix_warns(bpy_module, scene):
    """One layer stack per material: a coated Principled mixed with another BSDF coats both (named);
    its emission, dimmed by the coat as in Cycles, needs no warning."""
    bpy = bpy_module
    mat, tree, bsdf, out = _material(bpy)
    bsdf.inputs["Coat Weight"].default_value = 0.5
    bsdf.inputs["Emission Strength"].default_value = 1.0
    bsdf.inputs["Emission Color"].default_value = (1, 0.5, 0.2, 1)
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(bsdf.outputs[0], mix.inputs[1])
    tree.links.new(tree.nodes.new("ShaderNodeBsdfDiffuse").outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Principled BSDF: its coat lies over every BSDF of the material (one layer stack per "
        "material is supported yet)"]


def test_sheen_layers_and_the_velvet_distribution_are_named(bpy_module, scene):
    """A Principled sheen and coat mixed with another BSDF lie over both (named together); the Sheen
    BSDF's Ashikhmin velvet is rendered as microfiber and says so."""
    bpy = bpy_module
    mat, tree, bsdf, out = _material(bpy)
    bsdf.inputs["Coat Weight"].default_value = 0.5
    bsdf.inputs["Sheen Weight"].default_value = 1.0
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(bsdf.outputs[0], mix.inputs[1])
    velvet = tree.nodes.new("ShaderNodeBsdfSheen")
    velvet.distribution = "ASHIKHMIN"
    tree.links.new(velvet.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    assert sorted(_warnings(bpy, scene, mat)) == sorted([
        f"{WHERE}, Sheen BSDF: distribution Ashikhmin is not supported yet; using Microfiber",
        f"{WHERE}, Principled BSDF: its coat and sheen lie over every BSDF of the material (one layer stack per "
        "material is supported yet)"])


def test_two_tangents_in_one_material_warn_and_glass_anisotropy_is_named(bpy_module, scene):
    """One tangent per material: two anisotropic BSDFs mixed share the last one's (named); the Glass
    BSDF's anisotropy is not supported and says so."""
    bpy = bpy_module
    mat, tree, bsdf, out = _material(bpy, shader="ShaderNodeBsdfGlossy")
    bsdf.inputs["Anisotropy"].default_value = 0.5
    metal = tree.nodes.new("ShaderNodeBsdfMetallic")
    metal.inputs["Anisotropy"].default_value = 0.5
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(bsdf.outputs[0], mix.inputs[1])
    tree.links.new(metal.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    glass_mat, _, glass, _ = _material(bpy, "Pane", "ShaderNodeBsdfGlass")
    glass.distribution, glass.inputs["Anisotropy"].default_value = "GGX", 0.5
    assert _warnings(bpy, scene, mat, glass_mat) == [
        f"{WHERE}, Metallic BSDF: its tangent applies to every anisotropic BSDF of the material (only one "
        "tangent per material is supported yet)",
        "Material 'Pane' (used by Table), Glass BSDF: not supported yet, ignored: Anisotropy = 0.5"]


def test_default_shaders_give_no_warning(bpy_module, scene):
    """Every input of a supported node is accounted for: a node at its defaults renders as it is."""
    bpy = bpy_module
    kinds = ["ShaderNodeBsdfPrincipled", "ShaderNodeBsdfDiffuse", "ShaderNodeBsdfGlossy", "ShaderNodeBsdfMetallic",
             "ShaderNodeEmission"]
    materials = [_material(bpy, kind, kind)[0] for kind in kinds]
    for kind in ("Glass", "Refraction"):   # their default distributions have warnings of their own
        mat, _, bsdf, _ = _material(bpy, kind, f"ShaderNodeBsdf{kind}")
        bsdf.distribution = "GGX"
        materials.append(mat)
    assert _warnings(bpy, scene, *materials) == []


def test_every_linked_input_is_mentioned(bpy_module, scene):
    """Each linked input of every node, read or dropped, is named in a warning with what drives it."""
    bpy = bpy_module
    mat, tree, mix, out = _material(bpy, shader="ShaderNodeMixShader")
    add = tree.nodes.new("ShaderNodeAddShader")
    tree.links.new(add.outputs[0], mix.inputs[1])
    shaders = [tree.nodes.new(kind) for kind in ("ShaderNodeBsdfPrincipled", "ShaderNodeBsdfGlossy",
                                                 "ShaderNodeBsdfMetallic", "ShaderNodeBsdfGlass")]
    tree.links.new(shaders[0].outputs[0], add.inputs[0])
    tree.links.new(shaders[1].outputs[0], add.inputs[1])
    tree.links.new(shaders[2].outputs[0], mix.inputs[2])
    extra = tree.nodes.new("ShaderNodeAddShader")
    tree.links.new(extra.outputs[0], out.inputs["Volume"])
    tree.links.new(shaders[3].outputs[0], extra.inputs[0])
    expected = {}
    for node in [mix, out] + shaders:
        for sock in node.inputs:
            if sock.enabled and sock.bl_idname != "NodeSocketShader" and not sock.is_linked:
                source = tree.nodes.new("ShaderNodeWireframe")          # not supported: each link is named
                source.label = f"src {node.name}/{sock.identifier}"
                tree.links.new(source.outputs[0], sock)
                expected[source.label] = (node, sock)
    warnings = _warnings(bpy, scene, mat)
    from ovtigre.addon.sync.materials import node_title
    for label, (node, sock) in expected.items():
        if node == shaders[3] or sock.name == "Thickness":
            continue        # the Glass BSDF only feeds the Volume, dropped as a whole; Cycles ignores Thickness
        assert any(f", {node_title(node)}: " in w and sock.name in w and label in w for w in warnings), \
            (label, warnings)
    assert any("Volume is driven by Add Shader" in w for w in warnings), warnings
    assert len(expected) >= 50          # the enumeration itself covers the nodes


def test_each_warning_is_printed_once(bpy_module, scene, capfd, tmp_path):
    from ovtigre.addon import engine
    from ovtigre.addon.demo_scene import add_mesh
    from ovtigre.testkit import blender_scenes as bs
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy, shader="ShaderNodeBsdfDiffuse")
    tree.links.new(tree.nodes.new("ShaderNodeWireframe").outputs[0], bsdf.inputs["Color"])
    add_mesh(scene, "Table", SQUARE, [(0, 1, 2, 3)], mat)
    bs.configure_ovtigre(scene, 1, 0)
    scene.render.resolution_x = scene.render.resolution_y = 4
    capfd.readouterr()
    bs.render_exr(scene, tmp_path / "once.exr")
    console = "".join(capfd.readouterr())
    text = ("Material 'Wood' (used by Table), Diffuse BSDF: Color is driven by Wireframe, which is not "
            "supported yet; using the input's own value (0.8, 0.8, 0.8)")
    (warning,) = engine.last_result().warnings
    assert console.count(warning) == 1, console
    assert warning == text


def test_each_error_is_printed_once(bpy_module, scene, capfd, tmp_path, monkeypatch):
    from ovtigre.addon import engine, final_render
    from ovtigre.addon.sync import SyncError
    from ovtigre.testkit import blender_scenes as bs

    def fail(*args, **kwargs):
        raise SyncError("a scene the sync refuses")
    monkeypatch.setattr(final_render, "sync_scene", fail)
    bs.configure_ovtigre(scene, 1, 0)
    capfd.readouterr()
    with pytest.raises(RuntimeError, match="a scene the sync refuses"):     # an ERROR report fails the operator
        bs.render_exr(scene, tmp_path / "error.exr")
    assert "".join(capfd.readouterr()).count("a scene the sync refuses") == 1
    assert engine.last_result().errors == ["a scene the sync refuses"]


def test_users_are_the_objects_rendered(bpy_module, scene):
    """An object outside the scene that has the material in a slot is not one of its users here."""
    bpy = bpy_module
    mat, tree, bsdf, _ = _material(bpy, shader="ShaderNodeBsdfDiffuse")
    tree.links.new(tree.nodes.new("ShaderNodeWireframe").outputs[0], bsdf.inputs["Color"])
    elsewhere = bpy.data.objects.new("Elsewhere", bpy.data.meshes.new("Elsewhere"))
    elsewhere.data.materials.append(mat)
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Diffuse BSDF: Color is driven by Wireframe, which is not supported yet; "
        "using the input's own value (0.8, 0.8, 0.8)"]


def test_glossy_mixed_with_metallic_syncs(bpy_module, scene):
    """Two conductor lobes with different parameter sets (Glossy: constant Fresnel; Metallic: F82)
    merge: a parameter one leaves out takes the lobe's default (this raised KeyError before)."""
    from ovtigre.addon.demo_scene import add_mesh
    from ovtigre.addon.sync import sync_scene
    bpy = bpy_module
    mat, tree, mix, _ = _material(bpy, shader="ShaderNodeMixShader")
    tree.links.new(tree.nodes.new("ShaderNodeBsdfGlossy").outputs[0], mix.inputs[1])
    tree.links.new(tree.nodes.new("ShaderNodeBsdfMetallic").outputs[0], mix.inputs[2])
    add_mesh(scene, "Table", SQUARE, [(0, 1, 2, 3)], mat)
    core_scene, log = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)
    conductor = next(m for m in core_scene.materials if m.name == "Wood").lobes["conductor"]
    assert conductor["weight"].tolist() == [1.0, 1.0, 1.0]
    assert conductor["schlick"] == 0.5 and conductor["f82"].tolist() == pytest.approx([0.8475, 0.863, 0.885], abs=1e-6)


def test_a_normal_shared_by_mixed_bsdfs_is_named(bpy_module, scene):
    """One shading normal per material: a normal-mapped BSDF mixed with a plain one says so."""
    bpy = bpy_module
    mat, tree, mix, _ = _material(bpy, shader="ShaderNodeMixShader")
    glossy, diffuse = tree.nodes.new("ShaderNodeBsdfGlossy"), tree.nodes.new("ShaderNodeBsdfDiffuse")
    tree.links.new(tree.nodes.new("ShaderNodeNormalMap").outputs[0], glossy.inputs["Normal"])
    tree.links.new(diffuse.outputs[0], mix.inputs[1])
    tree.links.new(glossy.outputs[0], mix.inputs[2])
    assert _warnings(bpy, scene, mat) == [
        f"{WHERE}, Glossy BSDF: its Normal applies to every BSDF of the material (only one shading normal per "
        "material is supported yet)"]


def test_muted_nodes_pass_through_as_in_cycles(bpy_module, scene):
    """A muted Mix Shader passes its first shader on; a muted Emission gives nothing (both checked
    against Cycles renders: red, then black). They were translated as if not muted before."""
    from ovtigre.addon.demo_scene import add_mesh
    from ovtigre.addon.sync import sync_scene
    bpy = bpy_module
    mat, tree, mix, _ = _material(bpy, shader="ShaderNodeMixShader")
    red, blue = tree.nodes.new("ShaderNodeEmission"), tree.nodes.new("ShaderNodeEmission")
    red.inputs["Color"].default_value, blue.inputs["Color"].default_value = (1, 0, 0, 1), (0, 0, 1, 1)
    tree.links.new(red.outputs[0], mix.inputs[1])
    tree.links.new(blue.outputs[0], mix.inputs[2])
    mix.mute = True
    muted, _, emission, _ = _material(bpy, "Muted", "ShaderNodeEmission")
    emission.mute = True
    add_mesh(scene, "Table", SQUARE, [(0, 1, 2, 3)], mat)
    add_mesh(scene, "Lamp", SQUARE, [(0, 1, 2, 3)], muted)
    core_scene, log = sync_scene(bpy.context.evaluated_depsgraph_get(), 8, 8)
    emitted = {m.name: m.emission for m in core_scene.materials}
    assert emitted == {"Wood": (1.0, 0.0, 0.0), "Muted": (0.0, 0.0, 0.0)} and log.warnings == []


def test_lamp_node_graphs_and_ray_visibility_are_named(bpy_module, scene):
    """A lamp's default Emission nodes say nothing; a Blackbody into its colour scales its power (as
    Cycles multiplies a lamp's strength by its shader); a texture into its strength is compiled for
    the kernels, its power left as it was; Cast Shadow, Multiple Importance, Spread and Ray Visibility
    reach the core."""
    from ovtigre.addon.sync import SyncLog
    from ovtigre.addon.sync.lights import sync_light
    from ovtigre.testkit import blender_scenes as bs
    lamp = bs._light(scene, "Softbox", "AREA", (0, 0, 2), size=1.0, energy=10.0, spread=1.0, use_shadow=False)
    lamp.data.use_nodes = True
    lamp.data.cycles.use_multiple_importance_sampling = False
    log = SyncLog()
    core = sync_light(lamp, lamp.matrix_world, log)
    assert log.warnings == [] and core.spread == pytest.approx(1.0) and not core.cast_shadow and not core.use_mis
    tree = lamp.data.node_tree
    blackbody = tree.nodes.new("ShaderNodeBlackbody")
    blackbody.inputs["Temperature"].default_value = 1500.0
    tree.links.new(blackbody.outputs[0], tree.nodes["Emission"].inputs["Color"])
    lamp.visible_glossy = False
    plain = np.asarray(core.power)
    log = SyncLog()
    core = sync_light(lamp, lamp.matrix_world, log)
    from ovtigre.core.kernel.shader.spectral import blackbody
    assert log.warnings == [] and np.allclose(core.power, plain * blackbody(1500.0))
    assert core.visible_to == ("diffuse", "transmission")
    tree.links.new(tree.nodes.new("ShaderNodeTexNoise").outputs["Fac"], tree.nodes["Emission"].inputs["Strength"])
    log = SyncLog()
    textured = sync_light(lamp, lamp.matrix_world, log)
    assert log.warnings == [] and core.emission is None and textured.emission is not None
    assert textured.emission.emission_varying and np.allclose(textured.power, plain)


def test_a_suns_light_falloff_leaves_its_strength(bpy_module, scene):
    """A sun's rays are of infinite length: each of Light Falloff's outputs is its Strength, smoothing
    and all, as Cycles has it (the ray length would overflow), so the graph folds to a constant."""
    from ovtigre.addon.sync import SyncLog
    from ovtigre.addon.sync.lights import sync_light
    from ovtigre.testkit import blender_scenes as bs
    sun = bs._light(scene, "Noon", "SUN", energy=3.0)
    sun.data.use_nodes = True
    tree = sun.data.node_tree
    plain = np.asarray(sync_light(sun, sun.matrix_world, SyncLog()).irradiance)
    for output in ("Quadratic", "Linear", "Constant"):
        fall = tree.nodes.new("ShaderNodeLightFalloff")
        fall.inputs["Strength"].default_value, fall.inputs["Smooth"].default_value = 2.5, 0.5
        tree.links.new(fall.outputs[output], tree.nodes["Emission"].inputs["Strength"])
        log = SyncLog()
        core = sync_light(sun, sun.matrix_world, log)
        assert log.warnings == [] and core.emission is None and np.allclose(core.irradiance, 2.5 * plain), output
