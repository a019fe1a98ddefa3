"""The Noise, Voronoi and White Noise textures against Cycles value for value: the world's colour is the
texture of the camera ray's direction, so one sample per pixel with a 0.01-pixel filter reads the
texture at (nearly) the same point in both engines, with no Monte Carlo noise.

Claims: every Noise and Voronoi configuration (each dimension count, fractal type, feature and
metric, distortion, detail, each output) agrees with Cycles to 2e-3 of its value range at 99% of
the pixels (the texture's change over the filter's 0.01-pixel jitter), 30x below the difference
that shifting W by a quarter makes; White Noise, and a Voronoi cell's colour (F1, F2), agree
exactly (float32) at 97% of the pixels, the others lying on the edges of the cells they hash
(where the two engines' ray directions round to different cells)."""
import numpy as np
import pytest

pytestmark = pytest.mark.blender

RES = 32


def _sock(node, identifier):
    return next(s for s in node.inputs if s.identifier == identifier)


def _world_probe(bpy, build):
    """A scene of nothing but a world Background whose colour is ``build(tree, direction socket)``."""
    from ovtigre.testkit import blender_scenes as bs
    scene = bs._empty()
    bs._camera(scene, (0, 0, 0), (60, 0, 20), lens=18)
    scene.render.resolution_x = scene.render.resolution_y = RES
    world = bpy.data.worlds.new("Probe")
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


