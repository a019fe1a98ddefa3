"""Test scenes for shader node graphs, built as a Blender user builds them: textures through Mix and
Mapping nodes, procedural textures, ramps and math driving inputs, bump and normal maps.

Images are made here and packed into the .blend, so the scenes need no files on disk."""
import math

import bpy
import numpy as np

from . import blender_scenes as bs


def _image(name, pixels, colorspace="sRGB", float_buffer=False):
    """A packed image of (H, W, 4) ``pixels`` in [0, 1], rows from the bottom."""
    h, w = pixels.shape[:2]
    image = bpy.data.images.new(name, w, h, alpha=True, float_buffer=float_buffer)
    image.colorspace_settings.name = colorspace
    image.pixels.foreach_set(np.ascontiguousarray(pixels, np.float32).ravel())
    image.pack()
    return image


def _pattern(w, h, seed):
    """A small image of smooth colour gradients with a few hard edges: interpolation and extension
    modes differ on it."""
    y, x = np.mgrid[0:h, 0:w] / np.array([max(h - 1, 1), max(w - 1, 1)])[:, None, None]
    rng = np.random.default_rng(seed)
    noise = rng.random((h, w))
    rgba = np.stack([0.1 + 0.8 * x, 0.2 + 0.6 * (noise > 0.5), 0.9 - 0.7 * y, np.ones_like(x)], axis=2)
    return np.round(rgba * 255) / 255


def _material(name):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    return mat, tree, out


def _principled(tree, out, **inputs):
    bsdf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    for key, value in inputs.items():
        bsdf.inputs[key].default_value = value
    tree.links.new(bsdf.outputs[0], out.inputs["Surface"])
    return bsdf


def _principled_material(name, **inputs):
    """A material of one Principled BSDF with these inputs."""
    mat, tree, out = _material(name)
    _principled(tree, out, **inputs)
    return mat


def _mapping(tree, scale=(1, 1, 1), location=(0, 0, 0), rotation=(0, 0, 0), coordinates="UV"):
    coord = tree.nodes.new("ShaderNodeTexCoord")
    mapping = tree.nodes.new("ShaderNodeMapping")
    mapping.inputs["Scale"].default_value = scale
    mapping.inputs["Location"].default_value = location
    mapping.inputs["Rotation"].default_value = rotation
    tree.links.new(coord.outputs[coordinates], mapping.inputs["Vector"])
    return mapping


def _card(scene, name, location, size, material):
    """A square card standing on the floor, facing the camera (-y), with the primitive's UVs."""
    bpy.ops.mesh.primitive_plane_add(size=size, location=location, rotation=(math.radians(90), 0, 0))
    obj = bpy.context.active_object
    obj.name = name
    obj.data.materials.append(material)
    return obj


def _lit_stage(scene):
    """The studio (a floor, an area key light, a dim world), the camera facing a 2 x 2 wall of cards."""
    bs._studio(scene)
    scene.objects["Key"].data.energy = 50.0            # the cards stand close to the key light
    scene.camera.location, scene.camera.rotation_euler = (0.0, -3.0, 1.15), (math.radians(90), 0, 0)
    scene.camera.data.lens = 35


