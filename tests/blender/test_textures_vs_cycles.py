"""The procedural textures (Noise, Voronoi, White Noise, Wave, Magic, Brick, Gabor) and converters
against Cycles value for value: the world's colour is the texture of the camera ray's direction,
so one sample per pixel with a 0.01-pixel filter reads the texture at (nearly) the same point in
both engines, with no Monte Carlo noise.

Claims: every configuration of each texture (each dimension count, fractal type, feature and
metric, wave type and profile, magic depth, brick offset and squash, Gabor's two kinds, isotropic
and not, distortion, detail, each output), at scales where its features span pixels, agrees with
Cycles at 99% of the pixels within what the two engines' sample positions allow: they lie within
0.01 pixel of each other, so the values may differ by 0.01 of the texture's change to the next
pixel (the bound takes twice that) or by float32 rounding where it is flat. A W shifted by a
quarter breaks that agreement at most pixels (the claim can fail), and so does a Gabor noise
turned by a twentieth of a radian."""
import numpy as np
import pytest

pytestmark = pytest.mark.blender



def _sock(node, identifier):
    return next(s for s in node.inputs if s.identifier == identifier)


def _render(bpy, build, engine, tmp_path):
    from ovtigre.testkit.probe import render_probe, world_probe
    return render_probe(world_probe(build), engine, tmp_path / f"{engine}.exr")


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


def _local_change(img):
    """Per pixel and channel, the largest difference to its four neighbours."""
    pad = np.pad(img, ((1, 1), (1, 1), (0, 0)), mode="edge")
    centre = pad[1:-1, 1:-1]
    return np.max([np.abs(pad[1:-1, :-2] - centre), np.abs(pad[1:-1, 2:] - centre), np.abs(pad[:-2, 1:-1] - centre),
                   np.abs(pad[2:, 1:-1] - centre)], axis=0)


def _agree(bpy, texture, dims, tmp_path):
    """``texture(w_shift)`` builds the probe; ours and Cycles' agree, and for the textures that read W
    a W shifted by a quarter does not."""
    ours = _render(bpy, texture(0.0), "OVTIGRE", tmp_path)
    cycles = _render(bpy, texture(0.0), "CYCLES", tmp_path)
    # The two samples of a pixel lie within 0.01 pixel of each other: the texture differs between
    # them by at most 0.01 of its change to the next pixel (twice that, for margin), or where it is
    # flat by float32 rounding.
    bound = 0.02 * _local_change(cycles) + 1e-4 * max(float(np.abs(cycles).max()), 1.0)
    within = (np.abs(ours - cycles) <= bound).all(axis=-1).mean()
    assert within >= 0.99, within
    if dims in ("1D", "4D"):
        shifted = _render(bpy, texture(0.25), "CYCLES", tmp_path)
        assert (np.abs(shifted - cycles) <= bound).all(axis=-1).mean() < 0.5


@pytest.mark.parametrize("dims,kind,distortion,output", NOISE_CASES)
def test_noise_texture_is_cycles_noise(bpy_module, tmp_path, dims, kind, distortion, output):
    _agree(bpy_module, lambda shift: _noise(dims, kind, distortion, output, shift), dims, tmp_path)


def _voronoi(dims, feature, metric, output, detail=0.0, normalize=False, w_shift=0.0):
    def build(tree, direction):
        n = tree.nodes.new("ShaderNodeTexVoronoi")
        n.voronoi_dimensions, n.feature, n.distance, n.normalize = dims, feature, metric, normalize
        _sock(n, "Scale").default_value = 4.0 if detail < 1.5 else 1.5      # the finest octave's cells resolved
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
    _agree(bpy_module, lambda shift: _voronoi(dims, feature, metric, output, detail, normalize, shift), dims,
           tmp_path)


