"""Shader programs against closed forms: each node's instruction evaluated by the kernel at a chosen
shading point, read back through a probe lobe, and compared with its definition (Cycles' and
Blender's: safe math, pixel-centred texels, B-spline cubic, Euler XYZ mapping, the bump gradient)."""
import math

import numpy as np
import pytest

from ovtigre.core import Material
from ovtigre.core.kernel.closure.layout import C_F0, C_ROUGHNESS, C_WEIGHT, CONDUCTOR, D_WEIGHT, DIFFUSE
from ovtigre.core.kernel.shader import ops as O
from ovtigre.core.shader import ProgramBuilder, ShaderLibrary
from ovtigre.core.shader.tables import evaluate, neutral_context


def _probe(b, value=None, color=None):
    """A conductor lobe whose roughness column carries ``value`` and f0 columns ``color`` (the
    columns a lobe's parameters are copied to unclipped)."""
    one = b.const(1.0)
    parts = [(b.const(1.0, 1.0, 1.0), 3), (value if value is not None else b.const(0.5), 1), (b.const(1.0), 1),
             (color if color is not None else b.const(1.0, 1.0, 1.0), 3), (b.const(1.0, 1.0, 1.0), 3),
             (b.const(1.0), 1), (b.const(1.0), 1)]
    b.lobe(CONDUCTOR, C_WEIGHT, parts, one)


def _run(b, ctx=None):
    row, mask, emission = evaluate(b.build(), ctx)
    return row


def _ctx(uv=(0.0, 0.0), p=(0.0, 0.0, 0.0)):
    ctx = neutral_context()
    ctx[O.CTX_UV:O.CTX_UV + 2] = uv
    ctx[O.CTX_P:O.CTX_P + 3] = p
    return ctx


MATH_CASES = [
    ("ADD", 2.0, 3.0, 0, 5.0), ("DIVIDE", 1.0, 0.0, 0, 0.0), ("DIVIDE", 3.0, 4.0, 0, 0.75),
    ("POWER", -2.0, 0.5, 0, 0.0), ("POWER", -2.0, 3.0, 0, -8.0), ("LOGARITHM", 8.0, 2.0, 0, 3.0),
    ("LOGARITHM", -1.0, 2.0, 0, 0.0), ("SQRT", -4.0, 0, 0, 0.0), ("INVERSE_SQRT", 4.0, 0, 0, 0.5),
    ("MULTIPLY_ADD", 2.0, 3.0, 4.0, 10.0), ("COMPARE", 1.0, 1.05, 0.1, 1.0), ("COMPARE", 1.0, 1.2, 0.1, 0.0),
    ("MODULO", -7.0, 3.0, 0, -1.0), ("FLOORED_MODULO", -7.0, 3.0, 0, 2.0), ("MODULO", 5.0, 0.0, 0, 0.0),
    ("WRAP", 5.5, 2.0, 1.0, 1.5), ("SNAP", 7.3, 2.0, 0, 6.0), ("PINGPONG", 2.5, 1.0, 0, 0.5),
    ("PINGPONG", -0.25, 1.0, 0, 0.25), ("ROUND", -1.5, 0, 0, -1.0), ("TRUNC", -1.7, 0, 0, -1.0),
    ("FRACT", -1.25, 0, 0, 0.75), ("SIGN", -3.0, 0, 0, -1.0),
    ("SMOOTH_MIN", 1.0, 1.2, 0.5, 1.0 - 0.3 ** 3 / 0.5 ** 2 / 6),
    ("SMOOTH_MAX", 1.0, 1.2, 0.5, 1.2 + 0.3 ** 3 / 0.5 ** 2 / 6), ("ARCSINE", 2.0, 0, 0, math.pi / 2),
    ("ARCTAN2", 1.0, -1.0, 0, math.atan2(1.0, -1.0)), ("DEGREES", math.pi, 0, 0, 180.0),
    ("LESS_THAN", 1.0, 2.0, 0, 1.0), ("GREATER_THAN", 1.0, 2.0, 0, 0.0),
]