def image_textures():
    """Four cards, one Image Texture each through a Mapping that tiles it 2.5 times, so repetition,
    clamping, clipping and mirroring show: (Linear, Repeat) 8-bit sRGB behind a Mix node,
    (Closest, Extend) 8-bit Non-Color, (Cubic, Mirror) float, (Linear, Clip) 8-bit sRGB."""
    scene = bs._empty()
    _lit_stage(scene)
    cases = [("Linear", "REPEAT", "sRGB", False), ("Closest", "EXTEND", "Non-Color", False),
             ("Cubic", "MIRROR", "Linear Rec.709", True), ("Linear", "CLIP", "sRGB", False)]
    for i, (interp, ext, space, is_float) in enumerate(cases):
        mat, tree, out = _material(f"Tex{interp}{ext}")
        bsdf = _principled(tree, out, Roughness=0.6)
        tex = tree.nodes.new("ShaderNodeTexImage")
        tex.image = _image(f"pattern{i}", _pattern(6 + i, 5 + i, i), space, is_float)
        tex.interpolation, tex.extension = interp, ext
        mapping = _mapping(tree, scale=(2.5, 2.5, 1), location=(-0.75, -0.75, 0))
        tree.links.new(mapping.outputs[0], tex.inputs["Vector"])
        if i == 0:
            mix = tree.nodes.new("ShaderNodeMix")
            mix.data_type, mix.blend_type = "RGBA", "MULTIPLY"
            mix.inputs["Factor"].default_value = 0.7
            mix.inputs["B"].default_value = (1.0, 0.8, 0.5, 1.0)
            tree.links.new(tex.outputs["Color"], mix.inputs["A"])
            tree.links.new(mix.outputs["Result"], bsdf.inputs["Base Color"])
        else:
            tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
        _card(scene, f"Card{i}", (0.55 * (1 if i % 2 else -1), 0.0, 0.6 + 1.1 * (i // 2)), 1.0, mat)
    return scene


def procedural_textures():
    """In the studio: a checker floor (Generated coordinates); a glossy sphere whose roughness is a Color Ramp of a
    Math chain over the object's height; a sphere whose Mix Shader factor is a checker, mixing a
    red diffuse with a gold metal."""
    scene = bs._empty()
    bs._studio(scene)
    floor, tree, out = _material("CheckerFloor")
    bsdf = _principled(tree, out, Roughness=0.8)
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 50.0          # the 20 m floor's texture space: 0.4 m squares
    checker.inputs["Color1"].default_value = (0.8, 0.8, 0.75, 1)
    checker.inputs["Color2"].default_value = (0.1, 0.15, 0.3, 1)
    tree.links.new(checker.outputs["Color"], bsdf.inputs["Base Color"])
    ground = scene.objects["Plane"]
    ground.data.materials.clear()
    ground.data.materials.append(floor)

    ramp_mat, tree, out = _material("RampRoughness")
    bsdf = _principled(tree, out, **{"Base Color": (0.2, 0.6, 0.3, 1)})
    geometry = tree.nodes.new("ShaderNodeTexCoord")
    separate = tree.nodes.new("ShaderNodeSeparateXYZ")
    tree.links.new(geometry.outputs["Object"], separate.inputs[0])
    times = tree.nodes.new("ShaderNodeMath")
    times.operation = "MULTIPLY"
    times.inputs[1].default_value = 4.0
    tree.links.new(separate.outputs["Z"], times.inputs[0])
    wave = tree.nodes.new("ShaderNodeMath")
    wave.operation = "PINGPONG"
    wave.inputs[1].default_value = 1.0
    tree.links.new(times.outputs[0], wave.inputs[0])
    ramp = tree.nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].color = (0.05, 0.05, 0.05, 1)
    ramp.color_ramp.elements[1].color = (0.8, 0.8, 0.8, 1)
    ramp.color_ramp.elements.new(0.6).color = (0.3, 0.3, 0.3, 1)
    tree.links.new(wave.outputs[0], ramp.inputs["Fac"])
    tree.links.new(ramp.outputs["Color"], bsdf.inputs["Roughness"])
    bsdf.inputs["Metallic"].default_value = 0.0

    mix_mat, tree, out = _material("CheckerMix")
    red = tree.nodes.new("ShaderNodeBsdfDiffuse")
    red.inputs["Color"].default_value = (0.8, 0.1, 0.1, 1)
    gold = tree.nodes.new("ShaderNodeBsdfMetallic")
    gold.inputs["Base Color"].default_value = (1.0, 0.78, 0.34, 1)
    gold.inputs["Roughness"].default_value = 0.3
    mix = tree.nodes.new("ShaderNodeMixShader")
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 4.0
    tree.links.new(checker.outputs["Fac"], mix.inputs["Fac"])
    tree.links.new(red.outputs[0], mix.inputs[1])
    tree.links.new(gold.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [ramp_mat, mix_mat])
    return scene


def _normal_map_image():
    """A tangent-space normal map of smooth ripples: n = normalize(-dh/du, -dh/dv, 1) of
    h = 0.08 sin(2 pi 4 u) sin(2 pi 2 v), stored as (n + 1) / 2 (Non-Color floats)."""
    w, h = 128, 64
    v, u = (np.mgrid[0:h, 0:w] + 0.5) / np.array([h, w])[:, None, None]
    du = 0.08 * 8 * np.pi * np.cos(8 * np.pi * u) * np.sin(4 * np.pi * v)
    dv = 0.08 * 4 * np.pi * np.sin(8 * np.pi * u) * np.cos(4 * np.pi * v)
    n = np.stack([-du, -dv, np.ones_like(u)], axis=2)
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    return np.concatenate([(n + 1) / 2, np.ones((h, w, 1))], axis=2)


def bumped_spheres():
    """In the studio: a sphere bumped by sin of its object height (Math nodes), a sphere with the
    same bump chained into a second bump of a sine across x, and a sphere with a tangent-space
    Normal Map image."""
    scene = bs._empty()
    bs._studio(scene)

    def height(tree, axis, frequency):
        coord = tree.nodes.new("ShaderNodeTexCoord")
        separate = tree.nodes.new("ShaderNodeSeparateXYZ")
        tree.links.new(coord.outputs["Object"], separate.inputs[0])
        scale = tree.nodes.new("ShaderNodeMath")
        scale.operation = "MULTIPLY"
        scale.inputs[1].default_value = frequency
        tree.links.new(separate.outputs[axis], scale.inputs[0])
        sine = tree.nodes.new("ShaderNodeMath")
        sine.operation = "SINE"
        tree.links.new(scale.outputs[0], sine.inputs[0])
        return sine

    def bump(tree, source, distance, normal_from=None):
        node = tree.nodes.new("ShaderNodeBump")
        node.inputs["Distance"].default_value = distance
        tree.links.new(source.outputs[0], node.inputs["Height"])
        if normal_from is not None:
            tree.links.new(normal_from.outputs[0], node.inputs["Normal"])
        return node

    single, tree, out = _material("Bumped")
    bsdf = _principled(tree, out, **{"Base Color": (0.7, 0.5, 0.3, 1), "Roughness": 0.4})
    tree.links.new(bump(tree, height(tree, "Z", 25.0), 0.02).outputs[0], bsdf.inputs["Normal"])

    chained, tree, out = _material("Chained")
    bsdf = _principled(tree, out, **{"Base Color": (0.3, 0.5, 0.7, 1), "Roughness": 0.3})
    first = bump(tree, height(tree, "Z", 25.0), 0.02)
    second = bump(tree, height(tree, "X", 18.0), 0.03, normal_from=first)
    tree.links.new(second.outputs[0], bsdf.inputs["Normal"])

    mapped, tree, out = _material("NormalMapped")
    bsdf = _principled(tree, out, **{"Base Color": (0.6, 0.6, 0.6, 1), "Roughness": 0.35})
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.image = _image("ripples", _normal_map_image(), "Non-Color", float_buffer=True)
    nmap = tree.nodes.new("ShaderNodeNormalMap")
    tree.links.new(tex.outputs["Color"], nmap.inputs["Color"])
    tree.links.new(nmap.outputs[0], bsdf.inputs["Normal"])
    bs._sphere_row(scene, [single, chained, mapped])
    return scene


SCENES = {f.__name__: f for f in (image_textures, procedural_textures, bumped_spheres)}


def _sock(sockets, identifier):
    """A socket by identifier (the Mix node has an A, B and Result of each type)."""
    return next(x for x in sockets if x.identifier == identifier)


def _link(tree, a, b):
    tree.links.new(a, b)


def _mix_shader(tree, fac, a, b, into):
    """A Mix Shader of shader outputs a and b by ``fac``, into the socket ``into``."""
    mix = tree.nodes.new("ShaderNodeMixShader")
    _link(tree, fac, mix.inputs["Fac"])
    _link(tree, a, mix.inputs[1])
    _link(tree, b, mix.inputs[2])
    _link(tree, mix.outputs[0], into)
    return mix


def _node(tree, kind, **props):
    node = tree.nodes.new(kind)
    for key, value in props.items():
        if key.startswith("in_"):
            node.inputs[int(key[3:])].default_value = value
        else:
            setattr(node, key, value)
    return node


def node_zoo():
    """A 3 x 3 grid of spheres in the studio, each Principled BSDF driven by a different chain of the
    utility nodes the translator compiles, so each is held against Cycles once: colour adjustments,
    curves and ramps, vector math on the view and the normal, Fresnel and Layer Weight, HSV
    round trips, Map Range and Clamp, the Mix node's float and vector modes."""
    scene = bs._empty()
    bs._studio(scene)
    scene.camera.location, scene.camera.rotation_euler = (0.0, -2.3, 2.5), (math.radians(45), 0, 0)
    scene.camera.data.lens = 40
    materials = []

    # 1: Gamma and Bright/Contrast of a UV checker, through Hue/Saturation/Value; a Refraction BSDF
    # added to it.
    mat, tree, out = _material("Zoo1")
    bsdf = _principled(tree, out, Roughness=0.5)
    coord = _node(tree, "ShaderNodeTexCoord")
    checker = _node(tree, "ShaderNodeTexChecker", in_3=8.0)
    checker.inputs["Color1"].default_value = (0.9, 0.3, 0.1, 1)
    checker.inputs["Color2"].default_value = (0.1, 0.4, 0.8, 1)
    _link(tree, coord.outputs["UV"], checker.inputs["Vector"])
    gamma = _node(tree, "ShaderNodeGamma", in_1=1.8)
    _link(tree, checker.outputs["Color"], gamma.inputs["Color"])
    bright = _node(tree, "ShaderNodeBrightContrast", in_1=0.1, in_2=0.3)
    _link(tree, gamma.outputs[0], bright.inputs["Color"])
    hsv = _node(tree, "ShaderNodeHueSaturation", in_0=0.6, in_1=1.3, in_2=0.9, in_3=0.8)
    _link(tree, bright.outputs[0], hsv.inputs["Color"])
    _link(tree, hsv.outputs[0], bsdf.inputs["Base Color"])
    refraction = _node(tree, "ShaderNodeBsdfRefraction", distribution="GGX")
    refraction.inputs["Color"].default_value = (0.3, 0.3, 0.3, 1)
    refraction.inputs["Roughness"].default_value = 0.25
    add = _node(tree, "ShaderNodeAddShader")
    _link(tree, bsdf.outputs[0], add.inputs[0])
    _link(tree, refraction.outputs[0], add.inputs[1])
    _link(tree, add.outputs[0], out.inputs["Surface"])
    materials.append(mat)

    # 2: an RGB Curves and an Invert over a gradient made of the object's height (Separate XYZ,
    # Combine Color in HSV).
    mat, tree, out = _material("Zoo2")
    bsdf = _principled(tree, out, Roughness=0.4)
    coord = _node(tree, "ShaderNodeTexCoord")
    sep = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, coord.outputs["Generated"], sep.inputs[0])
    comb = _node(tree, "ShaderNodeCombineColor", mode="HSV", in_1=0.7, in_2=0.8)
    _link(tree, sep.outputs["Z"], comb.inputs[0])
    curves = _node(tree, "ShaderNodeRGBCurve")
    red = curves.mapping.curves[0]
    red.points.new(0.4, 0.8)
    curves.mapping.curves[3].points.new(0.5, 0.3)
    curves.mapping.update()
    _link(tree, comb.outputs[0], curves.inputs["Color"])
    invert = _node(tree, "ShaderNodeInvert", in_0=0.3)
    _link(tree, curves.outputs[0], invert.inputs["Color"])
    _link(tree, invert.outputs[0], bsdf.inputs["Base Color"])
    materials.append(mat)

    # 3: Fresnel into a float Mix of two roughnesses; Layer Weight's Facing as a MixRGB factor.
    mat, tree, out = _material("Zoo3")
    bsdf = _principled(tree, out)
    fresnel = _node(tree, "ShaderNodeFresnel", in_0=1.6)
    mix = _node(tree, "ShaderNodeMix", data_type="FLOAT")
    mix.inputs["A"].default_value, mix.inputs["B"].default_value = 0.7, 0.1
    _link(tree, fresnel.outputs[0], mix.inputs["Factor"])
    _link(tree, mix.outputs["Result"], bsdf.inputs["Roughness"])
    weight = _node(tree, "ShaderNodeLayerWeight", in_0=0.3)
    mixrgb = _node(tree, "ShaderNodeMixRGB", blend_type="SCREEN")
    mixrgb.inputs["Color1"].default_value = (0.1, 0.5, 0.2, 1)
    mixrgb.inputs["Color2"].default_value = (0.9, 0.8, 0.2, 1)
    _link(tree, weight.outputs["Facing"], mixrgb.inputs["Fac"])
    _link(tree, mixrgb.outputs[0], bsdf.inputs["Base Color"])
    materials.append(mat)

    # 4: Vector Math on the Geometry node (normal . incoming, a cross product's length) into Map Range
    # and a Color Ramp with constant interpolation.
    mat, tree, out = _material("Zoo4")
    bsdf = _principled(tree, out, Roughness=0.6)
    geo = _node(tree, "ShaderNodeNewGeometry")
    dot = _node(tree, "ShaderNodeVectorMath", operation="DOT_PRODUCT")
    _link(tree, geo.outputs["Normal"], dot.inputs[0])
    _link(tree, geo.outputs["Incoming"], dot.inputs[1])
    rng = _node(tree, "ShaderNodeMapRange", interpolation_type="SMOOTHSTEP", in_1=0.2, in_2=0.9)
    _link(tree, dot.outputs["Value"], rng.inputs[0])
    ramp = _node(tree, "ShaderNodeValToRGB")
    ramp.color_ramp.interpolation = "CONSTANT"
    ramp.color_ramp.elements.new(0.5).color = (0.8, 0.2, 0.6, 1)
    _link(tree, rng.outputs[0], ramp.inputs["Fac"])
    _link(tree, ramp.outputs["Color"], bsdf.inputs["Base Color"])
    cross = _node(tree, "ShaderNodeVectorMath", operation="CROSS_PRODUCT")
    _link(tree, geo.outputs["Normal"], cross.inputs[0])
    _link(tree, geo.outputs["True Normal"], cross.inputs[1])
    length = _node(tree, "ShaderNodeVectorMath", operation="LENGTH")
    _link(tree, cross.outputs[0], length.inputs[0])
    add = _node(tree, "ShaderNodeMath", operation="ADD", in_1=0.1)
    _link(tree, length.outputs["Value"], add.inputs[0])
    materials.append(mat)

    # 5: a Float Curve of the object's x, clamped (range mode), as metallic; a quadratic-sphere
    # Gradient of the object's coordinates as roughness.
    mat, tree, out = _material("Zoo5")
    bsdf = _principled(tree, out, **{"Base Color": (0.9, 0.6, 0.3, 1), "Roughness": 0.3})
    coord = _node(tree, "ShaderNodeTexCoord")
    sep = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, coord.outputs["Object"], sep.inputs[0])
    fcurve = _node(tree, "ShaderNodeFloatCurve")
    fcurve.mapping.curves[0].points.new(0.5, 0.9)
    fcurve.mapping.update()
    scale = _node(tree, "ShaderNodeMath", operation="MULTIPLY_ADD", in_1=1.2, in_2=0.5)
    _link(tree, sep.outputs["X"], scale.inputs[0])
    _link(tree, scale.outputs[0], fcurve.inputs["Value"])
    clamp = _node(tree, "ShaderNodeClamp", clamp_type="RANGE", in_1=0.9, in_2=0.1)
    _link(tree, fcurve.outputs[0], clamp.inputs[0])
    _link(tree, clamp.outputs[0], bsdf.inputs["Metallic"])
    radial = _node(tree, "ShaderNodeTexGradient", gradient_type="QUADRATIC_SPHERE")
    scaled = _node(tree, "ShaderNodeMapping")
    scaled.inputs["Scale"].default_value = (2.5, 2.5, 2.5)
    _link(tree, coord.outputs["Object"], scaled.inputs["Vector"])
    _link(tree, scaled.outputs[0], radial.inputs["Vector"])
    _link(tree, radial.outputs["Fac"], bsdf.inputs["Roughness"])
    materials.append(mat)

    # 6: Vector Curves of the Reflection vector as the base colour (it changes with the view).
    mat, tree, out = _material("Zoo6")
    bsdf = _principled(tree, out, Roughness=0.5)
    coord = _node(tree, "ShaderNodeTexCoord")
    absolute = _node(tree, "ShaderNodeVectorMath", operation="ABSOLUTE")
    _link(tree, coord.outputs["Reflection"], absolute.inputs[0])
    vcurves = _node(tree, "ShaderNodeVectorCurve")
    vcurves.mapping.curves[2].points.new(0.3, 0.8)
    vcurves.mapping.update()
    _link(tree, absolute.outputs[0], vcurves.inputs["Vector"])
    _link(tree, vcurves.outputs[0], bsdf.inputs["Base Color"])
    materials.append(mat)

    # 7: Separate Color (HSV) of an image, recombined with Combine XYZ, through a Vector Mapping into
    # a checker.
    mat, tree, out = _material("Zoo7")
    bsdf = _principled(tree, out, Roughness=0.45)
    tex = _node(tree, "ShaderNodeTexImage")
    tex.image = _image("zoo", _pattern(5, 4, 7))
    sep = _node(tree, "ShaderNodeSeparateColor", mode="HSV")
    _link(tree, tex.outputs["Color"], sep.inputs[0])
    comb = _node(tree, "ShaderNodeCombineXYZ")
    _link(tree, sep.outputs[0], comb.inputs[0])
    _link(tree, sep.outputs[2], comb.inputs[1])
    mapping = _node(tree, "ShaderNodeMapping", vector_type="VECTOR")
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, 0.5)
    mapping.inputs["Scale"].default_value = (3.0, 3.0, 3.0)
    _link(tree, comb.outputs[0], mapping.inputs["Vector"])
    checker = _node(tree, "ShaderNodeTexChecker", in_3=2.0)
    _link(tree, mapping.outputs[0], checker.inputs["Vector"])
    _link(tree, checker.outputs["Color"], bsdf.inputs["Base Color"])
    materials.append(mat)

    # 8: RGB to BW and a non-uniform vector Mix: a grey level blends two vectors per axis, its Z the
    # roughness; MULTIPLY blend of the image with an RGB node.
    mat, tree, out = _material("Zoo8")
    bsdf = _principled(tree, out)
    tex = _node(tree, "ShaderNodeTexImage", interpolation="Closest")
    tex.image = bpy.data.images["zoo"]
    bw = _node(tree, "ShaderNodeRGBToBW")
    _link(tree, tex.outputs["Color"], bw.inputs[0])
    vmix = _node(tree, "ShaderNodeMix", data_type="VECTOR", factor_mode="NON_UNIFORM")
    _sock(vmix.inputs, "A_Vector").default_value = (0.2, 0.2, 0.2)
    _sock(vmix.inputs, "B_Vector").default_value = (0.9, 0.1, 0.8)
    _link(tree, bw.outputs[0], _sock(vmix.inputs, "Factor_Vector"))
    sep = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, _sock(vmix.outputs, "Result_Vector"), sep.inputs[0])
    _link(tree, sep.outputs["Z"], bsdf.inputs["Roughness"])
    rgb = _node(tree, "ShaderNodeRGB")
    rgb.outputs[0].default_value = (0.9, 0.7, 0.4, 1)
    mul = _node(tree, "ShaderNodeMix", data_type="RGBA", blend_type="MULTIPLY", clamp_result=True)
    mul.inputs["Factor"].default_value = 0.9
    _link(tree, tex.outputs["Color"], _sock(mul.inputs, "A_Color"))
    _link(tree, rgb.outputs[0], _sock(mul.inputs, "B_Color"))
    _link(tree, _sock(mul.outputs, "Result_Color"), bsdf.inputs["Base Color"])
    materials.append(mat)

    # 9: a UV Map node into an Image Texture through Mapping (Texture type); its hue shifted by a
    # Value and wrapped (Math), through Separate and Combine Color in HSV.
    mat, tree, out = _material("Zoo9")
    bsdf = _principled(tree, out, Roughness=0.5)
    uv = _node(tree, "ShaderNodeUVMap")
    mapping = _node(tree, "ShaderNodeMapping", vector_type="TEXTURE")
    mapping.inputs["Location"].default_value = (0.2, 0.1, 0.0)
    mapping.inputs["Scale"].default_value = (0.5, 0.5, 1.0)
    _link(tree, uv.outputs[0], mapping.inputs["Vector"])
    tex = _node(tree, "ShaderNodeTexImage", extension="MIRROR")
    tex.image = bpy.data.images["zoo"]
    _link(tree, mapping.outputs[0], tex.inputs["Vector"])
    sep_hsv = _node(tree, "ShaderNodeSeparateColor", mode="HSV")
    _link(tree, tex.outputs["Color"], sep_hsv.inputs[0])
    value = _node(tree, "ShaderNodeValue")
    value.outputs[0].default_value = 0.35
    hue = _node(tree, "ShaderNodeMath", operation="WRAP", in_1=1.0, in_2=0.0)
    shift = _node(tree, "ShaderNodeMath", operation="ADD")
    _link(tree, sep_hsv.outputs[0], shift.inputs[0])
    _link(tree, value.outputs[0], shift.inputs[1])
    _link(tree, shift.outputs[0], hue.inputs[0])
    comb_hsv = _node(tree, "ShaderNodeCombineColor", mode="HSV")
    _link(tree, hue.outputs[0], comb_hsv.inputs[0])
    _link(tree, sep_hsv.outputs[1], comb_hsv.inputs[1])
    _link(tree, sep_hsv.outputs[2], comb_hsv.inputs[2])
    _link(tree, comb_hsv.outputs[0], bsdf.inputs["Base Color"])
    materials.append(mat)

    for i, m in enumerate(materials):
        row, col = divmod(i, 3)
        bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.33,
                                             location=(0.75 * (col - 1), 0.75 * (row - 1), 0.33))
        bpy.ops.object.shade_smooth()
        bpy.context.active_object.data.materials.append(m)
    return scene