def _white(dims, output, w_shift=0.0):
    def build(tree, direction):
        n = tree.nodes.new("ShaderNodeTexWhiteNoise")
        n.noise_dimensions = dims
        snap = tree.nodes.new("ShaderNodeVectorMath")
        snap.operation = "SNAP"
        snap.inputs[1].default_value = (0.1, 0.1, 0.1)
        sep = tree.nodes.new("ShaderNodeSeparateXYZ")
        add = tree.nodes.new("ShaderNodeMath")
        add.inputs[1].default_value = w_shift
        tree.links.new(direction, snap.inputs[0])
        tree.links.new(snap.outputs[0], sep.inputs[0])
        tree.links.new(sep.outputs["Z"], add.inputs[0])
        tree.links.new(add.outputs[0], _sock(n, "W"))
        tree.links.new(snap.outputs[0], _sock(n, "Vector"))
        return n.outputs[output]
    return build


@pytest.mark.parametrize("dims,output", [("1D", "Color"), ("2D", "Value"), ("3D", "Color"), ("4D", "Color")])
def test_white_noise_is_cycles_white_noise(bpy_module, tmp_path, dims, output):
    _agree(bpy_module, lambda shift: _white(dims, output, shift), dims, tmp_path)


def _pattern(kind, output, **props):
    """A Wave, Magic, Brick or Gabor texture of the direction, its node properties and inputs set."""
    def build(tree, direction):
        n = tree.nodes.new(kind)
        for key, value in props.items():
            if key.startswith("in_"):
                _sock(n, key[3:].replace("_", " ")).default_value = value
            else:
                setattr(n, key, value)
        tree.links.new(direction, _sock(n, "Vector"))
        return _positive(tree, n.outputs[output])
    return build


PATTERN_CASES = {
    "wave-bands-sin": ("ShaderNodeTexWave", "Fac", dict(in_Scale=2.0)),
    "wave-rings-saw-distorted": ("ShaderNodeTexWave", "Color", dict(wave_type="RINGS", rings_direction="Z",
                                                                     wave_profile="SAW", in_Scale=1.5,
                                                                     in_Distortion=3.0, in_Detail_Scale=2.0)),
    "wave-diagonal-tri-phase": ("ShaderNodeTexWave", "Fac", dict(bands_direction="DIAGONAL", wave_profile="TRI",
                                                                  in_Scale=0.5, in_Phase_Offset=1.3)),
    "magic-depth-2": ("ShaderNodeTexMagic", "Color", dict(turbulence_depth=2, in_Scale=3.0)),
    "magic-depth-7": ("ShaderNodeTexMagic", "Fac", dict(turbulence_depth=7, in_Scale=1.0, in_Distortion=1.2)),
    "brick-colour": ("ShaderNodeTexBrick", "Color", dict(in_Scale=1.0, in_Mortar_Size=0.1,
                                                          in_Color1=(0.8, 0.3, 0.2, 1.0),
                                                          in_Color2=(0.4, 0.6, 0.9, 1.0),
                                                          in_Mortar=(0.9, 0.9, 0.8, 1.0), in_Mortar_Smooth=0.4,
                                                          in_Bias=0.1)),
    "brick-squashed": ("ShaderNodeTexBrick", "Fac", dict(in_Scale=1.0, offset=0.3, offset_frequency=3, squash=0.6,
                                                          squash_frequency=2, in_Mortar_Size=0.1)),
    "gabor-2d-value": ("ShaderNodeTexGabor", "Value", dict(in_Scale=3.0, in_Frequency=1.5, in_Anisotropy=0.6,
                                                            in_Orientation_2D=0.4)),
    "gabor-2d-phase-isotropic": ("ShaderNodeTexGabor", "Phase", dict(in_Scale=2.0, in_Frequency=1.0,
                                                                      in_Anisotropy=0.0)),
    "gabor-3d-intensity": ("ShaderNodeTexGabor", "Intensity", dict(gabor_type="3D", in_Scale=2.5, in_Frequency=1.2,
                                                                    in_Anisotropy=0.3,
                                                                    in_Orientation_3D=(0.3, 0.5, 0.8))),
    "gabor-3d-value-anisotropic": ("ShaderNodeTexGabor", "Value", dict(gabor_type="3D", in_Scale=2.0,
                                                                        in_Frequency=0.8)),
}


