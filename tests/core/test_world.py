"""World shaders: the environment projections against Cycles' formulas, the importance map against
its own image, the map sampler against its density (chi-square, normalisation, the density a ray
that escapes reads), and renders under worlds with closed forms: a white square under a world
whose radiance is linear in the direction's z, under a uniform environment image (equal to the
constant world of that radiance), and under a small bright disc. Each render claim is a mean
within 4 standard errors, for every light-sampling mode and with the world's sampling off."""
import math

import numpy as np
import pytest

from ovtigre.core import Camera, Material, RenderSettings, Scene, render
from ovtigre.core.kernel.shader import ops as O
from ovtigre.core.lights import LightSet
from ovtigre.core.materials import MaterialTable
from ovtigre.core.shader import ProgramBuilder, ShaderLibrary
from ovtigre.core.world import World


def _env_program(pixels, projection="EQUIRECTANGULAR", interpolation="Linear"):
    lib = ShaderLibrary()
    tex = lib.image("env", np.asarray(pixels, np.float32))
    b = ProgramBuilder(lib)
    d = b.context(O.CTX_P, 3)
    color, _ = b.scalar_op(O.OP_ENVIRONMENT, (tex, d), ins=[(d, 3)], n_out=2,
                           after=(O.INTERP[interpolation], O.ENV[projection]))
    b.emission(color, b.const(1.0), b.const(1.0))
    return b.build()


def _probe_uv(projection, d):
    """(u, v) that the environment lookup reads along d."""
    from ovtigre.core.kernel.shader.texture import environment_uv
    return environment_uv(O.ENV[projection], tuple(d))


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def test_equirectangular_projection_is_cycles():
    """Cycles: u = (atan2(y, x) - pi) / -2 pi, v = (acos(z) - pi) / -pi."""
    rng = np.random.default_rng(0)
    for d in rng.normal(size=(50, 3)):
        d = _unit(d)
        u, v = _probe_uv("EQUIRECTANGULAR", d)
        assert math.isclose(u, (math.atan2(d[1], d[0]) - math.pi) / (-2 * math.pi), abs_tol=1e-12)
        assert math.isclose(v, (math.acos(d[2]) - math.pi) / -math.pi, abs_tol=1e-12)
    assert _probe_uv("EQUIRECTANGULAR", (1, 0, 0)) == pytest.approx((0.5, 0.5))
    assert _probe_uv("EQUIRECTANGULAR", (0, 1, 0)) == pytest.approx((0.25, 0.5))


def test_mirror_ball_projection_inverts_cycles_mirror_ball():
    """Cycles' mirror ball: the point (2u - 1, -sqrt(..), 2v - 1) on the ball reflects the view along
    +Y into d; the lookup must return (u, v) for that d."""
    rng = np.random.default_rng(1)
    for u, v in rng.uniform(0.05, 0.95, (200, 2)):
        x, z = 2 * u - 1, 2 * v - 1
        if x * x + z * z > 0.98:
            continue
        n = np.array([x, -math.sqrt(1 - x * x - z * z), z])
        i = np.array([0.0, -1.0, 0.0])
        d = 2 * (n @ i) * n - i
        assert _probe_uv("MIRROR_BALL", d) == pytest.approx((u, v), abs=1e-9)


def _sky_pixels(w=64, h=32, seed=3, patch=True):
    rng = np.random.default_rng(seed)
    px = np.ones((h, w, 4), np.float32)
    px[..., :3] = rng.uniform(0.05, 1.0, (h, w, 3))
    if patch:
        px[20:23, 40:44, :3] = 40.0                      # a bright patch: the map must find it
    return px


def test_the_importance_map_is_the_image_at_its_own_resolution():
    """AUTOMATIC takes the environment image's size; its cells are then the texels, and Linear
    interpolation at texel centres returns them: the baked map is the image."""
    px = _sky_pixels()
    world = World(program=_env_program(px), environment_size=(64, 32))
    m = world.importance_map()
    assert m.radiance.shape == (32, 64, 3)
    np.testing.assert_allclose(m.radiance, px[..., :3], rtol=1e-6)
    sin = np.sin(np.pi * (np.arange(32) + 0.5) / 32)
    mean = (px[..., :3] * sin[:, None, None]).sum((0, 1)) / (sin.sum() * 64)
    np.testing.assert_allclose(world.color, mean, rtol=1e-9)


def test_sampling_settings_pick_the_map():
    prog = _env_program(_sky_pixels())
    assert World(program=prog, environment_size=(64, 32)).resolution == (64, 32)
    assert World(program=prog).resolution == (1024, 512)
    assert World(program=prog, sampling="MANUAL", map_resolution=256).resolution == (256, 128)
    assert not World(program=prog, sampling="NONE").sampled()
    constant = World(program=_env_program(np.ones((4, 8, 4))))          # a program that reads d varies
    assert constant.program is not None
    with pytest.raises(ValueError):
        World(sampling="SOMETIMES")


