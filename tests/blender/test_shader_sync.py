"""What the shader translation exports: programs only where something varies, textures at their own
bit depth and reported in the stats, per-corner attributes only where a program reads them, and
tangents that follow the mesh (mirrored objects included, checked against Cycles in the invariants)."""
import math

import numpy as np
import pytest

pytestmark = pytest.mark.blender


def _sync(bpy):
    from ovtigre.addon.sync import sync_scene
    return sync_scene(bpy.context.evaluated_depsgraph_get(), 48, 48)


def test_texture_scene_exports_bytes_floats_and_the_attributes_it_reads(bpy_module):
    from ovtigre.core import Renderer, RenderSettings
    from ovtigre.testkit import blender_scenes as bs
    bs.SCENES["image_textures"]()
    scene, log = _sync(bpy_module)
    assert log.warnings == []
    textured = [m for m in scene.materials if m.name.startswith("Tex")]
    assert len(textured) == 4 and all(m.program is not None for m in textured)
    library = textured[0].program.library
    info, tex_bytes, tex_floats, _ = library.arrays()
    assert list(info[:, 0]) == [0, 0, 1, 0]              # three 8-bit images stay bytes, the float one float32
    assert list(info[:, 4]) == [1, 0, 0, 1]              # sRGB decoded on lookup; Non-Color and linear as stored
    sizes = [(6 + i) * (5 + i) * 4 for i in range(4)]
    assert library.texture_bytes == sizes[0] + sizes[1] + sizes[3] + 4 * sizes[2]
    assert set(scene.attributes) == set()                 # UVs only: they are exported anyway
    renderer = Renderer(scene, RenderSettings(samples=1), 8, 8)
    assert "textures: 4 (0.00 MiB)" in renderer.features and "shader programs: 4" in renderer.features
    renderer.close()
    # A textured Principled BSDF at Metallic 0 and Transmission 0 runs only what it shows: the texture,
    # its mapping, the specular layer and the diffuse lobe (no metal or glass lobe, no tint math).
    from ovtigre.core.kernel.closure.layout import CONDUCTOR, GLASS
    from ovtigre.core.kernel.shader import ops as O
    for m in textured:
        ops = [int(op) for op in m.program.code[:, 0]]
        assert O.OP_MATH not in ops and not m.program.may_add(CONDUCTOR) and not m.program.may_add(GLASS), ops
        assert ops.count(O.OP_LOBE) == 2 and len(ops) <= 8, ops


def test_a_scene_without_textures_has_no_program(bpy_module):
    from ovtigre.testkit import blender_scenes as bs
    bs.SCENES["principled_spheres"]()
    scene, _ = _sync(bpy_module)
    assert all(m.program is None for m in scene.materials)
    assert scene.attributes == {}


def test_generated_object_and_tangents_are_exported_for_the_programs_that_read_them(bpy_module):
    from ovtigre.testkit import blender_scenes as bs
    bs.SCENES["bumped_spheres"]()
    scene, _ = _sync(bpy_module)
    assert set(scene.attributes) == {"object", "tangent"}
    t = scene.attributes["tangent"]
    mapped = np.flatnonzero(np.abs(t[:, 0, :3]).sum(axis=1) > 0)
    assert len(mapped) > 0
    # The tangent of the normal-mapped sphere is a unit vector orthogonal to its normal, sign +-1.
    n = scene.normals[mapped]
    assert np.allclose(np.linalg.norm(t[mapped, :, :3], axis=2), 1.0, atol=1e-5)
    assert np.abs((t[mapped, :, :3] * n).sum(axis=2)).max() < 1e-3
    assert set(np.unique(t[mapped, :, 3])) <= {-1.0, 1.0}
    bs.SCENES["procedural_textures"]()
    scene, _ = _sync(bpy_module)
    assert set(scene.attributes) == {"generated", "object"}
    g = scene.attributes["generated"]
    floor = np.flatnonzero(np.abs(scene.geometric_normals[:, 2]) > 0.99)
    assert g[floor].min() == pytest.approx(0.0) and g[floor].max() == pytest.approx(1.0)   # the floor's texture space