@pytest.mark.parametrize("name,a,b,c,expected", MATH_CASES)
def test_math_node(name, a, b, c, expected):
    builder = ProgramBuilder(ShaderLibrary())
    out = builder.math(name, builder.const(a), builder.const(b), builder.const(c))
    _probe(builder, value=out)
    assert _run(builder)[C_ROUGHNESS] == pytest.approx(expected, abs=1e-12)


def test_math_clamp_and_every_operation_is_defined():
    """Every Math operation gives a finite value on ordinary inputs; the clamp option clamps."""
    for name in O.MATH_NAMES:
        b = ProgramBuilder(ShaderLibrary())
        _probe(b, value=b.math(name, b.const(0.3), b.const(1.7), b.const(0.2), clamp=True))
        v = _run(b)[C_ROUGHNESS]
        assert 0.0 <= v <= 1.0, name


def _image_program(pixels, uv, interpolation, extension, srgb=False):
    lib = ShaderLibrary()
    b = ProgramBuilder(lib)
    tex = lib.image("img", pixels, srgb=srgb)
    vec = b.context(O.CTX_UV, 3)
    color, _ = b.scalar_op(O.OP_IMAGE, (tex, vec), ins=[(vec, 3)], n_out=2,
                           after=(O.INTERP[interpolation], O.EXTEND[extension]))
    _probe(b, color=color)
    return _run(b, _ctx(uv))[C_F0:C_F0 + 3]


# A 4 x 2 float image whose red channel is 10 x + 100 y (x, y texel indices, y from the bottom).
_PIXELS = np.zeros((2, 4, 4), np.float32)
_PIXELS[..., 0] = np.arange(4)[None, :] * 10.0 + np.arange(2)[:, None] * 100.0
_PIXELS[..., 3] = 1.0


@pytest.mark.parametrize("uv,extension,expected", [
    ((0.30, 0.80), "REPEAT", 110.0),            # texel (1, 1)
    ((1.30, -0.20), "REPEAT", 110.0),           # wrapped to (0.30, 0.80)
    ((1.30, -0.20), "EXTEND", 30.0),            # clamped to (3, 0)
    ((1.30, 0.20), "CLIP", 0.0),
    ((1.30, 0.20), "MIRROR", 20.0),             # x = 1.3 mirrors to texel 2 (5.2 texels -> 2.8)
])
def test_image_closest(uv, extension, expected):
    assert _image_program(_PIXELS, uv, "Closest", extension)[0] == pytest.approx(expected)


def test_image_linear_is_bilinear_between_pixel_centres():
    # u = 0.5 is x = 2.0 texels: halfway between the centres of texels 1 and 2; v = 0.5 likewise.
    assert _image_program(_PIXELS, (0.5, 0.5), "Linear", "REPEAT")[0] == pytest.approx(0.5 * (10 + 20) + 50.0)
    # At a texel's centre the texel itself.
    assert _image_program(_PIXELS, (2.5 / 4, 0.25), "Linear", "REPEAT")[0] == pytest.approx(20.0)
    # Between the last and the first column, repeat wraps and extend holds.
    assert _image_program(_PIXELS, (1.0, 0.25), "Linear", "REPEAT")[0] == pytest.approx(0.5 * (30 + 0))
    assert _image_program(_PIXELS, (1.0, 0.25), "Linear", "EXTEND")[0] == pytest.approx(30.0)


def test_clip_fades_past_the_edge_as_cycles_filters_it():
    """Clip reads the texels outside the image as transparent black, so Linear and Cubic fade to 0
    across the half texel beyond [0, 1] (Cycles' CPU filter, checked against a Cycles render of an
    emissive strip); only Closest cuts off at the edge."""
    row = np.zeros((1, 4, 4), np.float32)
    row[0, :, 0] = 8.0
    # u = 1 + 1/16 is x = 4.25 texels: 0.75 of the way from texel 3's centre to the black beyond.
    assert _image_program(row, (1.0625, 0.5), "Linear", "CLIP")[0] == pytest.approx(0.25 * 8.0)
    assert _image_program(row, (-0.0625, 0.5), "Linear", "CLIP")[0] == pytest.approx(0.25 * 8.0)
    # Cubic at x = 4.25: the B-spline weights at t = 0.75 of texels 2, 3 (inside) and 4, 5 (black);
    # down the one row, the rows above and below are black too, leaving its centre weight 2/3.
    w = [(1 - 0.75) ** 3 / 6, (3 * 0.75 ** 3 - 6 * 0.75 ** 2 + 4) / 6]
    assert _image_program(row, (1.0625, 0.5), "Cubic", "CLIP")[0] == pytest.approx(8.0 * sum(w) * 2 / 3)
    assert _image_program(row, (1.0625, 0.5), "Closest", "CLIP")[0] == 0.0
    assert _image_program(row, (0.999, 0.5), "Closest", "CLIP")[0] == 8.0


