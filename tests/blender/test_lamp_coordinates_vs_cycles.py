"""A lamp node graph's coordinates against Cycles value for value: the camera sees four lamps
(a point lamp without soft falloff, a spot, a rectangle and a sun disc, each turned on every axis
and moved off the origin) whose colour is the absolute value of one Texture Coordinate output, in a
black world. One sample per pixel with a 0.01-pixel filter reads each lamp's graph at (nearly) the
same point in both engines, with no Monte Carlo noise.

Claim: for Object, Generated, Normal and UV, ours agrees with Cycles at 99% of the pixels inside the
lamps (a pixel whose four neighbours are lit too, in both), within 0.5% of the value plus 2% of its
change to the next pixel (the engines' sample positions lie within 0.01 pixel) plus 1e-4 of the
image's largest value (a zero coordinate is a float32 rounding in Cycles). Cycles' Object
image against our UV image breaks that agreement at most of those pixels (the claim can fail)."""
import math

import numpy as np
import pytest

pytestmark = pytest.mark.blender

OUTPUTS = ("Object", "Generated", "Normal", "UV")


def _scene(output):
    import bpy
    from mathutils import Vector

    from ovtigre.testkit import blender_scenes as bs
    from ovtigre.testkit.probe import RES
    from ovtigre.testkit.shader_scenes import _lamp_graph, _link, _node
    scene = bs._empty()
    bs.black_world(scene)
    ball = bs._light(scene, "Ball", "POINT", (-0.7, 0.3, -0.35), (30, 20, 50), energy=20.0, shadow_soft_size=0.45,
                     use_soft_falloff=False)
    spot = bs._light(scene, "Spot", "SPOT", (-0.6, 0.0, 0.65), (95, 15, 170), energy=20.0, shadow_soft_size=0.35,
                     spot_size=math.radians(150))
    panel = bs._light(scene, "Panel", "AREA", (0.6, 0.2, -0.2), (-60, 25, 30), energy=20.0, size=0.9,
                      shape="RECTANGLE", size_y=0.6)
    sun = bs._light(scene, "Sun", "SUN", energy=3.0, angle=math.radians(22))
    towards = Vector((0.45, 1.0, 0.42)).normalized()          # the sun disc in the lower right of the view
    sun.rotation_euler = (-towards).to_track_quat("-Z", "Y").to_euler()
    sun.rotation_euler.rotate_axis("Z", math.radians(35))

    def colour(tree, emission):
        coords = _node(tree, "ShaderNodeTexCoord")
        absolute = _node(tree, "ShaderNodeVectorMath", operation="ABSOLUTE")
        _link(tree, coords.outputs[output], absolute.inputs[0])
        _link(tree, absolute.outputs[0], emission.inputs["Color"])
    for lamp in (ball, spot, panel, sun):
        lamp.visible_camera = True
        _lamp_graph(lamp, colour)
    bs._camera(scene, (0, -4, 0), (90, 0, 0), lens=28)
    scene.render.resolution_x = scene.render.resolution_y = 2 * RES
    bpy.context.view_layer.update()
    return scene


def _render(output, engine, tmp_path):
    from ovtigre.testkit.probe import render_probe
    return render_probe(_scene(output), engine, tmp_path / f"{output}_{engine}.exr")


def _interior(*images):
    """Pixels lit in every image, with their four neighbours."""
    lit = np.ones(images[0].shape[:2], bool)
    for img in images:
        on = img.max(axis=-1) > 0
        lit &= on
        lit[1:-1, 1:-1] &= on[:-2, 1:-1] & on[2:, 1:-1] & on[1:-1, :-2] & on[1:-1, 2:]
    lit[[0, -1], :] = lit[:, [0, -1]] = False
    return lit


def _agreement(ours, cycles):
    """(The fraction of interior pixels within the module's bound, their number.)"""
    from ovtigre.testkit.probe import agreement
    inside = _interior(ours, cycles)
    # The floor: Cycles' float32 coordinates, a few 1e-7 of the lamp's distance, times its radiance.
    return agreement(ours, cycles, 0.005, floor=1e-4 * cycles.max(), where=inside), int(inside.sum())


@pytest.mark.parametrize("output", OUTPUTS)
def test_lamp_coordinates_match_cycles(bpy_module, output, tmp_path):
    fraction, pixels = _agreement(_render(output, "OVTIGRE", tmp_path), _render(output, "CYCLES", tmp_path))
    assert pixels > 400 and fraction >= 0.99, (output, fraction, pixels)


def test_the_lamp_coordinate_claim_can_fail(bpy_module, tmp_path):
    fraction, _ = _agreement(_render("UV", "OVTIGRE", tmp_path), _render("Object", "CYCLES", tmp_path))
    assert fraction < 0.5, fraction