def _principled_material(bpy, **inputs):
    mat = bpy.data.materials.new("Alpha")
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    for key, value in inputs.items():
        bsdf.inputs[key].default_value = value
    return mat, bsdf


def test_principled_alpha_is_a_transparency_before_every_other_closure(bpy_module):
    """Cycles' Principled Alpha a: a transparent closure of weight 1 - a, every other closure (and the
    emission) times a; alpha 1 adds nothing. The translation's constant row says so."""
    from ovtigre.addon.sync.log import SyncLog
    from ovtigre.addon.sync.materials import translate
    bpy = bpy_module
    base = (0.8, 0.4, 0.2, 1.0)
    opaque, _ = _principled_material(bpy, **{"Base Color": base})
    half, _ = _principled_material(bpy, **{"Base Color": base, "Alpha": 0.3, "Emission Color": (1, 1, 1, 1),
                                            "Emission Strength": 2.0})
    log = SyncLog()
    a, b = translate(opaque, log), translate(half, log)
    assert log.warnings == []
    assert "transparent" not in a.lobes
    assert np.allclose(b.lobes["transparent"]["weight"], 0.7)
    assert np.allclose(np.asarray(b.diffuse), 0.3 * np.asarray(a.diffuse))
    assert np.allclose(b.lobes["specular"]["weight"], 0.3 * np.asarray(a.lobes["specular"]["weight"]))
    assert np.allclose(b.emission, 0.3 * 2.0)


def test_a_textured_alpha_makes_the_material_transparent_where_the_texture_says(bpy_module):
    """A texture on Alpha: the material is a program whose mask carries the transparency bit (so
    shadow rays evaluate it), and the Transparent BSDF's colour is its weight."""
    from ovtigre.core.kernel.closure.layout import TRANSPARENT
    from ovtigre.core.materials import MaterialTable
    from ovtigre.testkit import blender_scenes as bs
    for scene_name, materials in (("transparent_cards", ("Leaf", "CheckerGel")), ("shadowless_sphere", ("NoShadow",))):
        bs.SCENES[scene_name]()
        scene, log = _sync(bpy_module)
        assert log.warnings == []
        by_name = {m.name: i for i, m in enumerate(scene.materials)}
        table = MaterialTable(scene.materials)
        for name in materials:
            m = scene.materials[by_name[name]]
            assert m.program is not None, name
            assert table.closures.lobes[by_name[name]] & TRANSPARENT, name
        assert "lobe:transparent" in table.features


def test_mesh_attributes_are_exported_per_corner_as_rgba_where_a_program_reads_them(bpy_module):
    """Each named attribute the programs read has four columns (RGBA; a float attribute (f, f, f, 1),
    a vector (x, y, z, 1)); a corner colour is read per corner, a point one per vertex, a face one
    per face; an attribute a mesh lacks reads 0."""
    from ovtigre.testkit import blender_scenes as bs
    bs.SCENES["mesh_attributes"]()
    bpy = bpy_module
    scene, log = _sync(bpy)
    assert log.warnings == []
    library = next(m.program.library for m in scene.materials if m.program is not None)
    assert library.attributes == ["", "Paint", "Mask", "Offset"]        # in the order materials read them
    table = scene.attributes["attributes"]
    assert table.shape == (scene.triangle_count, 3, 16)
    names = [m.name for m in scene.materials]
    reads = {name: scene.material_ids == names.index(name) for name in ("Ground", "PaintedSphere", "MaskMix")}
    assert np.all(table[reads["Ground"]] == 0.0)                     # the floor has none: 0, as Cycles reads
    sphere = bpy.data.objects["Sphere"]
    paint = np.array([d.color[:] for d in sphere.data.color_attributes["Paint"].data])
    painted = table[reads["PaintedSphere"]][:, :, 4:8].reshape(-1, 4)
    assert np.allclose(np.sort(np.unique(np.round(painted, 5), axis=0), axis=0),
                       np.sort(np.unique(np.round(paint, 5), axis=0), axis=0))     # per vertex: every colour
    mask = table[reads["MaskMix"]][:, :, 8:12]
    assert set(np.unique(mask[..., 0])) == {0.0, 1.0} and np.all(mask[..., 0] == mask[..., 1])
    assert np.all(mask[..., 3] == 1.0)
    assert np.all(mask[:, 0] == mask[:, 1]) and np.all(mask[:, 0] == mask[:, 2])     # one value per face