def test_image_cubic_is_the_uniform_b_spline():
    """On a row that is linear in x (extend keeps it linear past the ends) a cubic B-spline reproduces
    the line; on a spike it spreads the B-spline's weights (1/6, 2/3, 1/6) at a texel centre."""
    line = np.zeros((1, 8, 4), np.float32)
    line[0, :, 0] = np.arange(8) * 2.0
    assert _image_program(line, (3.3 / 8, 0.5), "Cubic", "EXTEND")[0] == pytest.approx(2.0 * (3.3 - 0.5))
    spike = np.zeros((1, 8, 4), np.float32)
    spike[0, 4, 0] = 6.0
    for texel, weight in ((3, 1.0), (4, 4.0), (5, 1.0), (6, 0.0)):
        assert _image_program(spike, ((texel + 0.5) / 8, 0.5), "Cubic", "REPEAT")[0] == pytest.approx(weight)


def test_bytes_stay_bytes_and_srgb_decodes_after_filtering():
    lib = ShaderLibrary()
    lib.image("a", np.zeros((4, 8, 4), np.uint8), srgb=True)
    lib.image("b", np.full((2, 2, 4), 0.1, np.float32))
    assert lib.texture_bytes == 4 * 8 * 4 + 4 * 2 * 2 * 4
    two = np.array([[[0, 0, 0, 255], [255, 255, 255, 255]]], np.uint8)
    mid = _image_program(two, (0.5, 0.5), "Linear", "EXTEND", srgb=True)[0]
    assert mid == pytest.approx(((0.5 + 0.055) / 1.055) ** 2.4)       # decode(mean), not mean(decode)


def _kinds_of_image(rng, h=3, w=5):
    """(pixels, bytes per pixel as stored) of each storage: RGBA bytes, grey bytes, float32, halves
    (with a negative, the smallest normal and subnormal halves and the largest), grey halves."""
    rgba8 = rng.integers(0, 256, (h, w, 4)).astype(np.uint8)
    grey8 = np.repeat(rng.integers(0, 256, (h, w, 1)), 4, axis=2).astype(np.uint8)
    grey8[..., 3] = 255
    floats = rng.normal(size=(h, w, 4)).astype(np.float32)
    halves = rng.normal(size=(h, w, 4)).astype(np.float16)
    halves.flat[:4] = (-2.5, 2.0 ** -14, 2.0 ** -24, 65504.0)
    grey_halves = np.ones((h, w, 4), np.float16)
    grey_halves[..., :3] = rng.uniform(0, 4, (h, w, 1)).astype(np.float16)
    return [(rgba8, 4), (grey8, 1), (floats, 16), (halves.astype(np.float32), 8), (grey_halves.astype(np.float32), 2)]


def test_images_are_stored_as_small_as_cycles_stores_them_and_read_back_exactly():
    """Cycles keeps a grey image in one channel and a half EXR as halves; so do we, judged by the
    pixels (grey and opaque; every value a half float holds), and each texel reads back as given."""
    rng = np.random.default_rng(5)
    for pixels, size in _kinds_of_image(rng):
        lib = ShaderLibrary()
        lib.image("img", pixels)
        assert lib.texture_bytes == size * pixels.shape[0] * pixels.shape[1], (pixels.dtype, size)
        expected = pixels * (1.0 / 255.0) if pixels.dtype == np.uint8 else pixels
        for y in range(pixels.shape[0]):
            for x in range(pixels.shape[1]):
                got = _image_program(pixels, ((x + 0.5) / pixels.shape[1], (y + 0.5) / pixels.shape[0]),
                                     "Closest", "REPEAT")
                np.testing.assert_array_equal(got, expected[y, x, :3])