def _render(bpy, build, engine, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.testkit import blender_scenes as bs
    scene = _world_probe(bpy, build)
    if engine == "CYCLES":
        bs.configure_cycles(scene, 1, 1)
        scene.cycles.filter_width = 0.01
    else:
        bs.configure_ovtigre(scene, 1, 1)
        scene.ovtigre.filter_width = 0.01
    return read_exr_rgb(bs.render_exr(scene, tmp_path / f"{engine}.exr"))


def _w_from_z(tree, direction, node, shift):
    """The node's W is the direction's z (plus ``shift``): the 1D and 4D textures vary over the image."""
    sep = tree.nodes.new("ShaderNodeSeparateXYZ")
    add = tree.nodes.new("ShaderNodeMath")
    add.inputs[1].default_value = shift
    tree.links.new(direction, sep.inputs[0])
    tree.links.new(sep.outputs["Z"], add.inputs[0])
    tree.links.new(add.outputs[0], _sock(node, "W"))


def _positive(tree, output):
    """|output|: textures whose value dips below 0 (terrains, positions) stay a valid radiance."""
    node = tree.nodes.new("ShaderNodeVectorMath")
    node.operation = "ABSOLUTE"
    tree.links.new(output, node.inputs[0])
    return node.outputs[0]


def _noise(dims, kind, distortion=0.0, output="Fac", w_shift=0.0):
    def build(tree, direction):
        n = tree.nodes.new("ShaderNodeTexNoise")
        n.noise_dimensions, n.noise_type = dims, kind
        _sock(n, "Scale").default_value = 3.0
        _sock(n, "Detail").default_value = 2.5
        _sock(n, "Distortion").default_value = distortion
        _sock(n, "Offset").default_value = 0.6
        _w_from_z(tree, direction, n, w_shift)
        tree.links.new(direction, _sock(n, "Vector"))
        return _positive(tree, n.outputs[output])
    return build


NOISE_CASES = [("1D", "FBM", 0.0, "Fac"), ("2D", "FBM", 0.0, "Fac"), ("3D", "FBM", 0.0, "Fac"),
               ("4D", "FBM", 0.0, "Fac"),
               ("3D", "MULTIFRACTAL", 0.0, "Fac"), ("3D", "RIDGED_MULTIFRACTAL", 0.0, "Fac"),
               ("3D", "HYBRID_MULTIFRACTAL", 0.0, "Fac"), ("3D", "HETERO_TERRAIN", 0.0, "Fac"),
               ("1D", "FBM", 0.3, "Color"), ("2D", "FBM", 1.0, "Color"), ("3D", "FBM", 0.5, "Color"),
               ("4D", "FBM", 0.3, "Color")]


def _agree(bpy, texture, dims, tmp_path, piecewise=False):
    """``texture(w_shift)`` builds the probe; ours and Cycles' agree (a ``piecewise`` constant output,
    a cell's colour, exactly except on cell edges), and for the textures that read W a W shifted by
    a quarter does not."""
    ours = _render(bpy, texture(0.0), "OVTIGRE", tmp_path)
    cycles = _render(bpy, texture(0.0), "CYCLES", tmp_path)
    if piecewise:
        same = (np.abs(ours - cycles) <= 1e-6).all(axis=-1).mean()
        assert same >= 0.97, same
    else:
        tolerance = 2e-3 * max(float(cycles.max() - cycles.min()), 1.0)
        diff = np.quantile(np.abs(ours - cycles), 0.99)
        assert diff < tolerance, (diff, tolerance)
    if dims in ("1D", "4D"):
        shifted = _render(bpy, texture(0.25), "CYCLES", tmp_path)
        assert np.quantile(np.abs(shifted - cycles), 0.99) > 30 * 2e-3


@pytest.mark.parametrize("dims,kind,distortion,output", NOISE_CASES)
def test_noise_texture_is_cycles_noise(bpy_module, tmp_path, dims, kind, distortion, output):
    _agree(bpy_module, lambda shift: _noise(dims, kind, distortion, output, shift), dims, tmp_path)


def _voronoi(dims, feature, metric, output, detail=0.0, normalize=False, w_shift=0.0):
    def build(tree, direction):
        n = tree.nodes.new("ShaderNodeTexVoronoi")
        n.voronoi_dimensions, n.feature, n.distance, n.normalize = dims, feature, metric, normalize
        _sock(n, "Scale").default_value = 4.0
        _sock(n, "Detail").default_value = detail
        _sock(n, "Smoothness").default_value = 0.6
        _sock(n, "Exponent").default_value = 1.5
        _sock(n, "Randomness").default_value = 0.9
        _w_from_z(tree, direction, n, w_shift)
        tree.links.new(direction, _sock(n, "Vector"))
        return _positive(tree, n.outputs[output])
    return build


VORONOI_CASES = [("3D", "F1", "EUCLIDEAN", "Distance", 0.0, False), ("3D", "F1", "EUCLIDEAN", "Color", 0.0, False),
                 ("3D", "F1", "EUCLIDEAN", "Position", 0.0, False), ("2D", "F2", "MANHATTAN", "Distance", 0.0, False),
                 ("2D", "F2", "MANHATTAN", "Color", 0.0, False), ("3D", "SMOOTH_F1", "EUCLIDEAN", "Color", 0.0, False),
                 ("3D", "SMOOTH_F1", "EUCLIDEAN", "Distance", 0.0, False),
                 ("4D", "F1", "CHEBYCHEV", "Distance", 0.0, False), ("4D", "F1", "CHEBYCHEV", "W", 0.0, False),
                 ("1D", "F1", "EUCLIDEAN", "Color", 0.0, False), ("1D", "SMOOTH_F1", "EUCLIDEAN", "W", 0.0, False),
                 ("3D", "F1", "MINKOWSKI", "Distance", 0.0, False), ("3D", "DISTANCE_TO_EDGE", "EUCLIDEAN", "Distance",
                                                                     0.0, False),
                 ("2D", "DISTANCE_TO_EDGE", "EUCLIDEAN", "Distance", 1.5, True),
                 ("2D", "N_SPHERE_RADIUS", "EUCLIDEAN", "Radius", 0.0, False),
                 ("3D", "F1", "EUCLIDEAN", "Distance", 2.5, True), ("3D", "F2", "EUCLIDEAN", "Color", 1.5, True),
                 ("4D", "SMOOTH_F1", "EUCLIDEAN", "Position", 1.0, False)]


@pytest.mark.parametrize("dims,feature,metric,output,detail,normalize", VORONOI_CASES)
def test_voronoi_texture_is_cycles_voronoi(bpy_module, tmp_path, dims, feature, metric, output, detail, normalize):
    piecewise = output == "Color" and feature in ("F1", "F2")
    _agree(bpy_module, lambda shift: _voronoi(dims, feature, metric, output, detail, normalize, shift), dims,
           tmp_path, piecewise)


def _white(dims, output):
    def build(tree, direction):
        n = tree.nodes.new("ShaderNodeTexWhiteNoise")
        n.noise_dimensions = dims
        snap = tree.nodes.new("ShaderNodeVectorMath")
        snap.operation = "SNAP"
        snap.inputs[1].default_value = (0.1, 0.1, 0.1)
        sep = tree.nodes.new("ShaderNodeSeparateXYZ")
        tree.links.new(direction, snap.inputs[0])
        tree.links.new(snap.outputs[0], sep.inputs[0])
        tree.links.new(sep.outputs["Z"], _sock(n, "W"))
        tree.links.new(snap.outputs[0], _sock(n, "Vector"))
        return n.outputs[output]
    return build


@pytest.mark.parametrize("dims,output", [("1D", "Color"), ("2D", "Value"), ("3D", "Color"), ("4D", "Color")])
def test_white_noise_is_cycles_white_noise(bpy_module, tmp_path, dims, output):
    ours = _render(bpy_module, _white(dims, output), "OVTIGRE", tmp_path)
    cycles = _render(bpy_module, _white(dims, output), "CYCLES", tmp_path)
    same = (np.abs(ours - cycles) <= 1e-6).all(axis=-1).mean()
    assert same >= 0.97, same