@pytest.mark.parametrize("case", list(PATTERN_CASES))
def test_pattern_texture_is_cycles_pattern(bpy_module, tmp_path, case):
    kind, output, props = PATTERN_CASES[case]
    _agree(bpy_module, lambda shift: _pattern(kind, output, **props), "3D", tmp_path)


def test_a_turned_gabor_is_told_apart(bpy_module, tmp_path):
    kind, output, props = PATTERN_CASES["gabor-2d-value"]
    ours = _render(bpy_module, _pattern(kind, output, **props), "OVTIGRE", tmp_path)
    cycles = _render(bpy_module, _pattern(kind, output, **{**props, "in_Orientation_2D": 0.45}), "CYCLES", tmp_path)
    bound = 0.02 * _local_change(cycles) + 1e-4 * max(float(np.abs(cycles).max()), 1.0)
    assert (np.abs(ours - cycles) <= bound).all(axis=-1).mean() < 0.5


def _converter(kind, output, setup):
    """A converter node fed the direction (through ``setup(tree, node, direction)``), its output made
    positive; Vector Rotate, Separate/Combine Color in HSL and the vector Map Range."""
    def build(tree, direction):
        n = tree.nodes.new(kind)
        setup(tree, n, direction)
        out = n.outputs[output]
        if out.type != "VECTOR" and out.type != "RGBA":
            combine = tree.nodes.new("ShaderNodeCombineXYZ")
            for k, name in enumerate(("X", "Y", "Z")):
                tree.links.new(n.outputs[k], combine.inputs[name])
            out = combine.outputs[0]
        return _positive(tree, out)
    return build


def _rotate(kind, invert=False):
    def setup(tree, n, direction):
        n.rotation_type, n.invert = kind, invert
        _sock(n, "Center").default_value = (0.2, -0.1, 0.3)
        _sock(n, "Axis").default_value = (1.0, 2.0, -0.5)
        _sock(n, "Angle").default_value = 1.1
        _sock(n, "Rotation").default_value = (0.4, -0.7, 1.3)
        tree.links.new(direction, _sock(n, "Vector"))
    return setup


def _hsl(separate):
    def setup(tree, n, direction):
        n.mode = "HSL"
        if separate:
            tree.links.new(_positive(tree, direction), n.inputs[0])
        else:
            sep = tree.nodes.new("ShaderNodeSeparateXYZ")
            tree.links.new(_positive(tree, direction), sep.inputs[0])
            for k in range(3):
                tree.links.new(sep.outputs[k], n.inputs[k])
    return setup


def _map_range_vector(kind, clamp, degenerate=False):
    def setup(tree, n, direction):
        n.data_type, n.interpolation_type, n.clamp = "FLOAT_VECTOR", kind, clamp
        ins = {s.identifier: s for s in n.inputs}
        ins["From_Min_FLOAT3"].default_value = (-0.5, 0.2, -1.0)
        ins["From_Max_FLOAT3"].default_value = (0.5, 0.2 if degenerate else 0.9, 0.3)
        ins["To_Min_FLOAT3"].default_value = (0.1, 0.7, 2.0)
        ins["To_Max_FLOAT3"].default_value = (1.5, -0.4, 0.5)
        ins["Steps_FLOAT3"].default_value = (3.0, 5.0, 0.0)
        tree.links.new(direction, ins["Vector"])
    return setup


