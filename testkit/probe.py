"""World probes for value-for-value comparisons with Cycles: a scene of nothing but a world
Background whose colour a node graph makes from the camera ray's direction, rendered at one sample
per pixel with a 0.01-pixel filter, so both engines read the graph at (nearly) the same direction
with no Monte Carlo noise; and how closely two such images agree."""
import bpy
import numpy as np

from . import blender_scenes as bs

RES = 32


def world_probe(build, rotation=(60, 0, 20), lens=18.0):
    """The scene: ``build(tree, direction socket)`` returns the socket that colours the Background."""
    scene = bs._empty()
    bs._camera(scene, (0, 0, 0), rotation, lens=lens)
    scene.render.resolution_x = scene.render.resolution_y = RES
    world = bpy.data.worlds.new("Probe")
    if world.node_tree is None:          # Blender 4 makes a world's nodes on request
        world.use_nodes = True
    tree = world.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputWorld")
    bg = tree.nodes.new("ShaderNodeBackground")
    coord = tree.nodes.new("ShaderNodeTexCoord")
    tree.links.new(bg.outputs[0], out.inputs["Surface"])
    tree.links.new(build(tree, coord.outputs["Generated"]), bg.inputs["Color"])
    world.cycles.sampling_method = "NONE"        # camera rays only: no importance map to bake
    scene.world = world
    return scene


def render_probe(scene, engine, path):
    """The probe's image by ``engine`` (CYCLES or OVTIGRE), written to ``path``."""
    from ..core import read_exr_rgb
    if engine == "CYCLES":
        bs.configure_cycles(scene, 1, 1)
        scene.cycles.filter_width = 0.01
    else:
        bs.configure_ovtigre(scene, 1, 1)
        scene.ovtigre.filter_width = 0.01
    return read_exr_rgb(bs.render_exr(scene, path))


def agreement(ours, cycles, relative, floor=1e-7, where=None):
    """The fraction of pixels (of those ``where`` is true) at which ``ours`` is within ``relative``
    of Cycles' value plus 2% of its change to a neighbouring pixel (the engines' sample positions lie
    within 0.01 pixel) plus ``floor``, in every channel."""
    pad = np.pad(cycles, ((1, 1), (1, 1), (0, 0)), mode="edge")
    change = np.max([np.abs(pad[1:-1, :-2] - cycles), np.abs(pad[1:-1, 2:] - cycles),
                     np.abs(pad[:-2, 1:-1] - cycles), np.abs(pad[2:, 1:-1] - cycles)], axis=0)
    ok = (np.abs(ours - cycles) <= 0.02 * change + relative * np.abs(cycles) + floor).all(axis=-1)
    return float(ok.mean() if where is None else ok[where].mean())