SCENES["node_zoo"] = node_zoo


def rough_diffuse():
    """Oren-Nayar in the studio: Diffuse BSDFs at roughness 0.5 and 1 (one of them textured by a
    checker), a Principled BSDF with Diffuse Roughness 0.8, and a smooth Diffuse beside them."""
    scene = bs._empty()
    bs._studio(scene)
    half, tree, out = _material("Rough05")
    d = _node(tree, "ShaderNodeBsdfDiffuse", in_1=0.5)
    d.inputs["Color"].default_value = (0.8, 0.5, 0.3, 1)
    _link(tree, d.outputs[0], out.inputs["Surface"])
    full, tree, out = _material("Rough1")
    d = _node(tree, "ShaderNodeBsdfDiffuse", in_1=1.0)
    checker = _node(tree, "ShaderNodeTexChecker", in_3=6.0)
    checker.inputs["Color1"].default_value = (0.9, 0.9, 0.9, 1)
    checker.inputs["Color2"].default_value = (0.3, 0.6, 0.9, 1)
    _link(tree, checker.outputs["Color"], d.inputs["Color"])
    _link(tree, d.outputs[0], out.inputs["Surface"])
    principled, tree, out = _material("RoughPrincipled")
    _principled(tree, out, **{"Base Color": (0.3, 0.7, 0.4, 1), "Roughness": 0.4, "Diffuse Roughness": 0.8})
    smooth, tree, out = _material("Smooth")
    d = _node(tree, "ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (0.8, 0.5, 0.3, 1)
    _link(tree, d.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [half, full, principled, smooth])
    return scene


SCENES["rough_diffuse"] = rough_diffuse


def _leaf_image(n=48):
    """A leaf's RGBA: opaque inside a pointed outline (darker along the midrib), alpha 0 outside;
    the colour runs on outside the outline, so the filtered edge mixes alpha only."""
    y, x = (np.mgrid[0:n, 0:n] + 0.5) / n * 2.0 - 1.0
    width = 0.55 * np.clip(1.0 - y * y, 0.0, None) ** 0.8 * (1.0 - 0.25 * y)
    inside = np.abs(x) < width
    rib = np.exp(-(x / 0.05) ** 2)
    green = np.stack([0.25 - 0.1 * rib, 0.55 - 0.2 * rib, 0.12 + 0 * x], axis=2)
    return np.concatenate([green, inside[..., None].astype(float)], axis=2)


def transparent_cards():
    """Transparency as artists use it, in the studio: a leaf card (an 8-bit RGBA image on Principled
    Base Color and Alpha) casting a leaf-shaped shadow; a card mixing a diffuse and a tinted
    Transparent BSDF by a Checker (coloured checker shadows)."""
    scene = bs._empty()
    bs._studio(scene)
    leaf, tree, out = _material("Leaf")
    bsdf = _principled(tree, out, Roughness=0.5)
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.image = _image("leaf", _leaf_image())
    coord = tree.nodes.new("ShaderNodeTexCoord")
    tree.links.new(coord.outputs["UV"], tex.inputs["Vector"])
    tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    tree.links.new(tex.outputs["Alpha"], bsdf.inputs["Alpha"])
    card = _card(scene, "LeafCard", (-0.7, 0.2, 0.75), 1.2, leaf)
    card.rotation_euler = (math.radians(35), 0.0, math.radians(-15))

    tinted, tree, out = _material("CheckerGel")
    matte = tree.nodes.new("ShaderNodeBsdfDiffuse")
    matte.inputs["Color"].default_value = (0.8, 0.8, 0.8, 1)
    gel = tree.nodes.new("ShaderNodeBsdfTransparent")
    gel.inputs["Color"].default_value = (0.9, 0.45, 0.15, 1)
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 3.0
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(checker.outputs["Fac"], mix.inputs["Fac"])
    tree.links.new(matte.outputs[0], mix.inputs[1])
    tree.links.new(gel.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    gel_card = _card(scene, "GelCard", (0.75, 0.4, 0.75), 1.0, tinted)
    gel_card.rotation_euler = (math.radians(40), 0.0, math.radians(20))
    return scene


def shadowless_sphere():
    """The artist's trick for an object that casts no shadow: a Mix Shader by Light Path's Is Shadow
    Ray into a Transparent BSDF, on a floating sphere beside an ordinary one. Shadow rays see the
    first as clear, BSDF rays as blue: the picture depends on how a renderer mixes the two (Cycles'
    MIS), so this scene is compared with Cycles but left out of the estimators' agreement."""
    scene = bs._empty()
    bs._studio(scene)
    ghost, tree, out = _material("NoShadow")
    blue = tree.nodes.new("ShaderNodeBsdfDiffuse")
    blue.inputs["Color"].default_value = (0.2, 0.4, 0.8, 1)
    clear = tree.nodes.new("ShaderNodeBsdfTransparent")
    path = tree.nodes.new("ShaderNodeLightPath")
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(path.outputs["Is Shadow Ray"], mix.inputs["Fac"])
    tree.links.new(blue.outputs[0], mix.inputs[1])
    tree.links.new(clear.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.3, location=(0.0, -0.3, 0.6))
    sphere = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    sphere.data.materials.append(ghost)
    plain = bs.diffuse_material("Plain", (0.8, 0.4, 0.2))
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.3, location=(0.8, -0.3, 0.6))
    bpy.ops.object.shade_smooth()
    bpy.context.active_object.data.materials.append(plain)
    return scene


SCENES["transparent_cards"] = transparent_cards
SCENES["shadowless_sphere"] = shadowless_sphere


def _painted(obj, seed):
    """Mesh attributes as painting and geometry nodes leave them: a corner byte colour (the render
    colour attribute), a point float colour, a face float and a point vector."""
    mesh = obj.data
    rng = np.random.default_rng(seed)
    col = mesh.color_attributes.new("Col", "BYTE_COLOR", "CORNER")
    col.data.foreach_set("color", rng.random(4 * len(col.data)).astype(np.float32))
    mesh.color_attributes.render_color_index = mesh.color_attributes.active_color_index = 0
    paint = mesh.color_attributes.new("Paint", "FLOAT_COLOR", "POINT")
    co = np.array([v.co[:] for v in mesh.vertices])
    rgba = np.concatenate([0.5 + 0.5 * np.sin(3 * co), np.ones((len(co), 1))], axis=1)
    paint.data.foreach_set("color", rgba.astype(np.float32).ravel())
    mask = mesh.attributes.new("Mask", "FLOAT", "FACE")
    mask.data.foreach_set("value", (rng.random(len(mask.data)) > 0.5).astype(np.float32))
    offset = mesh.attributes.new("Offset", "FLOAT_VECTOR", "POINT")
    offset.data.foreach_set("vector", (co * np.array([1.0, -0.5, 2.0])).astype(np.float32).ravel())


def _attribute_node(tree, name, output):
    node = tree.nodes.new("ShaderNodeAttribute")
    node.attribute_name = name
    return node.outputs[output]


def mesh_attributes():
    """Mesh attributes driving materials, in the studio: a card whose Base Color is its Color Attribute
    (the render colour, no name given), a sphere coloured by a point colour through an Attribute
    node and a card mixing a diffuse and a glossy by a face mask, its colour a point vector (turned
    by a Vector Rotate, mapped by a vector Map Range)."""
    scene = bs._empty()
    _lit_stage(scene)
    card_mat, tree, out = _material("VertexColour")
    bsdf = _principled(tree, out, Roughness=0.7)
    tree.links.new(tree.nodes.new("ShaderNodeVertexColor").outputs["Color"], bsdf.inputs["Base Color"])
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=7, y_subdivisions=7, size=1.0, location=(-0.55, 0.0, 1.7),
                                    rotation=(math.radians(90), 0, 0))
    _painted(bpy.context.active_object, 1)
    bpy.context.active_object.data.materials.append(card_mat)

    sphere_mat, tree, out = _material("PaintedSphere")
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    tree.links.new(_attribute_node(tree, "Paint", "Color"), diffuse.inputs["Color"])
    tree.links.new(diffuse.outputs[0], out.inputs["Surface"])
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=0.45, location=(0.55, 0.0, 0.6))
    bpy.ops.object.shade_smooth()
    _painted(bpy.context.active_object, 2)
    bpy.context.active_object.data.materials.append(sphere_mat)

    mix_mat, tree, out = _material("MaskMix")
    red = tree.nodes.new("ShaderNodeBsdfDiffuse")
    rotate = tree.nodes.new("ShaderNodeVectorRotate")
    rotate.rotation_type = "Z_AXIS"
    rotate.inputs["Angle"].default_value = 0.7
    tree.links.new(_attribute_node(tree, "Offset", "Vector"), rotate.inputs["Vector"])
    absolute = tree.nodes.new("ShaderNodeVectorMath")
    absolute.operation = "ABSOLUTE"
    tree.links.new(rotate.outputs[0], absolute.inputs[0])
    to_colour = tree.nodes.new("ShaderNodeMapRange")
    to_colour.data_type, to_colour.interpolation_type = "FLOAT_VECTOR", "SMOOTHSTEP"
    sockets = {sock.identifier: sock for sock in to_colour.inputs}
    sockets["To_Min_FLOAT3"].default_value = (0.1, 0.05, 0.02)
    sockets["To_Max_FLOAT3"].default_value = (0.9, 0.6, 0.3)
    tree.links.new(absolute.outputs[0], to_colour.inputs["Vector"])
    tree.links.new(to_colour.outputs["Vector"], red.inputs["Color"])
    shiny = tree.nodes.new("ShaderNodeBsdfGlossy")
    shiny.inputs["Roughness"].default_value = 0.3
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(_attribute_node(tree, "Mask", "Fac"), mix.inputs["Fac"])
    tree.links.new(red.outputs[0], mix.inputs[1])
    tree.links.new(shiny.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=5, y_subdivisions=5, size=1.0, location=(-0.55, 0.0, 0.6),
                                    rotation=(math.radians(90), 0, 0))
    _painted(bpy.context.active_object, 3)
    bpy.context.active_object.data.materials.append(mix_mat)
    return scene


