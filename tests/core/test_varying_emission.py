"""Emission that varies over a surface (kernel/integrator/emission.py), against a quadrature.

An orthographic camera looks down at a white ground; beside its view, a strip at height 1 emits
downwards with a radiance that steps from 0.5 to 4 halfway across (the program's Position x through
Greater Than): each of its two triangles straddles the step, so a light sample that took the
triangle's estimate for the radiance at its point would be wrong. The ground's radiance is
rho / pi times the irradiance, integrated over the strip by a fine midpoint rule, averaged over each
pixel (box filter). Every light strategy must agree with it within standard errors.

The same strip as an area lamp whose node graph steps its strength by the lamp's UV (u across its
X extent: kernel/light/surface.py) makes the same image; and a point lamp whose strength is the
ray's length squared (Light Falloff's Constant output) lights the ground without the inverse
square: rho / pi I s cos.
"""
import numpy as np
import pytest

from ovtigre.core import AreaLight, Camera, Material, PointLight, RenderSettings, Scene, render
from ovtigre.core.kernel.shader import ops as O
from ovtigre.core.shader import ProgramBuilder, ShaderLibrary
from ovtigre.testkit.shapes import merge, quad

RES = 8
RHO = 0.8
STRIP = dict(x=(1.2, 2.4), y=(-1.0, 1.0), z=1.0)
STEP, LOW, HIGH = 1.8, 0.5, 4.0


def _emitter():
    b = ProgramBuilder(ShaderLibrary())
    p = b.context(O.CTX_P, 3)
    step = b.math("GREATER_THAN", p, b.const(STEP))
    strength = b.math("MULTIPLY_ADD", step, b.const(HIGH - LOW), b.const(LOW))
    b.emission(b.const(1.0, 1.0, 1.0), strength, b.const(1.0))
    return Material.from_program("Strip", b.build())


def _camera():
    cam = np.eye(4)
    cam[:3, 3] = (0, 0, 5)
    return Camera(cam, projection="ORTHO", ortho_scale=2.0)


def _ground():
    return quad((0, 0, 0), (6, 0, 0), (0, 6, 0))


def _scene():
    (x0, x1), (y0, y1), z = STRIP["x"], STRIP["y"], STRIP["z"]
    strip = quad(((x0 + x1) / 2, (y0 + y1) / 2, z), (0, y1 - y0, 0), (x1 - x0, 0, 0))     # faces down
    v, t = merge(_ground(), strip)
    return Scene(v, t, material_ids=np.array([0, 0, 1, 1]), materials=[Material("Ground", diffuse=(RHO,) * 3),
                                                                        _emitter()], camera=_camera())


def _stepped_graph():
    b = ProgramBuilder(ShaderLibrary())
    u = b.context(O.CTX_UV, 3)
    step = b.math("GREATER_THAN", u, b.const(0.5))
    b.emission(b.const(1.0, 1.0, 1.0), b.math("MULTIPLY_ADD", step, b.const(HIGH - LOW), b.const(LOW)), b.const(1.0))
    return b.build()


def _lamp_scene(*lamps):
    v, t = _ground()
    return Scene(v, t, material_ids=np.zeros(2, np.int64), materials=[Material("Ground", diffuse=(RHO,) * 3)],
                 lights=list(lamps), camera=_camera())


def _strip_lamp(graph, scale=1.0, mirrored=False):
    """The strip as an area lamp of radiance ``scale`` times its ``graph``'s strength (power pi A
    scale); ``mirrored``: its mirror image in x = 0 (the lamp's transform mirrored, and with it its
    UV)."""
    (x0, x1), (y0, y1), z = STRIP["x"], STRIP["y"], STRIP["z"]
    m = np.eye(4)
    m[:3, 3] = ((x0 + x1) / 2, (y0 + y1) / 2, z)
    if mirrored:
        m = np.diag([-1.0, 1.0, 1.0, 1.0]) @ m
    area = (x1 - x0) * (y1 - y0)
    return AreaLight(m, x1 - x0, y1 - y0, (np.pi * area * scale,) * 3, emission=graph)