def test_half_floats_decode_as_ieee_halves():
    """Every one of the 65536 half bit patterns, read from the byte pool, is numpy's float16 value."""
    from ovtigre.core.kernel.shader.texture import _half
    every = np.arange(65536, dtype=np.uint16)
    pool = every.astype("<u2").view(np.uint8)
    decoded = np.array([_half(pool, 2 * i) for i in range(65536)])
    np.testing.assert_array_equal(decoded, every.view(np.float16).astype(np.float64))


def test_checker_cells():
    """Cycles' checker: Color1 where the cell's x and y parities differ, the other way round on odd z."""
    for p, expected in (((0.1, 0.1, 0.1), 0.0), ((1.1, 0.1, 0.1), 1.0), ((1.1, 1.1, 0.1), 0.0),
                        ((0.1, 0.1, 1.1), 1.0), ((-0.1, 0.1, 0.1), 1.0)):
        b = ProgramBuilder(ShaderLibrary())
        vec = b.context(O.CTX_P, 3)
        c1, c2, scale = b.const(1, 1, 1), b.const(0, 0, 0), b.const(1.0)
        _, fac = b.scalar_op(O.OP_CHECKER, (vec, c1, c2, scale), ins=[(vec, 3), (c1, 3), (c2, 3), (scale, 1)],
                             n_out=2)
        _probe(b, value=fac)
        assert _run(b, _ctx(p=p))[C_ROUGHNESS] == expected, p


def test_mapping_point_and_texture_are_inverses():
    v, loc, rot, scale = (0.3, -0.7, 1.2), (1.0, 2.0, -0.5), (0.4, -0.9, 1.3), (2.0, 0.5, 1.5)
    cx, cy, cz = np.cos(rot)
    sx, sy, sz = np.sin(rot)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    expected = rz @ ry @ rx @ (np.array(scale) * v) + loc            # Blender's Euler XYZ
    for kind, start, want in (("POINT", v, expected), ("TEXTURE", tuple(expected), v)):
        b = ProgramBuilder(ShaderLibrary())
        regs = [b.const(*x) for x in (start, loc, rot, scale)]
        out = b.scalar_op(O.OP_MAPPING, (O.MAPPING[kind], *regs), ins=[(r, 3) for r in regs])
        _probe(b, color=out)
        assert _run(b)[C_F0:C_F0 + 3] == pytest.approx(want, abs=1e-12), kind


def test_bump_of_a_linear_height_tilts_the_normal_by_its_gradient():
    """h = k x on the plane z = 0 with distance d: n = normalize(-d k, 0, 1), whatever the taps' step."""
    k, d = 0.8, 0.5
    for step in (1e-4, 1e-2):
        b = ProgramBuilder(ShaderLibrary())
        heights = []
        width = b.const(1.0)
        for tap in (0, 1, 2):
            b.emit(O.OP_OFFSET, (tap, width), ins=[(width, 1)])
            p = b.context(O.CTX_P, 3)
            heights.append(b.math("MULTIPLY", p, b.const(k)))
        b.emit(O.OP_OFFSET, (0, width), ins=[(width, 1)])
        block = b.block([(b.const(1.0), 1), (b.const(d), 1)] + [(h, 1) for h in heights] + [(width, 1)])
        n = b.context(O.CTX_N, 3)
        out = b.scalar_op(O.OP_BUMP, (block, n), ins=[(block, 6), (n, 3)], reads_context=True)
        _probe(b, color=out)
        ctx = neutral_context()
        ctx[O.CTX_DPDX:O.CTX_DPDX + 3] = (step, 0.3 * step, 0.0)      # any two independent tangents
        ctx[O.CTX_DPDY:O.CTX_DPDY + 3] = (-0.2 * step, step, 0.0)
        got = _run(b, ctx)[C_F0:C_F0 + 3]
        want = np.array([-d * k, 0.0, 1.0]) / np.hypot(d * k, 1.0)
        assert got == pytest.approx(want, abs=1e-9)