def _spectral(name, lo, hi):
    """The node's input (Temperature, Wavelength) swept over [lo, hi] by the direction's x, which
    spans -0.88 to 0.47 in the probe's view (both ends of the sweep are reached, and held)."""
    def setup(tree, n, direction):
        sep, sweep = tree.nodes.new("ShaderNodeSeparateXYZ"), tree.nodes.new("ShaderNodeMapRange")
        for k, v in enumerate((-0.8, 0.4, lo, hi), start=1):
            sweep.inputs[k].default_value = v
        tree.links.new(direction, sep.inputs[0])
        tree.links.new(sep.outputs["X"], sweep.inputs[0])
        tree.links.new(sweep.outputs[0], n.inputs[name])
    return setup


CONVERTER_CASES = {
    "blackbody": ("ShaderNodeBlackbody", "Color", _spectral("Temperature", 500.0, 14000.0)),
    "wavelength": ("ShaderNodeWavelength", "Color", _spectral("Wavelength", 350.0, 800.0)),
    "rotate-axis-angle": ("ShaderNodeVectorRotate", "Vector", _rotate("AXIS_ANGLE")),
    "rotate-axis-angle-inverted": ("ShaderNodeVectorRotate", "Vector", _rotate("AXIS_ANGLE", True)),
    "rotate-x": ("ShaderNodeVectorRotate", "Vector", _rotate("X_AXIS")),
    "rotate-y-inverted": ("ShaderNodeVectorRotate", "Vector", _rotate("Y_AXIS", True)),
    "rotate-z": ("ShaderNodeVectorRotate", "Vector", _rotate("Z_AXIS")),
    "rotate-euler": ("ShaderNodeVectorRotate", "Vector", _rotate("EULER_XYZ")),
    "rotate-euler-inverted": ("ShaderNodeVectorRotate", "Vector", _rotate("EULER_XYZ", True)),
    "separate-hsl": ("ShaderNodeSeparateColor", "Red", _hsl(True)),
    "combine-hsl": ("ShaderNodeCombineColor", "Color", _hsl(False)),
    "map-range-vector-linear-clamped": ("ShaderNodeMapRange", "Vector", _map_range_vector("LINEAR", True)),
    "map-range-vector-stepped": ("ShaderNodeMapRange", "Vector", _map_range_vector("STEPPED", False)),
    "map-range-vector-smoothstep": ("ShaderNodeMapRange", "Vector", _map_range_vector("SMOOTHSTEP", True)),
    "map-range-vector-smootherstep-empty-range": ("ShaderNodeMapRange", "Vector",
                                                  _map_range_vector("SMOOTHERSTEP", False, True)),
}


@pytest.mark.parametrize("case", list(CONVERTER_CASES))
def test_converter_is_cycles_converter(bpy_module, tmp_path, case):
    """Vector Rotate (each type, inverted), HSL colours, the vector Map Range, Blackbody (every
    interval of its fit and both ends) and Wavelength (past both ends of the visible) against
    Cycles, as the textures: one sample per pixel of the world's colour."""
    kind, output, setup = CONVERTER_CASES[case]
    _agree(bpy_module, lambda shift: _converter(kind, output, setup), "3D", tmp_path)


