"""Test scenes for the procedural textures, built as artists use them: a marbled floor (Noise
through a Color Ramp), noise in a material's colour and roughness, a noise bump, a voxel pattern of
White Noise per cell (Snap on object coordinates) mixed with bricks by waves, magic in a roughness,
and Voronoi tiles with grout (cell colours, the distance to their edges as a bump)."""
from . import blender_scenes as bs
from .shader_scenes import _link, _material, _node, _principled
from .shader_scenes import _sock as _socket


def _sock(node, identifier):
    return _socket(node.inputs, identifier)


def _noise(tree, dims="3D", kind="FBM", scale=4.0, detail=4.0, distortion=0.0, coordinates=None):
    n = _node(tree, "ShaderNodeTexNoise", noise_dimensions=dims, noise_type=kind)
    _sock(n, "Scale").default_value = scale
    _sock(n, "Detail").default_value = detail
    _sock(n, "Distortion").default_value = distortion
    if coordinates is not None:
        coord = _node(tree, "ShaderNodeTexCoord")
        _link(tree, coord.outputs[coordinates], _sock(n, "Vector"))
    return n


def noise_textures():
    """In the studio: a marbled floor (3D fBM, distorted, through a Color Ramp, Generated
    coordinates); a sphere whose colour is 4D noise's Color and whose roughness is its Fac; a sphere
    bumped by ridged multifractal noise, its colour streaked by an anisotropic Gabor grain; a sphere
    of White Noise voxels (object coordinates snapped
    to 8 cm cells) mixed with bricks by a ring Wave, its roughness a Magic texture; a sphere of
    Voronoi tiles (F1 colours, a bump that drops along the cells' edges)."""
    scene = bs._empty()
    bs._studio(scene)
    floor, tree, out = _material("Marble")
    bsdf = _principled(tree, out, Roughness=0.6)
    n = _noise(tree, scale=60.0, detail=3.0, distortion=1.5)
    ramp = _node(tree, "ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].position, ramp.color_ramp.elements[1].position = 0.4, 0.6
    ramp.color_ramp.elements[0].color = (0.1, 0.12, 0.15, 1)
    ramp.color_ramp.elements[1].color = (0.85, 0.82, 0.78, 1)
    _link(tree, n.outputs["Fac"], ramp.inputs["Fac"])
    _link(tree, ramp.outputs["Color"], bsdf.inputs["Base Color"])
    ground = scene.objects["Plane"]
    ground.data.materials.clear()
    ground.data.materials.append(floor)

    colored, tree, out = _material("NoiseColour")
    bsdf = _principled(tree, out)
    n = _noise(tree, dims="4D", scale=5.0, detail=2.0, coordinates="Object")
    _sock(n, "W").default_value = 0.7
    _link(tree, n.outputs["Color"], bsdf.inputs["Base Color"])
    _link(tree, n.outputs["Fac"], bsdf.inputs["Roughness"])

    bumped, tree, out = _material("RidgedBump")
    bsdf = _principled(tree, out, **{"Roughness": 0.35})
    # A grain over the base colour, as artists streak wood or brushed metal: an anisotropic 2D Gabor.
    grain = _node(tree, "ShaderNodeTexGabor", gabor_type="2D")
    _sock(grain, "Scale").default_value = 6.0
    _sock(grain, "Anisotropy").default_value = 0.8
    _sock(grain, "Orientation 2D").default_value = 0.6
    tint = _node(tree, "ShaderNodeMix", data_type="RGBA")
    _sock(tint, "A_Color").default_value = (0.35, 0.25, 0.15, 1)
    _sock(tint, "B_Color").default_value = (0.75, 0.58, 0.4, 1)
    _link(tree, grain.outputs["Value"], _sock(tint, "Factor_Float"))
    _link(tree, _socket(tint.outputs, "Result_Color"), bsdf.inputs["Base Color"])
    n = _noise(tree, kind="RIDGED_MULTIFRACTAL", scale=6.0, detail=3.0, coordinates="Object")
    _sock(n, "Offset").default_value = 1.0
    bump = _node(tree, "ShaderNodeBump")
    bump.inputs["Distance"].default_value = 0.03
    _link(tree, n.outputs["Fac"], bump.inputs["Height"])
    _link(tree, bump.outputs["Normal"], bsdf.inputs["Normal"])

    voxels, tree, out = _material("VoxelsAndBricks")
    bsdf = _principled(tree, out)
    coord = _node(tree, "ShaderNodeTexCoord")
    snap = _node(tree, "ShaderNodeVectorMath", operation="SNAP")
    snap.inputs[1].default_value = (0.08, 0.08, 0.08)
    white = _node(tree, "ShaderNodeTexWhiteNoise", noise_dimensions="3D")
    _link(tree, coord.outputs["Object"], snap.inputs[0])
    _link(tree, snap.outputs[0], _sock(white, "Vector"))
    bricks = _node(tree, "ShaderNodeTexBrick", offset=0.4)
    _sock(bricks, "Scale").default_value = 3.0
    _sock(bricks, "Mortar Size").default_value = 0.04
    _sock(bricks, "Color1").default_value = (0.7, 0.25, 0.15, 1)
    _sock(bricks, "Color2").default_value = (0.5, 0.35, 0.25, 1)
    _sock(bricks, "Mortar").default_value = (0.85, 0.85, 0.8, 1)
    waves = _node(tree, "ShaderNodeTexWave", wave_type="RINGS", wave_profile="TRI")
    _sock(waves, "Scale").default_value = 0.6
    magic = _node(tree, "ShaderNodeTexMagic", turbulence_depth=3)
    _sock(magic, "Scale").default_value = 2.0
    mix = _node(tree, "ShaderNodeMix", data_type="RGBA")
    for tex in (bricks, waves, magic):
        _link(tree, coord.outputs["Object"], _sock(tex, "Vector"))
    _link(tree, waves.outputs["Fac"], _sock(mix, "Factor_Float"))
    _link(tree, white.outputs["Color"], _sock(mix, "A_Color"))
    _link(tree, bricks.outputs["Color"], _sock(mix, "B_Color"))
    _link(tree, _socket(mix.outputs, "Result_Color"), bsdf.inputs["Base Color"])
    _link(tree, magic.outputs["Fac"], bsdf.inputs["Roughness"])
    tiles, tree, out = _material("VoronoiTiles")
    bsdf = _principled(tree, out, Roughness=0.3)
    cells = _node(tree, "ShaderNodeTexVoronoi")
    _sock(cells, "Scale").default_value = 7.0
    edges = _node(tree, "ShaderNodeTexVoronoi", feature="DISTANCE_TO_EDGE")
    _sock(edges, "Scale").default_value = 7.0
    grout = _node(tree, "ShaderNodeMapRange")
    grout.inputs["From Max"].default_value = 0.08
    bump = _node(tree, "ShaderNodeBump")
    bump.inputs["Distance"].default_value = 0.01
    coord = _node(tree, "ShaderNodeTexCoord")
    for v in (cells, edges):
        _link(tree, coord.outputs["Object"], _sock(v, "Vector"))
    _link(tree, cells.outputs["Color"], bsdf.inputs["Base Color"])
    _link(tree, edges.outputs["Distance"], grout.inputs["Value"])
    _link(tree, grout.outputs["Result"], bump.inputs["Height"])
    _link(tree, bump.outputs["Normal"], bsdf.inputs["Normal"])
    bs._sphere_row(scene, [colored, bumped, voxels, tiles])
    return scene


SCENES = {"noise_textures": noise_textures}