def test_mix_shader_weights_average_parameters_of_one_lobe_kind():
    """Two Diffuse BSDFs mixed by f give the mixed albedo; a constant program folds into the
    material's row and is not evaluated per hit."""
    b = ProgramBuilder(ShaderLibrary())
    f = 0.3
    b.lobe(DIFFUSE, D_WEIGHT, [(b.const(0.8, 0.2, 0.1), 3)], b.const(1 - f))
    b.lobe(DIFFUSE, D_WEIGHT, [(b.const(0.1, 0.5, 0.9), 3)], b.const(f))
    m = Material.from_program("Mixed", b.build())
    assert m.program is None
    assert m.diffuse == pytest.approx((1 - f) * np.array([0.8, 0.2, 0.1]) + f * np.array([0.1, 0.5, 0.9]))


def test_a_texture_makes_the_program_per_hit():
    b = ProgramBuilder(ShaderLibrary())
    uv = b.context(O.CTX_UV, 3)
    b.lobe(DIFFUSE, D_WEIGHT, [(uv, 3)], b.const(1.0))
    program = b.build()
    assert program.varying and program.needs == {"uv"}
    m = Material.from_program("UV", program)
    assert m.program is program and not m.is_lambertian


def test_a_lobe_whose_weight_is_constant_zero_and_what_only_it_reads_are_left_out():
    """A Principled BSDF's glass lobe at Transmission 0 is never present: the program keeps neither
    its instruction nor the texture math feeding only its tint, so no point pays for them, and the
    closure row it leaves is the one the whole program leaves."""
    from ovtigre.core.kernel.closure.layout import COLUMNS, GLASS

    def program(dead_lobe):
        b = ProgramBuilder(ShaderLibrary())
        uv = b.context(O.CTX_UV, 3)
        tint = b.math("SQRT", uv)                               # feeds the dead lobe only
        if dead_lobe:
            b.lobe(GLASS, COLUMNS["glass"]["weight"], [(b.const(0.0, 0.0, 0.0), 3), (tint, 1)], b.const(1.0))
        b.lobe(DIFFUSE, D_WEIGHT, [(uv, 3)], b.const(1.0))
        return b.build()

    pruned, plain = program(True), program(False)
    assert [int(op) for op in pruned.code[:, 0]] == [O.OP_CONTEXT, O.OP_LOBE]
    assert not pruned.may_add(GLASS)
    ctx = _ctx(uv=(0.3, 0.6))
    row, mask, _ = evaluate(pruned, ctx)
    row0, mask0, _ = evaluate(plain, ctx)
    assert mask == mask0 == DIFFUSE and np.array_equal(row, row0)


def test_parts_that_already_lie_in_order_are_their_own_block():
    """Channels read in order need no copy; read out of order they are copied into a new block."""
    for order, copies in (((0, 1, 2), 0), ((1, 0, 2), 3)):
        b = ProgramBuilder(ShaderLibrary())
        uv = b.context(O.CTX_UV, 3)
        block = b.block([(uv + k, 1) for k in order])
        assert (block == uv) == (copies == 0)
        b.lobe(DIFFUSE, D_WEIGHT, [(block, 3)], b.const(1.0))
        assert sum(int(op) == O.OP_COPY for op in b.build().code[:, 0]) == copies


@pytest.mark.parametrize("space", ["TANGENT", "WORLD"])
def test_a_flat_normal_map_colour_leaves_the_normal(space):
    """(0.5, 0.5, 1) is 'no change': the shading normal in tangent space, +z in world space (2 c - 1
    in every space; the world-space map read the raw colour before)."""
    b = ProgramBuilder(ShaderLibrary())
    strength, color = b.const(1.0), b.const(0.5, 0.5, 1.0)
    out = b.scalar_op(O.OP_NORMAL_MAP, (O.NMAP[space], strength, color), ins=[(strength, 1), (color, 3)],
                      reads_context=True)
    _probe(b, color=out)
    ctx = neutral_context()
    n = np.array([0.0, 0.6, 0.8]) if space == "TANGENT" else np.array([0.0, 0.0, 1.0])
    ctx[O.CTX_N:O.CTX_N + 3] = n
    ctx[O.CTX_TANGENT:O.CTX_TANGENT + 3] = (1.0, 0.0, 0.0)
    assert _run(b, ctx)[C_F0:C_F0 + 3] == pytest.approx(n, abs=1e-12)