def _world_lights(world):
    scene = Scene(world=world)
    return LightSet(scene, (0.0, 0.0, 0.0), MaterialTable(scene.materials))


N = 200_000


def _expected_uv_bins(m, nu, nv):
    """Each (u, v) bin's probability under the map: per row, its probability times the part of the
    row inside the bin's v range, times the row's piecewise-linear CDF over the bin's u range."""
    h, w = m.conditional.shape[0], m.conditional.shape[1] - 1
    row_p = np.diff(m.marginal)
    cells_u = np.linspace(0, 1, w + 1)
    out = np.zeros((nv, nu))
    for bv in range(nv):
        v0, v1 = bv / nv, (bv + 1) / nv
        overlap = np.clip(np.minimum(np.arange(1, h + 1) / h, v1) - np.maximum(np.arange(h) / h, v0), 0, None) * h
        for bu in range(nu):
            u0, u1 = bu / nu, (bu + 1) / nu
            f = np.array([np.interp(u1, cells_u, m.conditional[j]) - np.interp(u0, cells_u, m.conditional[j])
                          for j in range(h)])
            out[bv, bu] = (row_p * overlap * f).sum()
    return out


def test_map_sampler_chi_square_in_bins_across_cells():
    """Bins of a 13 x 7 grid, which cut the map's 64 x 32 cells: counts against the map's probability."""
    from ovtigre.core.kernel.shader.texture import environment_uv
    world = World(program=_env_program(_sky_pixels()), environment_size=(64, 32))
    ls = _world_lights(world)
    s = ls.sample(np.zeros((N, 3)), np.random.default_rng(4).random((N, 2)))
    uv = np.array([environment_uv(0, tuple(d)) for d in s.wi])
    counts, _, _ = np.histogram2d(uv[:, 1], uv[:, 0], bins=(7, 13), range=((0, 1), (0, 1)))
    expected = N * _expected_uv_bins(world.importance_map(), 13, 7)
    assert expected.min() > 20
    chi2 = ((counts - expected) ** 2 / expected).sum()
    dof = counts.size - 1
    assert chi2 < dof + 5 * math.sqrt(2 * dof), (chi2, dof)


def test_map_density_integrates_to_one_and_is_what_an_escaping_ray_reads():
    world = World(program=_env_program(_sky_pixels()), environment_size=(64, 32))
    ls = _world_lights(world)
    s = ls.sample(np.zeros((20_000, 3)), np.random.default_rng(5).random((20_000, 2)))
    (_, pdf), = ls.escaped(np.zeros((20_000, 3)), s.wi)
    np.testing.assert_allclose(pdf, s.pdf, rtol=1e-9)
    # Midpoints of a (theta, phi) grid that cuts the cells: the sum of pdf sin(theta) dtheta dphi is 1.
    nt, nphi = 401, 803
    theta = (np.arange(nt) + 0.5) / nt * np.pi
    phi = (np.arange(nphi) + 0.5) / nphi * 2 * np.pi
    tt, pp = np.meshgrid(theta, phi, indexing="ij")
    d = np.stack([np.sin(tt) * np.cos(pp), np.sin(tt) * np.sin(pp), np.cos(tt)], -1).reshape(-1, 3)
    (_, pdf), = ls.escaped(np.zeros((len(d), 3)), d)
    total = (pdf * np.sin(tt).ravel()).sum() * (np.pi / nt) * (2 * np.pi / nphi)
    assert abs(total - 1.0) < 2e-3, total


RES, SCALE, RHO = 16, 2.0, 0.6


