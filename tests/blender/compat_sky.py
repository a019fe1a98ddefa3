"""Run under Blender 4's bpy (4.2, Python 3.11): Blender 4's Nishita Sky Texture seen by the world
probe (testkit/probe.py), by Cycles and by Ovtigre, for each case of NISHITA_CASES and each view.

  python compat_sky.py OUT.npz
Writes <case>/<view>/<engine> images and the bpy version."""
import math
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import bpy  # noqa: E402
import checkout  # noqa: E402,F401  (the checkout as package 'ovtigre')
import numpy as np  # noqa: E402

import ovtigre  # noqa: E402

ovtigre.register()
from ovtigre.testkit.probe import render_probe, world_probe  # noqa: E402

# Blender 4's defaults, then every parameter moved, a sun being set, and one wound past the zenith.
NISHITA_CASES = {
    "default": {},
    "every-parameter": dict(sun_elevation=math.radians(35), sun_rotation=math.radians(130), sun_size=math.radians(3),
                            sun_intensity=0.6, altitude=2500.0, air_density=1.7, dust_density=4.0,
                            ozone_density=2.5),
    "setting-sun": dict(sun_elevation=math.radians(0.5), sun_rotation=math.radians(-40), sun_size=math.radians(4)),
    "past-zenith": dict(sun_elevation=math.radians(110), sun_rotation=math.radians(20), altitude=30000.0),
}
VIEWS = {"towards": (95, 0, 0), "away": (80, 0, 180), "up": (170, 0, 40), "down": (10, 0, 0)}


def sun_view(settings):
    """A camera on the sun disc, 8 degrees wide (Blender's sun at elevation e, rotation r lies along
    (cos e sin r, cos e cos r, sin e), wound as Cycles winds it)."""
    e, r = settings.get("sun_elevation", math.radians(15)), settings.get("sun_rotation", 0.0)
    x, y, z = math.cos(e) * math.sin(r), math.cos(e) * math.cos(r), math.sin(e)
    return (90.0 + math.degrees(math.atan2(z, math.hypot(x, y))), 0.0, -math.degrees(math.atan2(x, y)))


def main(out):
    images = {"version": np.array(bpy.app.version_string)}
    tmp = Path(tempfile.mkdtemp())
    for case, settings in NISHITA_CASES.items():
        def build(tree, direction, settings=settings):
            sky = tree.nodes.new("ShaderNodeTexSky")
            sky.sky_type = "NISHITA"
            for key, value in settings.items():
                setattr(sky, key, value)
            return sky.outputs["Color"]
        views = {name: (rotation, 12.0) for name, rotation in VIEWS.items()}
        views["sun"] = (sun_view(settings), 36.0 / 2.0 / math.tan(math.radians(4.0)))
        for view, (rotation, lens) in views.items():
            for engine in ("CYCLES", "OVTIGRE"):
                scene = world_probe(build, rotation, lens)
                images[f"{case}/{view}/{engine}"] = render_probe(scene, engine, tmp / f"{case}_{view}_{engine}.exr")
    np.savez(out, **images)
    sys.stdout.flush()
    os._exit(0)   # bpy 4.2 as a module can crash while the interpreter shuts down; the work is saved


if __name__ == "__main__":
    main(Path(sys.argv[1]))