def _expected(n_sub=6, n_q=240):
    """rho / pi E averaged over each pixel's square, E by a midpoint rule over the strip."""
    (x0, x1), (y0, y1), z = STRIP["x"], STRIP["y"], STRIP["z"]
    qx = x0 + (np.arange(n_q) + 0.5) / n_q * (x1 - x0)
    qy = y0 + (np.arange(n_q) + 0.5) / n_q * (y1 - y0)
    qx, qy = np.meshgrid(qx, qy, indexing="ij")
    le = np.where(qx > STEP, HIGH, LOW).ravel()
    da = (x1 - x0) * (y1 - y0) / n_q ** 2
    q = np.stack([qx.ravel(), qy.ravel()], -1)
    out = np.zeros((RES, RES))
    sub = (np.arange(RES * n_sub) + 0.5) / (RES * n_sub) * 2 - 1
    for j in range(RES):
        for i in range(RES):
            acc = 0.0
            for gy in sub[j * n_sub:(j + 1) * n_sub]:
                for gx in sub[i * n_sub:(i + 1) * n_sub]:
                    r2 = (q[:, 0] - gx) ** 2 + (q[:, 1] - gy) ** 2 + z * z
                    acc += np.sum(le * z * z / r2 ** 2) * da          # cos_g cos_q / r^2, both z / r
            out[j, i] = RHO / np.pi * acc / n_sub ** 2
    return out


@pytest.fixture(scope="module")
def expected():
    return _expected()


def _holds(scene, mode, samples, expected, seed=3):
    settings = RenderSettings(samples=samples, light_sampling=mode, max_bounces=1, filter_type="BOX", seed=seed)
    film = render(scene, settings, RES, RES)
    img = film.mean()[..., 0]
    se = np.sqrt(film.variance_of_mean()[..., 0])
    rows = expected[::-1]             # film rows from the top (the image is symmetric in y)
    z = (img - rows) / se
    assert np.abs(z).max() <= 4.5, (mode, np.abs(z).max(), img.mean(), rows.mean())
    assert abs(img.mean() - rows.mean()) <= 4 * np.sqrt((se ** 2).mean() / img.size), (mode, img.mean(), rows.mean())


@pytest.mark.parametrize("mode, samples", [("MIS", 256), ("LIGHTS", 256), ("BSDF", 4096)])
def test_ground_lit_by_a_stepped_emitter_is_the_quadrature(mode, samples, expected):
    """BSDF sampling alone finds the strip in ~1% of its paths from the far pixels: it needs 4096 of
    them for each pixel's variance estimate to hold."""
    _holds(_scene(), mode, samples, expected)


@pytest.mark.parametrize("mode, samples", [("MIS", 256), ("LIGHTS", 256), ("BSDF", 4096)])
def test_area_lamps_stepped_by_their_graphs_are_the_quadrature(mode, samples, expected):
    """Light samples evaluate the graph at their point, BSDF rays where they meet the lamp. Beside
    the strip lamp, its mirror image three times as bright: the pick weighs each lamp by its graph's
    mean (LE scaled), and the MIS weights must use the same probabilities as the light samples."""
    graph = _stepped_graph()
    _holds(_lamp_scene(_strip_lamp(graph), _strip_lamp(graph, 3.0, mirrored=True)), mode, samples,
           expected + 3.0 * expected[:, ::-1])


def test_light_falloff_constant_undoes_the_inverse_square():
    """A delta point lamp of intensity I = P / (4 pi) at height h, strength s t^2: the ground's
    radiance rho / pi I s cos(theta), averaged over each pixel."""
    h, s, power = 1.5, 0.7, 40.0
    b = ProgramBuilder(ShaderLibrary())
    t = b.context(O.CTX_RAY_LENGTH, 1)
    b.emission(b.const(1.0, 1.0, 1.0), b.math("MULTIPLY", b.math("MULTIPLY", t, t), b.const(s)), b.const(1.0))
    lamp = PointLight((0.3, 0.0, h), (power,) * 3, emission=b.build())
    sub = (np.arange(RES * 8) + 0.5) / (RES * 8) * 2 - 1
    gx, gy = np.meshgrid(sub, sub)
    cos = h / np.sqrt((gx - 0.3) ** 2 + gy ** 2 + h * h)
    expected = (RHO / np.pi * power / (4 * np.pi) * s * cos).reshape(RES, 8, RES, 8).mean(axis=(1, 3))
    _holds(_lamp_scene(lamp), "LIGHTS", 64, expected)