def _square_under(world, mode="MIS", samples=128, seed=1):
    """A white square facing +Z, seen from above by an orthographic camera: (its pixels' mean, its
    standard error) over the square's inner pixels, and the film."""
    v = np.array([[-0.6, -0.6, 0], [0.6, -0.6, 0], [0.6, 0.6, 0], [-0.6, 0.6, 0.0]])
    cam = np.eye(4)
    cam[2, 3] = 5.0
    scene = Scene(v, np.array([[0, 1, 2], [0, 2, 3]]), materials=[Material("White", diffuse=(RHO,) * 3)],
                  world=world, camera=Camera(cam, projection="ORTHO", ortho_scale=SCALE))
    settings = RenderSettings(samples=samples, seed=seed, sampler="random", filter_type="BOX", filter_width=1.0,
                              light_sampling=mode, max_bounces=1)
    f = render(scene, settings, RES, RES)
    inner = slice(RES // 2 - 4, RES // 2 + 4)
    m, var = f.mean()[inner, inner], f.variance_of_mean()[inner, inner]
    n = m.shape[0] * m.shape[1]
    return m.reshape(-1, 3).mean(0), np.sqrt(var.reshape(-1, 3).sum(0)) / n, f


def _linear_world(a, b, sampling="AUTOMATIC"):
    """Radiance a + b z along the direction (x, y, z), grey."""
    prog = ProgramBuilder(ShaderLibrary())
    d = prog.context(O.CTX_P, 3)
    le = prog.math("MULTIPLY_ADD", d + 2, prog.const(b), prog.const(a))
    prog.emission(prog.block([(le, 1)] * 3), prog.const(1.0), prog.const(1.0))
    return World(program=prog.build(), sampling=sampling, map_resolution=128)


@pytest.mark.parametrize("mode,sampling", [("MIS", "MANUAL"), ("LIGHTS", "MANUAL"), ("BSDF", "MANUAL"),
                                           ("MIS", "NONE")])
def test_square_under_a_world_linear_in_z(mode, sampling):
    """E = integral of (a + b cos) cos over the hemisphere = pi (a + 2 b / 3): the square is
    rho (a + 2 b / 3)."""
    a, b = 1.0, 0.8
    mean, se, _ = _square_under(_linear_world(a, b, sampling), mode)
    z = (mean - RHO * (a + 2 * b / 3)) / se
    assert np.all(np.abs(z) < 4.0), (mode, sampling, mean, z)


def test_a_uniform_environment_image_is_the_constant_world():
    """Through the map (non-uniform in solid angle) or as one colour: both give rho Lw on the square,
    and the camera sees Lw where it misses."""
    lw = np.array([0.2, 0.4, 0.8])
    px = np.ones((16, 32, 4), np.float32)
    px[..., :3] = lw
    for world in (World(program=_env_program(px)), World(lw)):
        mean, se, f = _square_under(world)
        assert np.all(np.abs((mean - RHO * lw) / se) < 4.0), (world.program, mean)
        np.testing.assert_allclose(f.mean()[0, 0], lw, rtol=1e-5)


def _disc_world(axis, cos_half, radiance):
    """Radiance ``radiance`` inside the cone (axis, half angle), 0 outside: a sun made of nodes."""
    prog = ProgramBuilder(ShaderLibrary())
    d = prog.context(O.CTX_P, 3)
    w = prog.const(*axis)
    dot = prog.scalar_op(O.OP_VECTOR_MATH, (O.VMATH["DOT_PRODUCT"], d, w, w, prog.const(0.0)),
                         ins=[(d, 3), (w, 3)], n_out=2)[1]
    inside = prog.math("GREATER_THAN", dot, prog.const(cos_half))
    prog.emission(prog.block([(inside, 1)] * 3), prog.const(radiance), prog.const(1.0))
    return World(program=prog.build(), sampling="MANUAL", map_resolution=512)


@pytest.mark.parametrize("mode", ["MIS", "BSDF"])
def test_square_under_a_small_bright_disc(mode):
    """A cap of half angle alpha around a direction at polar angle theta0 gives E = L pi sin^2(alpha)
    cos(theta0) (the cap above the horizon): the square is rho L sin^2(alpha) cos(theta0)."""
    alpha, theta0, radiance = 0.1, 0.7, 50.0
    axis = (math.sin(theta0), 0.0, math.cos(theta0))
    samples = 128 if mode == "MIS" else 2048
    mean, se, _ = _square_under(_disc_world(axis, math.cos(alpha), radiance), mode, samples)
    expected = RHO * radiance * math.sin(alpha) ** 2 * math.cos(theta0)
    assert np.all(np.abs((mean - expected) / se) < 4.0), (mode, mean, expected)
    if mode == "MIS":
        assert np.all(se < 0.01 * expected)            # the map finds the disc: a precise estimate


@pytest.mark.parametrize("mode", ["MIS", "LIGHTS", "BSDF"])
def test_a_constant_world_is_a_light_only_where_light_samples_alone_find_emitters(mode):
    """As Cycles, a world that does not vary is no light for MIS (BSDF rays find it: the white
    square's mean is exact, for a cosine-sampled diffuse under a uniform world, within float
    rounding), while lights-only sampling must sample it; each mode gives rho Lw."""
    from ovtigre.core import Renderer
    lw = np.array([0.2, 0.4, 0.8])
    mean, se, _ = _square_under(World(lw), mode, samples=64)
    assert np.all(np.abs(mean - RHO * lw) <= 4 * se + 1e-6), (mode, mean, se)
    v = np.array([[-0.6, -0.6, 0], [0.6, -0.6, 0], [0.6, 0.6, 0.0]])
    scene = Scene(v, np.array([[0, 1, 2]]), materials=[Material("White", diffuse=(RHO,) * 3)], world=World(lw))
    renderer = Renderer(scene, RenderSettings(samples=1, light_sampling=mode), 4, 4)
    assert ("light:world" in renderer.features) == (mode == "LIGHTS"), renderer.features
    renderer.close()