SCENES["mesh_attributes"] = mesh_attributes


def _checker_mix(tree, scale, a, b, into):
    """A float Mix of a and b by a Checker's factor, into the socket ``into`` (squares of each); the checker."""
    checker = _node(tree, "ShaderNodeTexChecker", in_3=scale)
    mix = _node(tree, "ShaderNodeMix", data_type="FLOAT")
    _sock(mix.inputs, "A_Float").default_value = a
    _sock(mix.inputs, "B_Float").default_value = b
    _link(tree, checker.outputs["Fac"], _sock(mix.inputs, "Factor_Float"))
    _link(tree, _sock(mix.outputs, "Result_Float"), into)
    return checker


def coated_spheres():
    """The Principled coat, in the studio: a clear-coated red plastic (a car paint's gloss), a coated
    rough gold, a tinted coat over white, and a coat whose weight a checker sets through a Mix node
    (coated and bare squares) with its roughness from a Math node."""
    scene = bs._empty()
    bs._studio(scene)
    paint = _principled_material("CarPaint", **{"Base Color": (0.6, 0.05, 0.04, 1), "Roughness": 0.5,
                                                "Coat Weight": 1.0, "Coat Roughness": 0.05})
    gold = _principled_material("CoatedGold", **{"Base Color": (1.0, 0.78, 0.34, 1), "Metallic": 1.0,
                                                 "Roughness": 0.45, "Coat Weight": 0.8, "Coat Roughness": 0.15,
                                                 "Coat IOR": 1.6})
    tinted = _principled_material("TintedCoat", **{"Base Color": (0.9, 0.9, 0.9, 1), "Roughness": 0.6,
                                                   "Coat Weight": 1.0, "Coat Roughness": 0.25,
                                                   "Coat Tint": (0.9, 0.45, 0.1, 1)})
    patchy, tree, out = _material("PatchyCoat")
    bsdf = _principled(tree, out, **{"Base Color": (0.1, 0.25, 0.7, 1), "Roughness": 0.7})
    checker = _checker_mix(tree, 5.0, 0.15, 1.0, bsdf.inputs["Coat Weight"])
    rough = _node(tree, "ShaderNodeMath", operation="MULTIPLY_ADD", in_1=0.3, in_2=0.02)
    _link(tree, checker.outputs["Fac"], rough.inputs[0])
    _link(tree, rough.outputs[0], bsdf.inputs["Coat Roughness"])
    bs._sphere_row(scene, [paint, gold, tinted, patchy])
    return scene


SCENES["coated_spheres"] = coated_spheres


