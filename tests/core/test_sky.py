"""The Sky Texture's models by closed forms (tests/blender/test_sky_vs_cycles.py holds them against
Cycles value for value):

* a thin, purely Rayleigh atmosphere scatters into a zenith ray beta E p(mu) H (e^{-h0/H} - e^{-top/H}),
  which the single-scattering march must reproduce (its 32 midpoint steps: within 0.5%), and nothing
  once the sun has set;
* Preetham's sky at the zenith is the paper's zenith luminance and chromaticity (its Perez
  distribution is normalised there);
* a sun wound past the zenith (or below the nadir) is the sun Blender shows at the mirrored
  elevation, half a turn round;
* the atmospheres' tables are brightest at the sun's azimuth, and the disc far brighter than the sky."""
import math

import numpy as np
import pytest

from ovtigre.core.colorimetry import XYZ_TO_REC709
from ovtigre.core.kernel.shader.ops import SKY_MULTIPLE, SKY_NISHITA, SKY_PREETHAM, SKY_SINGLE
from ovtigre.core.kernel.shader.sky import sky_texture
from ovtigre.core.shader import sky, sky_atmosphere
from ovtigre.core.shader.sky_tables import tables


@pytest.mark.parametrize("mu", [1.0, 0.3, -0.6])
def test_a_thin_rayleigh_atmosphere_scatters_the_closed_form_into_the_zenith(mu):
    air, h0 = 1e-6, 200.0
    sun = np.array([math.sqrt(1.0 - mu * mu), 0.0, mu])
    origin = np.array([0.0, 0.0, sky_atmosphere._EARTH + h0])
    spectrum = sky_atmosphere._single_inscattering(np.array([[0.0, 0.0, 1.0]]), sun, origin,
                                                   np.array([air, 0.0, 0.0]))[0]
    t = tables()
    height = sky_atmosphere._RAYLEIGH_SCALE
    top = sky_atmosphere._ATMOSPHERE - sky_atmosphere._EARTH
    column = height * (math.exp(-h0 / height) - math.exp(-top / height))
    phase = 3.0 / (16.0 * math.pi) * (1.0 + mu * mu)
    expected = air * t["nishita_rayleigh"] * t["nishita_irradiance"] * phase * column
    if mu < 0.0:
        expected = 0.0 * expected             # a set sun: every point of the ray is in the Earth's shadow
    assert spectrum == pytest.approx(expected, rel=5e-3)


def test_preetham_at_the_zenith_is_the_papers_zenith_colour():
    theta_s, turbidity = math.radians(50), 3.0
    sun = (math.sin(theta_s), 0.0, math.cos(theta_s))
    block = sky.preetham(sun, turbidity)
    t = turbidity
    chi = (4.0 / 9.0 - t / 120.0) * (math.pi - 2.0 * theta_s)
    big_y = ((4.0453 * t - 4.9710) * math.tan(chi) - 0.2155 * t + 2.4192) * 0.06
    th = theta_s
    x = ((0.00166 * th ** 3 - 0.00375 * th ** 2 + 0.00209 * th) * t * t
         + (-0.02903 * th ** 3 + 0.06377 * th ** 2 - 0.03202 * th + 0.00394) * t
         + (0.11693 * th ** 3 - 0.21196 * th ** 2 + 0.06052 * th + 0.25886))
    y = ((0.00275 * th ** 3 - 0.00610 * th ** 2 + 0.00317 * th) * t * t
         + (-0.04214 * th ** 3 + 0.08970 * th ** 2 - 0.04153 * th + 0.00516) * t
         + (0.15346 * th ** 3 - 0.26756 * th ** 2 + 0.06670 * th + 0.26688))
    xyz = np.array([x / y * big_y, big_y, (1.0 - x - y) / y * big_y])
    rgb = sky_texture(SKY_PREETHAM, block, 0, (0.0, 0.0, 1.0), np.zeros((1, 5), np.int64),
                      np.zeros(1, np.uint8), np.zeros(1, np.float32), -1)
    assert np.array(rgb) == pytest.approx(np.maximum(np.array(XYZ_TO_REC709) @ xyz, 0.0), rel=1e-9)


@pytest.mark.parametrize("elevation,rotation,expected", [
    (30.0, 0.0, (30.0, 0.0)), (100.0, 20.0, (80.0, 200.0)), (-100.0, 20.0, (-80.0, 200.0)),
    (390.0, -30.0, (30.0, 330.0)), (180.0, 0.0, (0.0, 180.0))])
def test_a_sun_wound_past_the_zenith_is_where_blender_shows_it(elevation, rotation, expected):
    e, r = sky.sun_position(math.radians(elevation), math.radians(rotation))
    assert math.degrees(e) == pytest.approx(expected[0], abs=1e-9)
    assert math.degrees(2.0 * math.pi - r) % 360.0 == pytest.approx(expected[1], abs=1e-9)


@pytest.mark.parametrize("kind", [SKY_MULTIPLE, SKY_SINGLE, SKY_NISHITA])
def test_an_atmosphere_table_is_brightest_towards_the_sun(kind):
    """Blender 4's Nishita table holds the upper hemisphere only."""
    block, table = sky.atmosphere(kind, True, 0.0095, 1.0, math.radians(20), 0.0, 100.0, 1.0, 1.0, 1.0)
    upper = (table if kind == SKY_NISHITA else table[table.shape[0] // 2:]).sum(axis=-1)
    assert abs(np.argmax(upper.max(axis=0)) + 0.5 - table.shape[1] / 2) <= 1.0
    assert block[2] == pytest.approx(0.0095) and block[5:].min() > 100.0 * table.max()
