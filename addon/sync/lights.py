"""Blender lights -> core lights, in Blender's units as Cycles reads them (DESIGN.md 3)."""
import math

import numpy as np

from ...core import AreaLight, PointLight, SunLight
from ...core.kernel.ray_flags import RAY_VISIBILITY
from .lamp_nodes import lamp_emission


def _strength(light):
    """colour x energy x 2^exposure (5.x)."""
    scale = 2.0 ** getattr(light, "exposure", 0.0)
    return np.array(light.color[:3], np.float64) * light.energy * scale


def _options(obj, log, groups):
    """Cast Shadow, Multiple Importance, Ray Visibility (Object > Visibility, Camera included: off by
    Blender's default for lamps; Volume Scatter has no volumes to act on) and the light group, as
    Cycles reads them."""
    light = obj.data
    cycles = getattr(light, "cycles", None)
    return {"cast_shadow": bool(getattr(light, "use_shadow", True)),
            "use_mis": bool(getattr(cycles, "use_multiple_importance_sampling", True)),
            "visible_to": tuple(name for name in RAY_VISIBILITY
                                if getattr(obj, f"visible_{name}", name != "camera")),
            "light_group": groups.get(getattr(obj, "lightgroup", ""), -1)}


def sync_light(obj, matrix_world, log, groups=None, library=None):
    """``groups``: {light group name: index} of the view layer; ``library``: the scene's
    ShaderLibrary, which a lamp's varying node graph is compiled into."""
    light = obj.data
    m = np.array(matrix_world, np.float64)
    options = _options(obj, log, groups or {})
    factor, graph = lamp_emission(obj, m, log, library)
    power = _strength(light) * factor
    options.update(emission=graph)
    normalize = getattr(light, "normalize", True)
    kind = light.type
    if kind in ("POINT", "SPOT"):
        r = float(light.shadow_soft_size)
        if not normalize and r > 0:
            power = power * (4.0 * math.pi * r * r)
        spot = {}
        if kind == "SPOT":
            scale = np.linalg.norm(m[:3, :3], axis=0)
            if np.ptp(scale) > 1e-6 * scale.max():
                log.warn(obj.name, "a non-uniformly scaled spot cone is not supported; using a round cone")
            spot = dict(spot_direction=tuple(-m[:3, 2] / max(scale[2], 1e-300)),
                        spot_half_angle=0.5 * float(light.spot_size), spot_blend=float(light.spot_blend))
        return PointLight(tuple(m[:3, 3]), tuple(power), r, name=obj.name,
                          soft_falloff=bool(getattr(light, "use_soft_falloff", False)), matrix=m, **spot, **options)
    if kind == "SUN":
        direction = -m[:3, 2]
        return SunLight(tuple(direction), tuple(power), float(light.angle), name=obj.name, matrix=m, **options)
    if kind == "AREA":
        sx = float(light.size)
        sy = float(light.size_y) if light.shape in ("RECTANGLE", "ELLIPSE") else sx
        round_shape = light.shape in ("DISK", "ELLIPSE")
        if not normalize:                 # Strength per unit area: the lamp's area times its scale
            scale = np.linalg.norm(m[:3, 0]) * np.linalg.norm(m[:3, 1])
            power = power * sx * sy * scale * (math.pi / 4 if round_shape else 1.0)
        return AreaLight(m, sx, sy, tuple(power), name=obj.name, shape="ELLIPSE" if round_shape else "RECTANGLE",
                         spread=min(float(getattr(light, "spread", math.pi)), math.pi), **options)
    log.warn(obj.name, f"light type {light.type} is not supported; it is ignored")
    return None