def coated_emitters():
    """Emission under a coat, which Cycles dims and tints as the layers below it: a glowing orange
    Principled sphere under a tinted coat, and a Principled panel whose checker emission is under a
    partial clear coat, lighting a dim studio's floor (camera rays and light samples both see them
    through the coat)."""
    scene = bs._empty()
    bs._studio(scene, world_color=(0.03, 0.03, 0.04))
    scene.objects["Key"].data.energy = 20.0
    glow = _principled_material("CoatedGlow", **{"Base Color": (0.2, 0.2, 0.2, 1), "Roughness": 0.5,
                                                 "Emission Color": (1.0, 0.5, 0.2, 1), "Emission Strength": 4.0,
                                                 "Coat Weight": 1.0, "Coat Roughness": 0.1,
                                                 "Coat Tint": (0.5, 0.7, 1.0, 1)})
    panel, tree, out = _material("CoatedPanel")
    bsdf = _principled(tree, out, **{"Base Color": (0.1, 0.1, 0.1, 1), "Emission Strength": 6.0,
                                     "Coat Weight": 0.8, "Coat Roughness": 0.2, "Coat IOR": 1.7})
    checker = _node(tree, "ShaderNodeTexChecker", in_3=3.0)
    _sock(checker.inputs, "Color1").default_value = (1.0, 0.9, 0.6, 1)
    _sock(checker.inputs, "Color2").default_value = (0.2, 0.4, 1.0, 1)
    _link(tree, checker.outputs["Color"], bsdf.inputs["Emission Color"])
    bs._sphere_row(scene, [glow, bs.diffuse_material("Grey", (0.6, 0.6, 0.6))])
    _card(scene, "Panel", (0.9, 0.4, 0.45), 0.7, panel).rotation_euler[2] = math.radians(-30)
    return scene


SCENES["coated_emitters"] = coated_emitters


def sheen_fabrics():
    """Sheen as artists use it for cloth, in the studio with a rim light behind the row: a dark red
    velvet (a Principled sheen over a rough base, its weave a noise Bump), a satin whose sheen lies
    over a coat, a blue cloth whose sheen a checker sets through a Mix node, and a Sheen BSDF mixed
    half and half with a green Diffuse BSDF."""
    scene = bs._empty()
    bs._studio(scene)
    bs._light(scene, "Rim", "AREA", (0.3, 2.2, 1.6), (-62, 0, 0), shape="RECTANGLE", size=2.5, size_y=0.6,
              energy=120.0)
    velvet, tree, out = _material("Velvet")
    bsdf = _principled(tree, out, **{"Base Color": (0.15, 0.02, 0.05, 1), "Roughness": 0.8, "Sheen Weight": 1.0,
                                     "Sheen Roughness": 0.4, "Sheen Tint": (1.0, 0.7, 0.8, 1)})
    weave = _node(tree, "ShaderNodeTexNoise", in_2=40.0)
    bump = _node(tree, "ShaderNodeBump", in_0=0.3)
    _link(tree, weave.outputs["Fac"], bump.inputs["Height"])
    _link(tree, bump.outputs["Normal"], bsdf.inputs["Normal"])
    satin = _principled_material("Satin", **{"Base Color": (0.8, 0.6, 0.2, 1), "Roughness": 0.5, "Coat Weight": 0.6,
                                             "Coat Roughness": 0.2, "Sheen Weight": 0.8, "Sheen Roughness": 0.2})
    cloth, tree, out = _material("PatchyCloth")
    bsdf = _principled(tree, out, **{"Base Color": (0.05, 0.1, 0.4, 1), "Roughness": 0.9, "Sheen Roughness": 0.6,
                                     "Sheen Tint": (0.8, 0.9, 1.0, 1)})
    _checker_mix(tree, 4.0, 0.0, 1.0, bsdf.inputs["Sheen Weight"])
    mixed, tree, out = _material("SheenBSDF")
    sheen = _node(tree, "ShaderNodeBsdfSheen")
    sheen.inputs["Color"].default_value = (0.9, 0.95, 0.8, 1)
    sheen.inputs["Roughness"].default_value = 0.3
    green = _node(tree, "ShaderNodeBsdfDiffuse")
    green.inputs["Color"].default_value = (0.05, 0.3, 0.08, 1)
    half = _node(tree, "ShaderNodeMixShader", in_0=0.5)
    _link(tree, green.outputs[0], half.inputs[1])
    _link(tree, sheen.outputs[0], half.inputs[2])
    _link(tree, half.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [velvet, satin, cloth, mixed])
    return scene


SCENES["sheen_fabrics"] = sheen_fabrics


def coat_normals():
    """Coats with normals of their own, close up in the studio under a small bright lamp whose
    highlight the coats show: a metallic base tiled by a Normal Map (a checker of two tilts as its
    colour) under a smooth clear coat (Coat Normal unlinked: the smooth surface), and a faceted coat
    (the same Normal Map on Coat Normal) over a smooth dark red base, with a sheen over it."""
    scene = bs._empty()
    bs._studio(scene)
    scene.camera.data.lens = 70
    bs._light(scene, "Spot", "POINT", (0.6, -1.6, 1.8), shadow_soft_size=0.08, energy=60.0)

    def facets(tree, into):
        checker = _node(tree, "ShaderNodeTexChecker", in_3=4.0)
        _sock(checker.inputs, "Color1").default_value = (0.8, 0.5, 0.8, 1)
        _sock(checker.inputs, "Color2").default_value = (0.2, 0.5, 0.8, 1)
        normal_map = _node(tree, "ShaderNodeNormalMap")
        _link(tree, checker.outputs["Color"], normal_map.inputs["Color"])
        _link(tree, normal_map.outputs["Normal"], into)

    tiled, tree, out = _material("TiledMetal")
    bsdf = _principled(tree, out, **{"Base Color": (0.05, 0.12, 0.45, 1), "Metallic": 0.8, "Roughness": 0.3,
                                     "Coat Weight": 1.0, "Coat Roughness": 0.05})
    facets(tree, bsdf.inputs["Normal"])
    faceted, tree, out = _material("FacetedCoat")
    bsdf = _principled(tree, out, **{"Base Color": (0.25, 0.02, 0.02, 1), "Roughness": 0.5, "Coat Weight": 1.0,
                                     "Coat Roughness": 0.05, "Sheen Weight": 0.4, "Sheen Roughness": 0.3})
    facets(tree, bsdf.inputs["Coat Normal"])
    bs._sphere_row(scene, [tiled, faceted])
    return scene


SCENES["coat_normals"] = coat_normals


def thin_films():
    """Thin films as artists use them, in the studio with a rim light behind the row for the grazing
    colours: soap over a dark glossy base (500 nm of IOR 1.33), an anodised metal (a Principled metal
    under 350 nm of IOR 1.5), a dense film (IOR 2) whose thickness a noise sets through a Map Range
    (200 to 800 nm) under a tinted specular, and a Metallic BSDF with an edge tint under 250 nm of
    IOR 1.8."""
    scene = bs._empty()
    bs._studio(scene)
    bs._light(scene, "Rim", "AREA", (0.3, 2.2, 1.6), (-62, 0, 0), shape="RECTANGLE", size=2.5, size_y=0.6,
              energy=120.0)
    soap = _principled_material("Soap", **{"Base Color": (0.02, 0.02, 0.03, 1), "Roughness": 0.2,
                                           "Thin Film Thickness": 500.0, "Thin Film IOR": 1.33})
    anodised = _principled_material("Anodised", **{"Base Color": (0.75, 0.75, 0.78, 1), "Metallic": 1.0,
                                                   "Roughness": 0.3, "Thin Film Thickness": 350.0,
                                                   "Thin Film IOR": 1.5})
    dense, tree, out = _material("DenseFilm")
    bsdf = _principled(tree, out, **{"Base Color": (0.05, 0.08, 0.2, 1), "Roughness": 0.25,
                                     "Specular Tint": (1.0, 0.5, 0.2, 1), "Thin Film IOR": 2.0})
    noise = _node(tree, "ShaderNodeTexNoise", in_2=6.0)
    span = _node(tree, "ShaderNodeMapRange", in_3=200.0, in_4=800.0)
    _link(tree, noise.outputs["Fac"], span.inputs[0])
    _link(tree, span.outputs[0], bsdf.inputs["Thin Film Thickness"])
    metal, tree, out = _material("FilmedMetal")
    bsdf = _node(tree, "ShaderNodeBsdfMetallic")
    for name, value in (("Base Color", (0.9, 0.6, 0.4, 1)), ("Edge Tint", (0.9, 0.9, 0.6, 1)), ("Roughness", 0.35),
                        ("Thin Film Thickness", 250.0), ("Thin Film IOR", 1.8)):
        bsdf.inputs[name].default_value = value
    _link(tree, bsdf.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [soap, anodised, dense, metal])
    return scene


SCENES["thin_films"] = thin_films


def filmed_glass():
    """Films over glass, in the studio: a soap bubble (a smooth Principled transmission of IOR 1 under
    500 nm of IOR 1.33: straight through, reflecting the film's colours), a rough Principled glass
    under 450 nm of IOR 1.33, and a rough Glass BSDF under 300 nm of IOR 2."""
    scene = bs._empty()
    bs._studio(scene)
    bubble = _principled_material("Bubble", **{"Base Color": (1, 1, 1, 1), "Roughness": 0.0, "IOR": 1.0,
                                               "Transmission Weight": 1.0, "Thin Film Thickness": 500.0,
                                               "Thin Film IOR": 1.33})
    rough = _principled_material("FilmedGlass", **{"Base Color": (1, 1, 1, 1), "Roughness": 0.15, "IOR": 1.45,
                                                   "Transmission Weight": 1.0, "Thin Film Thickness": 450.0,
                                                   "Thin Film IOR": 1.33})
    glass, tree, out = _material("DenseFilmGlass")
    bsdf = _node(tree, "ShaderNodeBsdfGlass")
    for name, value in (("Color", (0.9, 0.95, 1.0, 1)), ("Roughness", 0.25), ("IOR", 1.5),
                        ("Thin Film Thickness", 300.0), ("Thin Film IOR", 2.0)):
        bsdf.inputs[name].default_value = value
    _link(tree, bsdf.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [bubble, rough, glass])
    return scene


SCENES["filmed_glass"] = filmed_glass