def test_object_instancer_and_view_layer_attributes_equal_cycles_value_for_value(bpy_module, tmp_path):
    """The Attribute node's Object type (custom properties: a float, an int, a boolean, a 3- and a
    4-vector on the mesh data; the built-in colour, and a custom "color" over it; a missing name),
    Instancer (a collection instance's empty, and the plain object falling back to itself) and View
    Layer (a scene property): Color, then (Fac, Alpha, 0), as Emission colours, equal Cycles' own."""
    import bpy

    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene["mood"] = (0.3, 0.6, 0.2)
    kinds = {"OBJECT": "tint", "INSTANCER": "tint", "VIEW_LAYER": "mood"}
    colour = {}
    nodes = {}
    for kind in ("OBJECT", "INSTANCER", "VIEW_LAYER", "COLOUR"):
        mat = bpy.data.materials.new(kind)
        mat.use_nodes = True
        tree = mat.node_tree
        tree.nodes.clear()
        attr, emit = tree.nodes.new("ShaderNodeAttribute"), tree.nodes.new("ShaderNodeEmission")
        attr.attribute_type = "OBJECT" if kind == "COLOUR" else kind
        attr.attribute_name = "color" if kind == "COLOUR" else kinds[kind]
        combine = tree.nodes.new("ShaderNodeCombineXYZ")
        tree.links.new(attr.outputs["Fac"], combine.inputs["X"])
        tree.links.new(attr.outputs["Alpha"], combine.inputs["Y"])
        tree.links.new(attr.outputs["Color"], emit.inputs["Color"])
        tree.links.new(emit.outputs[0], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
        colour[kind], nodes[kind] = mat, (tree, attr, combine, emit)
    planes = [("OBJECT", {"tint": 0.3}, None), ("OBJECT", {"tint": (0.2, 0.5, 0.9)}, None),
              ("OBJECT", {"tint": 2}, None), ("OBJECT", {"tint": True}, None),
              ("OBJECT", {}, (0.1, 0.2, 0.3, 0.4)), ("OBJECT", {}, None), ("COLOUR", {}, None),
              ("COLOUR", {"color": (0.9, 0.8, 0.1)}, None), ("VIEW_LAYER", {}, None),
              ("INSTANCER", {"tint": (0.4, 0.1, 0.7)}, None)]
    for i, (kind, props, data_tint) in enumerate(planes):
        bpy.ops.mesh.primitive_plane_add(size=0.9, location=(i - 5.5, 0, 0))
        obj = bpy.context.active_object
        obj.color = (0.7, 0.2, 0.1, 0.5)
        for key, value in props.items():
            obj[key] = value
        if data_tint is not None:
            obj.data["tint"] = data_tint
        obj.data.materials.append(colour[kind])
    bpy.ops.mesh.primitive_plane_add(size=0.9)
    source = bpy.context.active_object
    source["tint"] = (0.05, 0.9, 0.3)
    source.data.materials.append(colour["INSTANCER"])
    bs.collection_instances(scene, source, "Inst", [((5.5, 0, 0), (0, 0, 0))])
    scene.objects["Inst0"]["tint"] = (0.8, 0.6, 0.2, 0.25)
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type, cam.data.ortho_scale, cam.location = "ORTHO", 12.0, (0, 0, 5)
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.resolution_x, scene.render.resolution_y = 120, 10
    for output in ("Color", "Fac and Alpha"):
        if output != "Color":
            for tree, _, combine, emit in nodes.values():
                tree.links.new(combine.outputs[0], emit.inputs["Color"])
        images = {}
        for engine in ("CYCLES", "OVTIGRE"):
            (bs.configure_cycles if engine == "CYCLES" else bs.configure_ovtigre)(scene, 1, 1)
            images[engine] = read_exr_rgb(bs.render_exr(scene, tmp_path / f"{engine}_{len(output)}.exr"))
        centres = images["CYCLES"][5, 5::10]
        assert len({tuple(np.round(c, 3)) for c in centres}) >= 9, centres     # the cases differ
        assert np.abs(images["OVTIGRE"][5, 5::10] - centres).max() < 1e-5, (output, images["OVTIGRE"][5, 5::10],
                                                                           centres)


def test_a_world_view_layer_attribute_folds_to_the_value_it_finds(bpy_module):
    """Without a warning: the view layer's property before the scene's, a constant world."""
    from ovtigre.addon.sync.log import SyncLog
    from ovtigre.addon.sync.world import sync_world
    from ovtigre.core.shader import ShaderLibrary
    bpy = bpy_module
    world = bpy.data.worlds.new("Sky")
    world.use_nodes = True
    tree = world.node_tree
    attr = tree.nodes.new("ShaderNodeAttribute")
    attr.attribute_type, attr.attribute_name = "VIEW_LAYER", "mood"
    tree.links.new(attr.outputs["Color"], tree.nodes["Background"].inputs["Color"])
    scene, view_layer = bpy.context.scene, bpy.context.view_layer
    view_layer["mood"], scene["mood"] = (0.1, 0.2, 0.3), (0.9, 0.9, 0.9)
    log = SyncLog()
    core_world = sync_world(world, log, ShaderLibrary(), view_layer=view_layer, scene=scene)
    assert log.warnings == []
    assert core_world.program is None and list(core_world.color) == pytest.approx([0.1, 0.2, 0.3])


def test_object_info_equals_cycles_value_for_value(bpy_module, tmp_path):
    """Object Info's Random, Alpha and Object Index (as an Emission colour, read at each object's
    centre through a box filter) equal Cycles' own for plain objects (Random from the name's hash)
    and for collection instances (their random ids). (Location and Color: object_info against Cycles.)"""
    import bpy

    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    mat = bpy.data.materials.new("Probe")
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    info, emit = tree.nodes.new("ShaderNodeObjectInfo"), tree.nodes.new("ShaderNodeEmission")
    combine = tree.nodes.new("ShaderNodeCombineXYZ")
    scale = tree.nodes.new("ShaderNodeMath")
    scale.operation, scale.inputs[1].default_value = "MULTIPLY", 0.1
    tree.links.new(info.outputs["Random"], combine.inputs["X"])
    tree.links.new(info.outputs["Alpha"], combine.inputs["Y"])
    tree.links.new(info.outputs["Object Index"], scale.inputs[0])
    tree.links.new(scale.outputs[0], combine.inputs["Z"])
    tree.links.new(combine.outputs[0], emit.inputs["Color"])
    tree.links.new(emit.outputs[0], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    for i, name in enumerate(("Alpha", "Cube.001", "Ünï")):
        bpy.ops.mesh.primitive_plane_add(size=0.9, location=(i - 2.5, 0, 0))
        obj = bpy.context.active_object
        obj.name, obj.color, obj.pass_index = name, (1, 1, 1, 0.25 * i), i + 1
        obj.data.materials.append(mat)
    bpy.ops.mesh.primitive_plane_add(size=0.9)
    plane = bpy.context.active_object
    plane.data.materials.append(mat)
    bs.collection_instances(scene, plane, "Inst", [((i + 0.5, 0, 0), (0, 0, 0)) for i in range(3)])
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type, cam.data.ortho_scale, cam.location = "ORTHO", 6.0, (0, 0, 5)
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.resolution_x, scene.render.resolution_y = 60, 10
    images = {}
    for engine in ("CYCLES", "OVTIGRE"):
        (bs.configure_cycles if engine == "CYCLES" else bs.configure_ovtigre)(scene, 1, 1)
        if engine == "CYCLES":
            scene.cycles.pixel_filter_type = "BOX"
        else:
            scene.ovtigre.filter_type = "BOX"
        images[engine] = read_exr_rgb(bs.render_exr(scene, tmp_path / f"{engine}.exr"))
    centres = images["CYCLES"][5, 5::10]
    assert len(set(np.round(centres[:, 0], 4))) == 6 and centres[:, 0].min() > 0      # six distinct randoms
    assert np.abs(images["OVTIGRE"][5, 5::10] - centres).max() < 1e-5, (images["OVTIGRE"][5, 5::10], centres)


def _emission_probe(bpy, name, build):
    """A material emitting x / 2 + 1/2 of the vector socket ``build(tree)`` returns."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    half = tree.nodes.new("ShaderNodeVectorMath")
    half.operation = "MULTIPLY_ADD"
    half.inputs[1].default_value, half.inputs[2].default_value = (0.5,) * 3, (0.5,) * 3
    emit = tree.nodes.new("ShaderNodeEmission")
    tree.links.new(build(tree), half.inputs[0])
    tree.links.new(half.outputs[0], emit.inputs["Color"])
    tree.links.new(emit.outputs[0], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    return mat


def _probe_sphere(bpy, mat, location=(0, 0, 0), rotation=(0, 0, 0), scale=(1, 1, 1)):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.45, location=location,
                                         rotation=rotation)
    bpy.ops.object.shade_smooth()
    obj = bpy.context.active_object
    obj.scale = scale
    obj.data.materials.append(mat)
    return obj


def _centre_values(scene, tmp_path, tag):
    """Cycles' image and ours, each pixel one sample at its centre (a Gaussian filter 0.01 pixels
    wide: a box is always one pixel wide), and the pixels well inside the objects."""
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    images = {}
    for engine in ("CYCLES", "OVTIGRE"):
        (bs.configure_cycles if engine == "CYCLES" else bs.configure_ovtigre)(scene, 1, 1)
        if engine == "CYCLES":
            scene.cycles.pixel_filter_type, scene.cycles.filter_width = "GAUSSIAN", 0.01
        else:
            scene.ovtigre.filter_type, scene.ovtigre.filter_width = "GAUSSIAN", 0.01
        images[engine] = read_exr_rgb(bs.render_exr(scene, tmp_path / f"{tag}_{engine}.exr"))
    ref = images["CYCLES"]
    covered = ref.sum(axis=2) > 0
    inner = covered.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            inner &= np.roll(np.roll(covered, dy, 0), dx, 1)
    return ref, images["OVTIGRE"], inner


def test_tangents_equal_cycles_value_for_value(bpy_module, tmp_path):
    """Geometry's Tangent (radial about Z), the Tangent node radial about X and Y and along the UV
    map, each as an Emission colour t / 2 + 1/2 on a sphere turned, scaled unevenly (radial ones:
    Cycles turns them by the normal transform) or mirrored, equal Cycles' own at the pixel centres.
    The radial field turns around its axis within a pixel there, so up to 2% of the spheres' inner
    pixels may differ."""
    import bpy
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    probes = (("Geometry", None, None, (0.7, 0.0, 0.4), (1.0, 0.6, 1.3)),
              ("Tangent", "RADIAL", "X", (0.3, 0.5, 0.0), (0.8, 0.8, 1.2)),
              ("Tangent", "UV_MAP", None, (0.9, 0.2, 0.6), (0.9, 0.9, 0.9)),
              ("Tangent", "RADIAL", "Y", (0.2, -0.4, 0.3), (-1.0, 1.0, 1.0)))
    for i, (kind, direction, axis, rotation, scale) in enumerate(probes):
        def tangent(tree, kind=kind, direction=direction, axis=axis):
            source = tree.nodes.new("ShaderNodeNewGeometry" if kind == "Geometry" else "ShaderNodeTangent")
            if direction:
                source.direction_type = direction
            if axis:
                source.axis = axis
            return source.outputs["Tangent"]
        _probe_sphere(bpy, _emission_probe(bpy, f"Probe{i}", tangent), (i - 1.5, 0, 0), rotation, scale)
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type, cam.data.ortho_scale, cam.location = "ORTHO", 4.0, (0, 0, 5)
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.resolution_x, scene.render.resolution_y = 80, 20
    ref, ours, inner = _centre_values(scene, tmp_path, "tangents")
    for i in range(4):
        cols = slice(20 * i, 20 * i + 20)
        mask = inner[:, cols]
        assert mask.sum() > 100
        err = np.abs(ours[:, cols] - ref[:, cols]).max(axis=2)[mask]
        assert np.mean(err < 2e-3) >= 0.98, (probes[i], np.sort(err)[-10:])


def _socket_of(tree, kind, output, inputs=None, **props):
    node = tree.nodes.new(kind)
    for key, value in props.items():
        setattr(node, key, value)
    for key, value in (inputs or {}).items():
        node.inputs[key].default_value = value
    return node.outputs[output]


def _scaled(tree, sock, k):
    """sock x k (a vector)."""
    node = tree.nodes.new("ShaderNodeVectorMath")
    node.operation, node.inputs[3].default_value = "SCALE", k
    tree.links.new(sock, node.inputs[0])
    return node.outputs[0]


def _value_vector(tree, a, b, k):
    node = tree.nodes.new("ShaderNodeCombineXYZ")
    tree.links.new(a, node.inputs[0])
    tree.links.new(b, node.inputs[1])
    return _scaled(tree, node.outputs[0], k)


def _transform_of_position(tree, frm, to, kind, k):
    position = _socket_of(tree, "ShaderNodeNewGeometry", "Position")
    node = tree.nodes.new("ShaderNodeVectorTransform")
    node.vector_type, node.convert_from, node.convert_to = kind, frm, to
    tree.links.new(position, node.inputs[0])
    return _scaled(tree, node.outputs[0], k)


def _transform_of(tree, frm, to, kind, vector):
    return _socket_of(tree, "ShaderNodeVectorTransform", "Vector", {"Vector": vector}, vector_type=kind,
                      convert_from=frm, convert_to=to)


def _normal_map(tree, space, color):
    return _socket_of(tree, "ShaderNodeNormalMap", "Normal", {"Color": color, "Strength": 0.8}, space=space)


TRANSFORM_PROBES = {
    "texcoord normal": lambda tree, empty: _socket_of(tree, "ShaderNodeTexCoord", "Normal"),
    "texcoord camera": lambda tree, empty: _scaled(tree, _socket_of(tree, "ShaderNodeTexCoord", "Camera"), 0.25),
    "texcoord window": lambda tree, empty: _socket_of(tree, "ShaderNodeTexCoord", "Window"),
    "texcoord object of an empty": lambda tree, empty: _scaled(
        tree, _socket_of(tree, "ShaderNodeTexCoord", "Object", object=empty), 0.5),
    "camera data view vector": lambda tree, empty: _socket_of(tree, "ShaderNodeCameraData", "View Vector"),
    "camera data depth, distance": lambda tree, empty: _value_vector(
        tree, _socket_of(tree, "ShaderNodeCameraData", "View Z Depth"),
        _socket_of(tree, "ShaderNodeCameraData", "View Distance"), 0.2),
    "world to object point": lambda tree, empty: _transform_of_position(tree, "WORLD", "OBJECT", "POINT", 0.8),
    "object to camera point": lambda tree, empty: _transform_of_position(tree, "OBJECT", "CAMERA", "POINT", 0.2),
    "camera to object normal": lambda tree, empty: _transform_of(tree, "CAMERA", "OBJECT", "NORMAL",
                                                                 (0.3, -0.5, 0.8)),
    "object to world vector": lambda tree, empty: _scaled(
        tree, _transform_of(tree, "OBJECT", "WORLD", "VECTOR", (1.0, 0.5, -0.2)), 0.5),
    "world to camera normal": lambda tree, empty: _transform_of(tree, "WORLD", "CAMERA", "NORMAL", (0.2, 0.9, 0.1)),
    "normal map object": lambda tree, empty: _normal_map(tree, "OBJECT", (0.7, 0.3, 0.8, 1.0)),
    "normal map blender object": lambda tree, empty: _normal_map(tree, "BLENDER_OBJECT", (0.6, 0.7, 0.2, 1.0)),
    "normal map blender world": lambda tree, empty: _normal_map(tree, "BLENDER_WORLD", (0.6, 0.7, 0.2, 1.0)),
}


@pytest.mark.parametrize("camera_type", ["PERSP", "ORTHO"])
def test_camera_and_object_spaces_equal_cycles_value_for_value(bpy_module, tmp_path, camera_type):
    """Texture Coordinate's Normal, Camera, Window and Object (of another object), Camera Data, Vector
    Transform between world, object and camera space for points, vectors and normals, and object-space
    normal maps, as Emission colours x / 2 + 1/2 on a sphere turned, scaled unevenly and moved, seen by
    a turned camera with lens shift: each equals Cycles' own at the pixel centres."""
    import bpy
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    empty = bpy.data.objects.new("Frame", None)
    empty.location, empty.rotation_euler, empty.scale = (0.4, -0.3, 0.2), (0.3, 0.8, -0.5), (1.5, 0.7, 1.0)
    scene.collection.objects.link(empty)
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type, cam.data.shift_x, cam.data.ortho_scale = camera_type, 0.08, 2.2
    cam.location, cam.rotation_euler = (0.9, -3.4, 1.6), (math.radians(66), 0.0, math.radians(14))
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    spheres = {}
    for name, build in TRANSFORM_PROBES.items():
        mat = _emission_probe(bpy, name, lambda tree, build=build: build(tree, empty))
        spheres[name] = _probe_sphere(bpy, mat, (0.2, 0.3, 0.4), (0.5, -0.3, 0.9), (1.2, 0.8, 1.0))
    for name, obj in spheres.items():
        for other in spheres.values():
            other.hide_render = other is not obj
        ref, ours, inner = _centre_values(scene, tmp_path, name.replace(" ", "_").replace(",", ""))
        assert inner.sum() > 150
        err = np.abs(ours - ref).max(axis=2)[inner]
        assert np.mean(err < 2e-3) >= 0.99, (name, np.sort(err)[-10:])


def _projected_image(tree, image, projection, blend, coordinates):
    node = tree.nodes.new("ShaderNodeTexImage")
    node.image, node.projection, node.projection_blend = image, projection, blend
    tree.links.new(_socket_of(tree, "ShaderNodeTexCoord", coordinates), node.inputs["Vector"])
    return node.outputs["Color"]


@pytest.mark.parametrize("projection,blend,coordinates", [("BOX", 0.0, "Object"), ("BOX", 0.35, "Object"),
                                                          ("BOX", 1.0, "Generated"), ("SPHERE", 0.0, "Generated"),
                                                          ("TUBE", 0.0, "Generated")])
def test_image_projections_equal_cycles_value_for_value(bpy_module, tmp_path, projection, blend, coordinates):
    """The Image Texture's Box (by the normal in object space: the sphere is turned and scaled
    unevenly; blends 0, 0.35 and 1), Sphere and Tube projections of a smooth 8-bit image, as an
    Emission colour, equal Cycles' own at the pixel centres (Box seams and the sphere's poles, where
    the face or the azimuth changes within a hair, may take up to 2% of the pixels)."""
    import bpy

    from ovtigre.testkit import (
        blender_scenes,  # noqa: F401 (shader_scenes is imported through it)
        shader_scenes,
    )
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    y, x = np.mgrid[0:32, 0:32] / 31.0
    pixels = np.stack([0.1 + 0.8 * x, 0.5 + 0.4 * np.sin(6 * y), 0.9 - 0.7 * x * y, np.ones_like(x)], axis=2)
    image = shader_scenes._image("Smooth", np.round(pixels * 255) / 255)
    mat = _emission_probe(bpy, "Projected", lambda tree: _projected_image(tree, image, projection, blend,
                                                                          coordinates))
    _probe_sphere(bpy, mat, (0.1, 0.0, 0.2), (0.6, -0.4, 0.9), (1.1, 0.8, 1.2))
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.location, cam.rotation_euler = (0.5, -3.0, 1.2), (math.radians(72), 0.0, math.radians(9))
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.resolution_x, scene.render.resolution_y = 48, 48
    ref, ours, inner = _centre_values(scene, tmp_path, projection)
    assert inner.sum() > 150
    err = np.abs(ours - ref).max(axis=2)[inner]
    assert np.mean(err < 2e-3) >= 0.98, np.sort(err)[-10:]
