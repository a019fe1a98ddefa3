"""The Sky Texture against Cycles value for value: the world is nothing but a Sky Texture on a
Background, seen by cameras looking towards the sun, away from it, up, down into the Earth's side
of the sphere and sideways (a wide lens each), and at the sun disc itself (a 2-degree view). One
sample per pixel with a 0.01-pixel filter reads the sky at (nearly) the same direction in both
engines, with no Monte Carlo noise.

Claims: for each model (multiple and single scattering, Preetham, Hosek-Wilkie), with Blender's
defaults and with every parameter moved (sun size, intensity, elevation past the zenith, rotation,
altitude, air, aerosol and ozone densities, turbidity, ground albedo), ours agrees with Cycles at
99% of the pixels of every view: within 0.02 of the sky's change to the next pixel (the two
engines' sample positions lie within 0.01 pixel) plus 0.3% of its value (both sides precompute the
atmospheres with their own float rounding: ours in float64, Cycles' in float32). A sun one degree
higher, or a turbidity one higher, breaks that agreement at most pixels (the claim can fail)."""
import math

import pytest

pytestmark = pytest.mark.blender

WIDE_VIEWS = {"towards": (95, 0, 0), "away": (80, 0, 180), "up": (170, 0, 40), "down": (10, 0, 0),
              "side": (95, 0, 70)}

CASES = {
    "multiple-default": dict(sky_type="MULTIPLE_SCATTERING"),
    "multiple-every-parameter": dict(sky_type="MULTIPLE_SCATTERING", sun_elevation=math.radians(40),
                                     sun_rotation=math.radians(130), sun_size=math.radians(2.0), sun_intensity=0.5,
                                     altitude=3000.0, air_density=1.6, aerosol_density=3.0, ozone_density=2.0),
    "multiple-past-zenith": dict(sky_type="MULTIPLE_SCATTERING", sun_elevation=math.radians(100),
                                 sun_rotation=math.radians(-30), altitude=40000.0),
    "single-low-sun": dict(sky_type="SINGLE_SCATTERING", sun_elevation=math.radians(5), sun_rotation=math.radians(-40),
                           altitude=2000.0, aerosol_density=0.5, ozone_density=3.0, sun_size=math.radians(1.5)),
    "single-set-sun": dict(sky_type="SINGLE_SCATTERING", sun_elevation=math.radians(-2), air_density=2.0),
    "preetham": dict(sky_type="PREETHAM", sun_direction=(0.3, 0.6, 0.4), turbidity=2.2),
    "preetham-hazy": dict(sky_type="PREETHAM", sun_direction=(-0.5, 0.2, 0.3), turbidity=6.5),
    "hosek": dict(sky_type="HOSEK_WILKIE", sun_direction=(0.3, 0.6, 0.4), turbidity=3.7, ground_albedo=0.3),
    "hosek-table-edge": dict(sky_type="HOSEK_WILKIE", sun_direction=(0.1, -0.8, 0.05), turbidity=10.0,
                             ground_albedo=1.0),
}


def _sun_view(settings):
    """A 2-degree camera on the sun disc: Blender's sun at elevation e, rotation r lies along
    (cos e sin r, cos e cos r, sin e)."""
    e, r = settings.get("sun_elevation", math.radians(15)), settings.get("sun_rotation", 0.0)
    x, y, z = math.cos(e) * math.sin(r), math.cos(e) * math.cos(r), math.sin(e)
    elevation = math.degrees(math.atan2(z, math.hypot(x, y)))
    azimuth = math.degrees(math.atan2(x, y))
    return (90.0 + elevation, 0.0, -azimuth)


def _render(bpy, settings, rotation, lens, engine, tmp_path):
    """The sky of ``settings`` (its Vector unlinked: the ray's direction) seen by a camera at the origin."""
    from ovtigre.testkit.probe import render_probe, world_probe

    def build(tree, direction):
        sky = tree.nodes.new("ShaderNodeTexSky")
        for key, value in settings.items():
            setattr(sky, key, value)
        return sky.outputs["Color"]
    return render_probe(world_probe(build, rotation, lens), engine, tmp_path / f"{engine}.exr")


def _agreement(ours, cycles):
    """The fraction of pixels within the bound of the module's claim."""
    from ovtigre.testkit.probe import agreement
    return agreement(ours, cycles, 3e-3)


def _views(settings):
    views = [(name, rotation, 12.0) for name, rotation in WIDE_VIEWS.items()]
    if settings["sky_type"] in ("MULTIPLE_SCATTERING", "SINGLE_SCATTERING"):
        views.append(("sun disc", _sun_view(settings), 36.0 / 2.0 / math.tan(math.radians(1.0))))
    return views


@pytest.mark.parametrize("case", list(CASES))
def test_sky_texture_is_cycles_sky(bpy_module, tmp_path, case):
    settings = CASES[case]
    for view, rotation, lens in _views(settings):
        ours = _render(bpy_module, settings, rotation, lens, "OVTIGRE", tmp_path)
        cycles = _render(bpy_module, settings, rotation, lens, "CYCLES", tmp_path)
        assert cycles.max() > 0.0 or view in ("down", "up"), f"{view}: Cycles renders this view black"
        within = _agreement(ours, cycles)
        assert within >= 0.99, f"{case}, {view}: {within:.3f} of the pixels agree"


@pytest.mark.parametrize("case,change", [("multiple-default", dict(sun_elevation=math.radians(16))),
                                         ("single-low-sun", dict(sun_elevation=math.radians(6))),
                                         ("preetham", dict(turbidity=3.2)),
                                         ("hosek", dict(turbidity=4.7))])
def test_a_slightly_different_sky_is_told_apart(bpy_module, tmp_path, case, change):
    settings = CASES[case]
    rotation = WIDE_VIEWS["towards"] if "sun_direction" in settings else _sun_view(settings)
    ours = _render(bpy_module, settings, rotation, 12.0, "OVTIGRE", tmp_path)
    moved = _render(bpy_module, {**settings, **change}, rotation, 12.0, "CYCLES", tmp_path)
    assert _agreement(ours, moved) < 0.5