def specular_tints():
    """The Principled BSDF's Specular Tint where Cycles reads it besides the specular layer: on the
    transmission's F0 (a rough amber tint over clear glass, a smooth blue-tinted glass of IOR 1.45, a
    frosted green-tinted one) and as a metal's F82 edge tint (a gold whose grazing reflection turns
    blue), in the studio."""
    scene = bs._empty()
    bs._studio(scene)
    amber = _principled_material("AmberEdge", **{"Base Color": (1, 1, 1, 1), "Roughness": 0.15, "IOR": 1.5,
                                                 "Transmission Weight": 1.0, "Specular Tint": (1.0, 0.35, 0.1, 1)})
    blue = _principled_material("BlueEdge", **{"Base Color": (0.9, 0.95, 1.0, 1), "Roughness": 0.0, "IOR": 1.45,
                                               "Transmission Weight": 1.0, "Specular Tint": (0.2, 0.6, 1.0, 1)})
    frost = _principled_material("TintedFrost", **{"Base Color": (0.9, 0.9, 0.9, 1), "Roughness": 0.35,
                                                   "Transmission Weight": 1.0, "Specular Tint": (0.4, 1.0, 0.5, 1)})
    gold = _principled_material("BlueEdgedGold", **{"Base Color": (1.0, 0.78, 0.34, 1), "Metallic": 1.0,
                                                    "Roughness": 0.3, "Specular Tint": (0.3, 0.6, 1.0, 1)})
    bs._sphere_row(scene, [amber, blue, frost, gold])
    return scene


SCENES["specular_tints"] = specular_tints


def anisotropic_spheres():
    """Anisotropic reflection, in the studio, as artists set it up: a brushed Principled metal on the
    default (radial) tangent; a Principled plastic whose highlight is turned 45 degrees by Anisotropic
    Rotation; a Glossy BSDF stretched the other way (negative anisotropy) along a Tangent node's UV
    map; and, on a sphere tipped 90 degrees, a Metallic BSDF radial about its own X axis whose
    anisotropy a checker sets through a Mix node."""
    scene = bs._empty()
    bs._studio(scene)
    brushed = _principled_material("BrushedSteel", **{"Base Color": (0.85, 0.85, 0.88, 1), "Metallic": 1.0,
                                                      "Roughness": 0.35, "Anisotropic": 0.9})
    plastic = _principled_material("TurnedPlastic", **{"Base Color": (0.6, 0.08, 0.05, 1), "Roughness": 0.3,
                                                       "Anisotropic": 1.0, "Anisotropic Rotation": 0.125})
    satin, tree, out = _material("SatinGlossy")
    glossy = _node(tree, "ShaderNodeBsdfGlossy")
    glossy.inputs["Color"].default_value = (0.9, 0.75, 0.5, 1)
    glossy.inputs["Roughness"].default_value = 0.45
    glossy.inputs["Anisotropy"].default_value = -0.6
    _link(tree, _node(tree, "ShaderNodeTangent", direction_type="UV_MAP").outputs["Tangent"],
          glossy.inputs["Tangent"])
    _link(tree, glossy.outputs[0], out.inputs["Surface"])
    patchy, tree, out = _material("PatchyMetal")
    metal = _node(tree, "ShaderNodeBsdfMetallic")
    metal.inputs["Base Color"].default_value = (0.95, 0.64, 0.54, 1)
    metal.inputs["Roughness"].default_value = 0.4
    _checker_mix(tree, 4.0, 0.2, 1.0, metal.inputs["Anisotropy"])
    _link(tree, _node(tree, "ShaderNodeTangent", axis="X").outputs["Tangent"], metal.inputs["Tangent"])
    _link(tree, metal.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [brushed, plastic, satin, patchy])
    scene.objects["Sphere.003"].rotation_euler = (math.radians(90), 0, math.radians(30))
    return scene


SCENES["anisotropic_spheres"] = anisotropic_spheres


def _floor_diffuse(scene):
    """The studio floor's material made a node tree of one Diffuse BSDF: (its tree, the BSDF)."""
    floor = scene.objects["Plane"].data.materials[0]
    floor.use_nodes = True
    tree = floor.node_tree
    tree.nodes.clear()
    diffuse = _node(tree, "ShaderNodeBsdfDiffuse")
    _link(tree, diffuse.outputs[0], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    return tree, diffuse


def camera_spaces():
    """Textures in camera, window and object spaces, in the studio: a floor that fades with the
    Camera Data's depth and shifts hue across the Window coordinates; a checker fixed to the camera's
    view; a turned, unevenly scaled sphere normal-mapped in object space by a noise; a Voronoi in the
    space of an empty turned beside it; a glossy sphere whose roughness follows its normal turned into
    object space by a Vector Transform. The camera is shifted sideways."""
    scene = bs._empty()
    bs._studio(scene)
    scene.camera.data.shift_x = 0.05
    tree, diffuse = _floor_diffuse(scene)
    depth = _node(tree, "ShaderNodeMapRange", in_1=2.0, in_2=7.0)
    _link(tree, _node(tree, "ShaderNodeCameraData").outputs["View Z Depth"], depth.inputs[0])
    window = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, _node(tree, "ShaderNodeTexCoord").outputs["Window"], window.inputs[0])
    hue = _node(tree, "ShaderNodeMix", data_type="RGBA")
    _sock(hue.inputs, "A_Color").default_value = (0.6, 0.45, 0.3, 1)
    _sock(hue.inputs, "B_Color").default_value = (0.3, 0.45, 0.6, 1)
    _link(tree, window.outputs["X"], _sock(hue.inputs, "Factor_Float"))
    fade = _node(tree, "ShaderNodeMix", data_type="RGBA")
    _sock(fade.inputs, "B_Color").default_value = (0.1, 0.1, 0.1, 1)
    _link(tree, depth.outputs[0], _sock(fade.inputs, "Factor_Float"))
    _link(tree, _sock(hue.outputs, "Result_Color"), _sock(fade.inputs, "A_Color"))
    _link(tree, _sock(fade.outputs, "Result_Color"), diffuse.inputs["Color"])

    screen, tree, out = _material("ScreenChecker")
    bsdf = _principled(tree, out, **{"Roughness": 0.6})
    checker = _node(tree, "ShaderNodeTexChecker", in_3=6.0)
    _sock(checker.inputs, "Color1").default_value = (0.8, 0.2, 0.1, 1)
    _link(tree, _node(tree, "ShaderNodeTexCoord").outputs["Camera"], checker.inputs["Vector"])
    _link(tree, checker.outputs["Color"], bsdf.inputs["Base Color"])

    mapped, tree, out = _material("ObjectNormalMap")
    bsdf = _principled(tree, out, **{"Base Color": (0.7, 0.7, 0.75, 1), "Roughness": 0.4})
    noise = _node(tree, "ShaderNodeTexNoise", in_2=4.0)
    nmap = _node(tree, "ShaderNodeNormalMap", space="OBJECT", in_0=0.7)
    bias = _node(tree, "ShaderNodeMix", data_type="RGBA", blend_type="MIX")
    _sock(bias.inputs, "Factor_Float").default_value = 0.35
    _link(tree, _node(tree, "ShaderNodeTexCoord").outputs["Normal"], _sock(bias.inputs, "A_Color"))
    _link(tree, noise.outputs["Color"], _sock(bias.inputs, "B_Color"))
    half = _node(tree, "ShaderNodeVectorMath", operation="MULTIPLY_ADD")
    half.inputs[1].default_value, half.inputs[2].default_value = (0.5,) * 3, (0.5,) * 3
    _link(tree, _sock(bias.outputs, "Result_Color"), half.inputs[0])
    _link(tree, half.outputs[0], nmap.inputs["Color"])
    _link(tree, nmap.outputs[0], bsdf.inputs["Normal"])

    cells, tree, out = _material("EmptyVoronoi")
    bsdf = _principled(tree, out, **{"Roughness": 0.5})
    empty = bpy.data.objects.new("Frame", None)
    empty.location, empty.rotation_euler, empty.scale = (0.5, 0.2, 0.5), (0.4, 0.9, -0.3), (0.6, 1.2, 0.8)
    scene.collection.objects.link(empty)
    voronoi = _node(tree, "ShaderNodeTexVoronoi", in_2=3.0)
    _link(tree, _node(tree, "ShaderNodeTexCoord", object=empty).outputs["Object"], voronoi.inputs["Vector"])
    _link(tree, voronoi.outputs["Color"], bsdf.inputs["Base Color"])

    turned, tree, out = _material("TurnedRoughness")
    bsdf = _principled(tree, out, **{"Base Color": (0.9, 0.7, 0.4, 1), "Metallic": 1.0})
    local = _node(tree, "ShaderNodeVectorTransform", vector_type="NORMAL", convert_from="WORLD",
                  convert_to="OBJECT")
    _link(tree, _node(tree, "ShaderNodeNewGeometry").outputs["Normal"], local.inputs[0])
    z = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, local.outputs[0], z.inputs[0])
    rough = _node(tree, "ShaderNodeMapRange", in_1=-1.0, in_2=1.0, in_3=0.15, in_4=0.7)
    _link(tree, z.outputs["Z"], rough.inputs[0])
    _link(tree, rough.outputs[0], bsdf.inputs["Roughness"])
    bs._sphere_row(scene, [screen, mapped, cells, turned])
    scene.objects["Sphere.001"].rotation_euler = (0.6, -0.4, 0.8)
    scene.objects["Sphere.001"].scale = (1.0, 0.7, 1.1)
    scene.objects["Sphere.003"].rotation_euler = (math.radians(70), 0.3, 0.0)
    return scene


SCENES["camera_spaces"] = camera_spaces


