"""The seed's solution methods as settings of one estimator.

Each method truncates or estimates the Neumann series L = sum_i T^i Le in its
own way, and all of them run the same megakernel (path.py launches it), which asks
the method four things:

* ``max_bounces``: the last vertex that shades (Cycles' convention: NEE at
  vertices 0..N, emission collected up to vertex N+1);
* ``recursive``: the lobes a path may continue through; the others get
  direct light only (next-event estimation plus its MIS partner, the BSDF ray
  that finds an emitter and stops there);
* ``hard_lamps``: whether lamps are shrunk to their centres (hard shadows);
* ``terminal``: a radiance cache added at the last vertex (radiosity).

  PATH         the full random walk (Kajiya 1986)
  DIRECT       local illumination: PATH with max_bounces = 0
  WHITTED      hard-shadowed lamps, recursion through delta lobes only (1980)
  DISTRIBUTED  soft shadows, recursion through glossy and delta lobes, lens (Cook 1984)
  RADIOSITY    diffuse patches (Goral 1984), shown through one gathering bounce
"""
from dataclasses import dataclass, replace

from ..scene import AreaLight, PointLight, SunLight

RECURSE_ALL, RECURSE_DELTA = "all", "delta"
GLOSSY_LOBES = frozenset({"conductor", "specular", "glass", "coat"})
# An area lamp shrunk to its centre keeps its power and its cosine emission: the limit of a point.
LAMP_POINT_SCALE = 1e-6


@dataclass(frozen=True)
class Method:
    name: str
    max_bounces: int
    recursive: object = RECURSE_ALL       # RECURSE_ALL, RECURSE_DELTA or a set of lobe names
    hard_lamps: bool = False
    diffuse_only: bool = False            # every material shades as a Lambertian of its albedo
    terminal: object = None               # radiosity.PatchLookup: reflected radiance at the last vertex


def method_for(settings, radiosity=None):
    """The Method of ``settings.method``; ``radiosity`` is the solved patch cache for RADIOSITY."""
    name = settings.method
    if name == "PATH":
        return Method(name, settings.max_bounces)
    if name == "DIRECT":
        return Method(name, 0)
    if name == "WHITTED":
        return Method(name, settings.max_bounces, RECURSE_DELTA, hard_lamps=True)
    if name == "DISTRIBUTED":
        return Method(name, settings.max_bounces, GLOSSY_LOBES)
    if name == "RADIOSITY":
        if radiosity is None:
            raise ValueError("RADIOSITY needs a solved patch cache")
        # GATHER shades the camera hit and reads the patches one bounce later; PATCHES and SMOOTH read
        # them at the camera hit, flat or interpolated.
        display = settings.radiosity_display
        depth = 0 if display == "GATHER" else -1
        return Method(name, depth, diffuse_only=True, terminal=radiosity.lookup(display, settings.bounce_passes))
    raise ValueError(f"unknown method {name!r}")


def hard_lamps(lights):
    """Lamps shrunk to their centres, power kept: points, parallel suns, point-sized area lamps."""
    out = []
    for light in lights:
        if isinstance(light, PointLight):
            out.append(replace(light, radius=0.0, soft_falloff=False))
        elif isinstance(light, SunLight):
            out.append(replace(light, angle=0.0))
        elif isinstance(light, AreaLight):
            out.append(replace(light, size_x=light.size_x * LAMP_POINT_SCALE,
                               size_y=light.size_y * LAMP_POINT_SCALE))
        else:
            out.append(light)
    return out