@pytest.mark.parametrize("flags,expected", [(0, 1.6), (1, 1.2), (2, 1.0), (3, 1.0)])
def test_mix_colour_clamps_its_factor_and_result_separately(flags, expected):
    """ADD with factor 2 of 0.4 over 0.8: 0.8 + 2 * 0.4 = 1.6 unclamped; factor clamped 0.8 + 0.4 = 1.2,
    result clamped 1.0."""
    b = ProgramBuilder(ShaderLibrary())
    fac, a, c = b.const(2.0), b.const(0.8, 0.8, 0.8), b.const(0.4, 0.4, 0.4)
    out = b.scalar_op(O.OP_MIX_COLOR, (O.BLEND["ADD"], fac, a, c), ins=[(fac, 1), (a, 3), (c, 3)], after=(flags,))
    _probe(b, color=out)
    assert _run(b)[C_F0] == pytest.approx(expected)


@pytest.mark.parametrize("kind,p,expected", [
    ("LINEAR", (0.3, 0.9, 0.0), 0.3), ("LINEAR", (1.4, 0.0, 0.0), 1.0), ("QUADRATIC", (0.5, 0.0, 0.0), 0.25),
    ("EASING", (0.5, 0.0, 0.0), 0.5), ("EASING", (0.25, 0.0, 0.0), 3 * 0.0625 - 2 * 0.015625),
    ("DIAGONAL", (0.2, 0.6, 0.0), 0.4), ("RADIAL", (0.0, 1.0, 0.0), 0.75), ("RADIAL", (-1.0, -1e-9, 0.0), 0.0),
    ("SPHERICAL", (0.3, 0.4, 0.0), 0.499999), ("QUADRATIC_SPHERE", (0.3, 0.4, 0.0), 0.499999 ** 2),
])
def test_gradient_types(kind, p, expected):
    b = ProgramBuilder(ShaderLibrary())
    vec = b.context(O.CTX_P, 3)
    _, fac = b.scalar_op(O.OP_GRADIENT, (O.GRADIENT[kind], vec), ins=[(vec, 3)], n_out=2)
    _probe(b, value=fac)
    assert _run(b, _ctx(p=p))[C_ROUGHNESS] == pytest.approx(expected, abs=1e-9)


def test_a_layer_whose_weight_is_zero_at_the_neutral_point_keeps_its_ior_for_its_blend_curves():
    """The coat's Fresnel-blend curves are built from its IOR as the program's row at the neutral
    point reads it: a coat weight that is 0 there (a mask) must still leave the IOR (2.0) in the row,
    not the default 1.5."""
    from ovtigre.core.kernel.closure.layout import COAT, COLUMNS, LAYER_COAT
    from ovtigre.core.materials.microfacet import fresnel_blend_curves
    from ovtigre.core.shader import tables
    b = ProgramBuilder(ShaderLibrary())
    p = b.context(O.CTX_P, 3)
    mask = b.math("GREATER_THAN", p, b.const(0.5))              # 0 at the neutral point (x = 0)
    b.lobe(COAT, COLUMNS["coat"]["weight"], [(b.block([(mask, 1)] * 3), 3), (b.const(0.25), 1), (b.const(2.0), 1),
                                              (b.const(1.0, 1.0, 1.0), 3), (mask, 1), (b.const(1.0), 1)],
           b.const(1.0))
    program = b.build()
    sh = tables.table([program], program.library)
    np.testing.assert_allclose(sh.layer_blend[0, LAYER_COAT], fresnel_blend_curves(2.0))
    assert np.abs(fresnel_blend_curves(2.0) - fresnel_blend_curves(1.5)).max() > 0.01