def translucent_leaves():
    """Translucency as artists use it, in the studio before a backdrop: two leaf cards standing between the key light
    and the camera (a Mix of a green Diffuse and a yellow-green Translucent, a Noise varying the mix),
    a paper lampshade (an open cylinder, Translucent mixed with white Diffuse) around a warm point
    lamp, and a Normal node's Dot tinting the floor."""
    scene = bs._empty()
    bs._studio(scene)
    scene.objects["Key"].location, scene.objects["Key"].rotation_euler = (0.3, 2.2, 2.2), (-0.9, 0.0, 3.0)
    # A backdrop behind the key hides the far floor, which a lamp lit from behind only at grazing angles.
    bs.add_mesh(scene, "Backdrop", [(-4, 3, 0), (4, 3, 0), (4, 3, 3), (-4, 3, 3)], [(0, 1, 2, 3)],
                bs.diffuse_material("BackdropMat", (0.4, 0.4, 0.4)))
    leaf, tree, out = _material("Leaf")
    diffuse = _node(tree, "ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (0.08, 0.3, 0.05, 1)
    translucent = _node(tree, "ShaderNodeBsdfTranslucent")
    translucent.inputs["Color"].default_value = (0.35, 0.6, 0.1, 1)
    noise = _node(tree, "ShaderNodeTexNoise", in_2=6.0)
    fac = _node(tree, "ShaderNodeMapRange", in_3=0.3, in_4=0.7)
    _link(tree, noise.outputs["Fac"], fac.inputs[0])
    _mix_shader(tree, fac.outputs[0], diffuse.outputs[0], translucent.outputs[0], out.inputs["Surface"])
    for i, (x, turn) in enumerate(((-0.9, 20), (-0.2, -15))):
        card = _card(scene, f"Leaf{i}", (x, 0.3, 0.55), 0.8, leaf)
        card.rotation_euler[2] = math.radians(turn)
    paper, tree, out = _material("Paper")
    white = _node(tree, "ShaderNodeBsdfDiffuse")
    white.inputs["Color"].default_value = (0.85, 0.82, 0.75, 1)
    glow = _node(tree, "ShaderNodeBsdfTranslucent")
    glow.inputs["Color"].default_value = (0.9, 0.85, 0.7, 1)
    mix = _node(tree, "ShaderNodeValue")
    mix.outputs[0].default_value = 0.6
    _mix_shader(tree, mix.outputs[0], white.outputs[0], glow.outputs[0], out.inputs["Surface"])
    bpy.ops.mesh.primitive_cylinder_add(vertices=32, radius=0.3, depth=0.5, location=(0.9, 0.2, 0.45),
                                        end_fill_type="NOTHING")
    shade = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    shade.data.materials.append(paper)
    bs._light(scene, "Bulb", "POINT", (0.9, 0.2, 0.45), energy=25.0, shadow_soft_size=0.22,
              color=(1.0, 0.8, 0.55))
    tree, ground = _floor_diffuse(scene)
    facing = _node(tree, "ShaderNodeNormal")
    facing.outputs["Normal"].default_value = (0.6, 0.0, 0.8)
    tint = _node(tree, "ShaderNodeMix", data_type="RGBA")
    _sock(tint.inputs, "A_Color").default_value = (0.3, 0.3, 0.35, 1)
    _sock(tint.inputs, "B_Color").default_value = (0.55, 0.5, 0.45, 1)
    _link(tree, facing.outputs["Dot"], _sock(tint.inputs, "Factor_Float"))
    _link(tree, _sock(tint.outputs, "Result_Color"), ground.inputs["Color"])
    return scene


SCENES["translucent_leaves"] = translucent_leaves


def holdout_matte():
    """Holdouts for compositing, with Film > Transparent: a Holdout card standing in front of a red
    sphere (a matte cut out of the render, still casting its shadow), a sphere whose Principled
    BSDF a checker mixes with a Holdout (partly held out), and a plain sphere, on the studio floor."""
    scene = bs._empty()
    bs._studio(scene, world_color=(0.3, 0.5, 0.8))
    scene.render.film_transparent = True
    card, tree, out = _material("Matte")
    _link(tree, _node(tree, "ShaderNodeHoldout").outputs[0], out.inputs["Surface"])
    _card(scene, "MatteCard", (-0.7, -0.8, 0.4), 0.5, card)
    patchy, tree, out = _material("PatchyHoldout")
    bsdf = _node(tree, "ShaderNodeBsdfPrincipled")
    bsdf.inputs["Base Color"].default_value = (0.2, 0.5, 0.3, 1)
    checker = _node(tree, "ShaderNodeTexChecker", in_3=4.0)
    _mix_shader(tree, checker.outputs["Fac"], bsdf.outputs[0], _node(tree, "ShaderNodeHoldout").outputs[0],
                out.inputs["Surface"])
    bs._sphere_row(scene, [bs.diffuse_material("RedMatte", (0.7, 0.1, 0.1)), patchy,
                           bs.diffuse_material("Grey", (0.6, 0.6, 0.6))])
    return scene


SCENES["holdout_matte"] = holdout_matte


def textured_emission():
    """Emission driven by textures, lighting the studio (its key lamp dimmed): a subdivided panel
    whose Emission Color is an 8-bit image behind a Mix node and whose Strength a Gradient sets
    through a Math node; a Principled card whose Emission Color is a Checker; and a sphere whose
    Mix Shader between a diffuse and an Emission is driven by a Noise Texture."""
    scene = bs._empty()
    bs._studio(scene)
    scene.objects["Key"].data.energy = 15.0
    panel_mat, tree, out = _material("ImagePanel")
    emit = _node(tree, "ShaderNodeEmission")
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.image = _image("panel", _pattern(8, 6, 7))
    tree.links.new(_mapping(tree, scale=(1.5, 1.5, 1)).outputs[0], tex.inputs["Vector"])
    mix = _node(tree, "ShaderNodeMix", data_type="RGBA", blend_type="MIX")
    mix.inputs["Factor"].default_value = 0.75
    mix.inputs["B"].default_value = (1.0, 0.7, 0.3, 1.0)
    _link(tree, tex.outputs["Color"], mix.inputs["A"])
    _link(tree, mix.outputs["Result"], emit.inputs["Color"])
    gradient = _node(tree, "ShaderNodeTexGradient")
    _link(tree, _mapping(tree).outputs[0], gradient.inputs["Vector"])
    strength = _node(tree, "ShaderNodeMath", operation="MULTIPLY_ADD", in_1=2.0, in_2=0.4)
    _link(tree, gradient.outputs["Fac"], strength.inputs[0])
    _link(tree, strength.outputs[0], emit.inputs["Strength"])
    _link(tree, emit.outputs[0], out.inputs["Surface"])
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=4, y_subdivisions=3, size=1.2, location=(-0.9, 0.6, 1.0),
                                    rotation=(math.radians(90), 0, math.radians(-30)))
    bpy.context.active_object.data.materials.append(panel_mat)

    screen_mat, tree, out = _material("CheckerScreen")
    bsdf = _principled(tree, out, **{"Base Color": (0.05, 0.05, 0.05, 1), "Roughness": 0.4,
                                     "Emission Strength": 2.5})
    checker = _node(tree, "ShaderNodeTexChecker", in_3=4.0)
    checker.inputs["Color1"].default_value = (0.9, 0.9, 1.0, 1)
    checker.inputs["Color2"].default_value = (0.1, 0.3, 0.9, 1)
    _link(tree, checker.outputs["Color"], bsdf.inputs["Emission Color"])
    _card(scene, "Screen", (0.9, 0.7, 0.9), 0.8, screen_mat)

    glow_mat, tree, out = _material("NoiseGlow")
    diffuse = _node(tree, "ShaderNodeBsdfDiffuse")
    glow = _node(tree, "ShaderNodeEmission", in_1=4.0)
    glow.inputs["Color"].default_value = (1.0, 0.4, 0.1, 1)
    noise = _node(tree, "ShaderNodeTexNoise", in_2=3.0)
    ramp = _node(tree, "ShaderNodeMath", operation="GREATER_THAN", in_1=0.55)
    _link(tree, noise.outputs["Fac"], ramp.inputs[0])
    _mix_shader(tree, ramp.outputs[0], diffuse.outputs[0], glow.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [bs.diffuse_material("Matte", (0.7, 0.7, 0.7)), glow_mat])
    return scene


SCENES["textured_emission"] = textured_emission


def object_info():
    """Object Info driving one shared material, in the studio: three spheres (their own colours,
    alphas and pass indices) and three instances of a collection's cube (their own random ids). Base
    Color mixes a Color Ramp of Random with the object's colour; the Object Index and the Material
    Index set the roughness; the Location's distance from x = 0, through a Map Range, a glossy coat
    by Mix Shader; the Alpha mixes in a little emission."""
    scene = bs._empty()
    bs._studio(scene)
    mat, tree, out = _material("ByObject")
    mat.pass_index = 2
    info = _node(tree, "ShaderNodeObjectInfo")
    bsdf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    ramp = _node(tree, "ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].color = (0.9, 0.2, 0.1, 1)
    ramp.color_ramp.elements[1].color = (0.1, 0.4, 0.9, 1)
    _link(tree, info.outputs["Random"], ramp.inputs["Fac"])
    mix = _node(tree, "ShaderNodeMix", data_type="RGBA")
    mix.inputs["Factor"].default_value = 0.5
    _link(tree, ramp.outputs["Color"], mix.inputs["A"])
    _link(tree, info.outputs["Color"], mix.inputs["B"])
    _link(tree, mix.outputs["Result"], bsdf.inputs["Base Color"])
    rough = _node(tree, "ShaderNodeMath", operation="MULTIPLY_ADD", in_1=0.15)
    _link(tree, info.outputs["Object Index"], rough.inputs[0])
    _link(tree, info.outputs["Material Index"], rough.inputs[2])
    scaled = _node(tree, "ShaderNodeMath", operation="MULTIPLY", in_1=0.25)
    _link(tree, rough.outputs[0], scaled.inputs[0])
    _link(tree, scaled.outputs[0], bsdf.inputs["Roughness"])
    x = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, info.outputs["Location"], x.inputs[0])
    distance = _node(tree, "ShaderNodeMath", operation="ABSOLUTE")      # |x|: the scene mirrors in x
    _link(tree, x.outputs["X"], distance.inputs[0])
    shine = _node(tree, "ShaderNodeMapRange", in_1=0.0, in_2=1.5, in_3=0.0, in_4=0.6)
    _link(tree, distance.outputs[0], shine.inputs[0])
    glossy = _node(tree, "ShaderNodeBsdfGlossy", in_1=0.15)
    coat = _node(tree, "ShaderNodeMixShader")
    _link(tree, shine.outputs[0], coat.inputs["Fac"])
    _link(tree, bsdf.outputs[0], coat.inputs[1])
    _link(tree, glossy.outputs[0], coat.inputs[2])
    glow = _node(tree, "ShaderNodeEmission", in_1=0.6)
    _link(tree, info.outputs["Color"], glow.inputs["Color"])
    lit = _node(tree, "ShaderNodeMath", operation="MULTIPLY", in_1=0.3)
    _link(tree, info.outputs["Alpha"], lit.inputs[0])
    _mix_shader(tree, lit.outputs[0], coat.outputs[0], glow.outputs[0], out.inputs["Surface"])
    for i, (color, index) in enumerate((((1.0, 0.9, 0.2, 1.0), 0), ((0.2, 1.0, 0.4, 0.3), 1),
                                         ((0.8, 0.3, 1.0, 0.7), 3))):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.33, location=(i - 1.0, 0.3, 0.33))
        sphere = bpy.context.active_object
        sphere.name = f"Ball{i}"
        bpy.ops.object.shade_smooth()
        sphere.color, sphere.pass_index = color, index
        sphere.data.materials.append(mat)
    bpy.ops.mesh.primitive_cube_add(size=0.4)
    cube = bpy.context.active_object
    cube.data.materials.append(mat)
    bs.collection_instances(scene, cube, "Block", [((i - 1.0, -0.45, 0.2), (0.0, 0.0, 0.4 * i)) for i in range(3)])
    return scene