def test_a_worlds_attributes_are_cycles_attributes(bpy_module, tmp_path):
    """The Attribute node in a world: View Layer looks in the view layer, then the scene, then the
    world (one value a render); Object and Instancer find nothing there (the world has no object).
    The world's colour tint x level + glow + the object's colour is Cycles' (and is what the lookup
    rule gives)."""
    bpy = bpy_module

    def build(tree, direction):
        bpy.context.view_layer["tint"] = (0.2, 0.5, 0.9)
        bpy.context.scene["level"] = 0.7
        bpy.context.scene["tint"] = (9.0, 9.0, 9.0)              # the view layer's comes first
        bpy.data.worlds["Probe"]["glow"] = (0.05, 0.1, 0.0)          # the probe's world

        def attribute(name, kind):
            n = tree.nodes.new("ShaderNodeAttribute")
            n.attribute_type, n.attribute_name = kind, name
            return n
        scale = tree.nodes.new("ShaderNodeVectorMath")
        scale.operation = "SCALE"
        tree.links.new(attribute("tint", "VIEW_LAYER").outputs["Vector"], scale.inputs[0])
        tree.links.new(attribute("level", "VIEW_LAYER").outputs["Fac"], _sock(scale, "Scale"))
        total = scale.outputs[0]
        for name, kind in (("glow", "VIEW_LAYER"), ("color", "OBJECT"), ("tint", "INSTANCER")):
            add = tree.nodes.new("ShaderNodeVectorMath")
            tree.links.new(total, add.inputs[0])
            tree.links.new(attribute(name, kind).outputs["Vector"], add.inputs[1])
            total = add.outputs[0]
        return total
    ours = _render(bpy, build, "OVTIGRE", tmp_path)
    cycles = _render(bpy, build, "CYCLES", tmp_path)
    expected = np.array([0.2 * 0.7 + 0.05, 0.5 * 0.7 + 0.1, 0.9 * 0.7])
    assert np.allclose(cycles, expected, rtol=1e-5) and np.allclose(ours, expected, rtol=1e-5)


TEXTURE_MAPPINGS = {
    "point": dict(vector_type="POINT", translation=(0.3, -0.2, 0.1), rotation=(0.2, 0.5, -0.4), scale=(1.5, 0.7, 2.0)),
    "texture": dict(vector_type="TEXTURE", translation=(0.1, 0.4, 0.0), rotation=(0.0, 0.3, 0.9),
                    scale=(0.6, 1.2, 1.0)),
    "vector-axes": dict(vector_type="VECTOR", rotation=(0.4, 0.0, 0.2), scale=(2.0, 1.0, 1.5), mapping_x="Y",
                        mapping_y="Z", mapping_z="NONE"),
    # Min and Max are set but not read: Cycles' Blender sync copies them only for the old Mapping node.
    "normal-min-max": dict(vector_type="NORMAL", rotation=(0.3, -0.6, 0.1), scale=(1.0, 0.5, 1.0), use_min=True,
                           min=(-0.4, -0.5, -0.3), use_max=True, max=(0.6, 0.5, 0.7)),
}


@pytest.mark.parametrize("node", ["ShaderNodeTexNoise", "ShaderNodeTexChecker", "ShaderNodeTexGabor"])
@pytest.mark.parametrize("mapping", list(TEXTURE_MAPPINGS))
def test_a_texture_nodes_own_mapping_is_cycles_mapping(bpy_module, tmp_path, node, mapping):
    """A texture node's sidebar Texture Mapping (type, translation, rotation, scale, axis projection)
    moves its Vector as Cycles' TextureMapping does; a texture without it differs (a checker agrees
    with a moved one at about half of the pixels by chance)."""
    def build(with_mapping):
        def make(tree, direction):
            n = tree.nodes.new(node)
            _sock(n, "Scale").default_value = {"ShaderNodeTexChecker": 3.0, "ShaderNodeTexGabor": 1.5}.get(node, 5.0)
            if with_mapping:
                for key, value in TEXTURE_MAPPINGS[mapping].items():
                    setattr(n.texture_mapping, key, value)
            tree.links.new(direction, _sock(n, "Vector"))
            return _positive(tree, n.outputs[0])
        return make
    ours = _render(bpy_module, build(True), "OVTIGRE", tmp_path)
    cycles = _render(bpy_module, build(True), "CYCLES", tmp_path)
    bound = 0.02 * _local_change(cycles) + 1e-4 * max(float(np.abs(cycles).max()), 1.0)
    assert (np.abs(ours - cycles) <= bound).all(axis=-1).mean() >= 0.99
    unmapped = _render(bpy_module, build(False), "CYCLES", tmp_path)
    assert (np.abs(unmapped - cycles) <= bound).all(axis=-1).mean() < 0.75
