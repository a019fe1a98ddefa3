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