SCENES["object_info"] = object_info


def _lamp_graph(lamp, build):
    """Turn the lamp's nodes on and let ``build(tree, emission)`` drive its Emission node."""
    lamp.data.use_nodes = True
    tree = lamp.data.node_tree
    build(tree, tree.nodes["Emission"])
    return lamp


def lamp_nodes():
    """Lamps with node graphs, as artists light with them: an area lamp coloured by a Blackbody at
    3200 K, a point lamp whose Strength is Light Falloff's Quadratic output and whose colour an RGB
    node sets, a spot whose Strength a Math node scales; an emissive sphere whose strength is Light
    Falloff's Linear output (it varies with the distance it is seen from), and a diffuse sphere
    tinted by a Wavelength that its height sweeps from 440 to 660 nm."""
    scene = bs._empty()
    bs._studio(scene)
    key = scene.objects["Key"]
    key.data.energy = 20.0

    def warm(tree, emission):
        body = _node(tree, "ShaderNodeBlackbody", in_0=3200.0)
        _link(tree, body.outputs[0], emission.inputs["Color"])
        emission.inputs["Strength"].default_value = 1.5
    _lamp_graph(key, warm)

    def falloff(tree, emission):
        rgb = _node(tree, "ShaderNodeRGB")
        rgb.outputs[0].default_value = (0.4, 0.7, 1.0, 1.0)
        _link(tree, rgb.outputs[0], emission.inputs["Color"])
        fall = _node(tree, "ShaderNodeLightFalloff", in_0=2.0)
        _link(tree, fall.outputs["Quadratic"], emission.inputs["Strength"])
    _lamp_graph(bs._light(scene, "Fill", "POINT", (1.6, -1.0, 1.4), energy=15.0, shadow_soft_size=0.3), falloff)

    def scaled(tree, emission):
        value = _node(tree, "ShaderNodeValue")
        value.outputs[0].default_value = 3.0
        half = _node(tree, "ShaderNodeMath", operation="MULTIPLY", in_1=0.5)
        _link(tree, value.outputs[0], half.inputs[0])
        _link(tree, half.outputs[0], emission.inputs["Strength"])
    _lamp_graph(bs._light(scene, "Spot", "SPOT", (0.0, 1.5, 2.5), (-35, 0, 0), energy=40.0, spot_size=0.9,
                          shadow_soft_size=0.3), scaled)

    glow, tree, out = _material("FalloffGlow")
    emit = _node(tree, "ShaderNodeEmission")
    emit.inputs["Color"].default_value = (1.0, 0.5, 0.2, 1)
    fall = _node(tree, "ShaderNodeLightFalloff", in_0=0.25)
    _link(tree, fall.outputs["Linear"], emit.inputs["Strength"])
    _link(tree, emit.outputs[0], out.inputs["Surface"])
    spectral, tree, out = _material("Spectral")
    diffuse = _node(tree, "ShaderNodeBsdfDiffuse")
    height = _node(tree, "ShaderNodeSeparateXYZ")
    _link(tree, _node(tree, "ShaderNodeNewGeometry").outputs["Position"], height.inputs[0])
    band = _node(tree, "ShaderNodeMapRange", in_1=0.0, in_2=0.9, in_3=440.0, in_4=660.0)
    _link(tree, height.outputs["Z"], band.inputs[0])
    light = _node(tree, "ShaderNodeWavelength")
    _link(tree, band.outputs[0], light.inputs[0])
    tint = _node(tree, "ShaderNodeMix", data_type="RGBA")
    tint.inputs["Factor"].default_value = 0.6
    tint.inputs["A"].default_value = (0.8, 0.8, 0.8, 1)
    _link(tree, light.outputs[0], tint.inputs["B"])
    _link(tree, tint.outputs["Result"], diffuse.inputs["Color"])
    _link(tree, diffuse.outputs[0], out.inputs["Surface"])
    bs._sphere_row(scene, [spectral,
                           bs.node_material("Shiny", "ShaderNodeBsdfPrincipled",
                                            **{"Base Color": (0.8, 0.8, 0.8, 1), "Roughness": 0.3}), glow])
    return scene


SCENES["lamp_nodes"] = lamp_nodes


def lamp_textures():
    """Lamp node graphs that vary over the lamp or with distance, as artists light with them: a spot
    projecting a checker gobo through its UV (with a Mix towards white), a softbox whose strength a
    Gradient across its UV ramps up, a point lamp (no soft falloff) banded by a Wave along its
    sphere's UV, and a point lamp whose Strength is Light Falloff's Constant output (no falloff
    with distance: Light Falloff undoes the inverse square); a glossy sphere sees the softbox and
    the banded lamp, the camera the banded lamp itself."""
    scene = bs._empty()
    bs._studio(scene)
    key = scene.objects["Key"]
    key.data.energy = 60.0

    def ramp(tree, emission):
        coords = _node(tree, "ShaderNodeTexCoord")
        gradient = _node(tree, "ShaderNodeTexGradient")
        _link(tree, coords.outputs["UV"], gradient.inputs["Vector"])
        scale = _node(tree, "ShaderNodeMath", operation="MULTIPLY_ADD", in_1=1.6, in_2=0.2)
        _link(tree, gradient.outputs["Fac"], scale.inputs[0])
        _link(tree, scale.outputs[0], emission.inputs["Strength"])
    _lamp_graph(key, ramp)

    def gobo(tree, emission):
        coords = _node(tree, "ShaderNodeTexCoord")
        checker = _node(tree, "ShaderNodeTexChecker", in_3=5.0)
        checker.inputs["Color1"].default_value = (1.0, 0.8, 0.5, 1)
        checker.inputs["Color2"].default_value = (0.05, 0.1, 0.3, 1)
        _link(tree, coords.outputs["UV"], checker.inputs["Vector"])
        mix = _node(tree, "ShaderNodeMix", data_type="RGBA", in_0=0.8)
        mix.inputs["A"].default_value = (1.0, 1.0, 1.0, 1)
        _link(tree, checker.outputs["Color"], mix.inputs["B"])
        _link(tree, mix.outputs["Result"], emission.inputs["Color"])
    _lamp_graph(bs._light(scene, "Gobo", "SPOT", (0.3, -0.4, 2.6), (-8, 10, 0), energy=120.0, spot_size=0.8,
                          spot_blend=0.1, shadow_soft_size=0.25), gobo)

    def bands(tree, emission):
        coords = _node(tree, "ShaderNodeTexCoord")
        wave = _node(tree, "ShaderNodeTexWave", bands_direction="Y", in_1=3.0)
        _link(tree, coords.outputs["UV"], wave.inputs["Vector"])
        tint = _node(tree, "ShaderNodeMix", data_type="RGBA")
        tint.inputs["A"].default_value = (0.2, 0.5, 1.0, 1)
        tint.inputs["B"].default_value = (1.0, 0.6, 0.2, 1)
        _link(tree, wave.outputs["Fac"], tint.inputs["Factor"])
        _link(tree, tint.outputs["Result"], emission.inputs["Color"])
    banded = bs._light(scene, "Bands", "POINT", (1.2, 0.2, 0.7), (20, 30, 0), energy=25.0, shadow_soft_size=0.25,
                       use_soft_falloff=False)
    banded.visible_camera = True
    _lamp_graph(banded, bands)

    def constant(tree, emission):
        fall = _node(tree, "ShaderNodeLightFalloff", in_0=1.5)
        _link(tree, fall.outputs["Constant"], emission.inputs["Strength"])
        emission.inputs["Color"].default_value = (0.6, 1.0, 0.6, 1)
    _lamp_graph(bs._light(scene, "Even", "POINT", (-1.5, 0.6, 0.8), energy=4.0, shadow_soft_size=0.3), constant)

    bs._sphere_row(scene, [bs.node_material("Matte", "ShaderNodeBsdfDiffuse", Color=(0.8, 0.8, 0.8, 1)),
                           bs.node_material("Shiny", "ShaderNodeBsdfGlossy", Color=(0.9, 0.9, 0.9, 1),
                                            Roughness=0.15)])
    return scene


SCENES["lamp_textures"] = lamp_textures
