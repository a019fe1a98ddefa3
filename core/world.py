"""The world: the radiance arriving from directions no surface blocks.

A constant world is one colour (radiance, W/(m^2 sr)). A world with a shader program (an Environment
Texture, a sky, any node graph of core/shader) is evaluated along each ray that leaves the scene,
as Cycles evaluates its background shader, and is sampled for next-event estimation from a map of
its luminance (kernel/light/world.py), built here by evaluating the program at each map cell's
centre and corners. Cycles' World > Settings > Sampling decides the map: AUTOMATIC takes the
resolution of the largest environment image (1024 x 512 when there is none), MANUAL a given width
(height half of it), NONE no light sampling of the world at all (BSDF rays only find it, and no map
is built: the mean radiance comes from a coarse MEAN_MAP one).
"""
from dataclasses import dataclass

import numpy as np

from .kernel.ray_flags import RAY_VISIBILITY
from .vecmath import LUMINANCE

SAMPLING = ("NONE", "AUTOMATIC", "MANUAL")
DEFAULT_MAP = (1024, 512)
MEAN_MAP = (64, 32)                # a world not light-sampled: its mean radiance, for radiosity
MAX_AUTO_WIDTH = 4096              # AUTOMATIC's cap; MANUAL is taken as given
_FLOOR = 1e-3                      # of the mean luminance: every cell keeps some density


@dataclass
class WorldMap:
    radiance: np.ndarray           # (H, W, 3) at cell centres, rays that are not camera rays
    marginal: np.ndarray           # (H + 1,) CDF over rows (v)
    conditional: np.ndarray        # (H, W + 1) CDF over u in each row


def mean_radiance(radiance):
    """The mean over the sphere of a map's radiance (cells weighted by their solid angle)."""
    h = radiance.shape[0]
    sin = np.sin(np.pi * (np.arange(h) + 0.5) / h)
    return (radiance * sin[:, None, None]).sum(axis=(0, 1)) / (sin.sum() * radiance.shape[1])


def _luminance(radiance):
    return np.maximum(np.nan_to_num(radiance @ LUMINANCE, nan=0.0, posinf=0.0, neginf=0.0), 0.0)


def distribution(radiance, corners=None):
    """The sampling CDFs of a radiance map: each cell's luminance x sin(theta), the cell's the
    largest of its centre's and (given ``corners`` (H + 1, W + 1, 3)) its corners', so a cell that a
    small bright feature only partly covers is still sampled as bright; floored so no cell has zero
    density."""
    h, w = radiance.shape[:2]
    sin = np.sin(np.pi * (np.arange(h) + 0.5) / h)
    lum = _luminance(radiance)
    if corners is not None:
        c = _luminance(corners)
        lum = np.maximum.reduce([lum, c[:-1, :-1], c[1:, :-1], c[:-1, 1:], c[1:, 1:]])
    floor = _FLOOR * max(float((lum * sin[:, None]).sum() / (sin.sum() * w)), 1e-30)
    weight = (lum + floor) * sin[:, None]
    rows = weight.sum(axis=1)
    conditional = np.zeros((h, w + 1))
    conditional[:, 1:] = np.cumsum(weight, axis=1) / rows[:, None]
    conditional[:, -1] = 1.0
    marginal = np.zeros(h + 1)
    marginal[1:] = np.cumsum(rows) / rows.sum()
    marginal[-1] = 1.0
    return marginal, conditional


class World:
    """``color``: a constant world's radiance; ``program``: a ShaderProgram whose emission is the
    world's radiance along a direction (then ``color`` is ignored). ``sampling`` and
    ``map_resolution`` are Cycles' world sampling settings; ``environment_size`` the (width, height)
    of the largest environment image, for AUTOMATIC. ``visible_to``: the rays that see it, of
    RAY_VISIBILITY (Blender's World > Settings > Ray Visibility). ``light_group``: its index in the
    scene's light groups (-1: none)."""

    def __init__(self, color=(0.0, 0.0, 0.0), program=None, sampling="AUTOMATIC", map_resolution=1024,
                 environment_size=None, visible_to=RAY_VISIBILITY, light_group=-1):
        self.light_group = int(light_group)
        if sampling not in SAMPLING:
            raise ValueError(f"world sampling must be one of {SAMPLING}, not {sampling!r}")
        if not set(visible_to) <= set(RAY_VISIBILITY):
            raise ValueError(f"world ray visibility must be among {RAY_VISIBILITY}, not {visible_to!r}")
        self.visible_to = frozenset(visible_to)
        self.program = program if program is not None and program.emission_varying else None
        self._constant = np.asarray(color, np.float64).reshape(3)
        if program is not None and self.program is None:        # a graph that does not vary: its value
            from .shader.tables import evaluate
            self._constant = np.asarray(evaluate(program)[2], np.float64)
        self.sampling = sampling
        self.map_resolution = int(map_resolution)
        self.environment_size = environment_size
        self._map = self._mean = None
        self.problem = None
        if not np.all(np.isfinite(self._constant)) or np.any(self._constant < 0):
            self.problem = "world colour is not finite and non-negative; using black"
            self._constant = np.zeros(3)

    @property
    def resolution(self):
        """(width, height) of the sampling map."""
        if self.sampling == "MANUAL" and self.map_resolution >= 4:
            return self.map_resolution, max(self.map_resolution // 2, 2)
        if self.environment_size and min(self.environment_size) > 0:
            w, h = self.environment_size
            scale = min(1.0, MAX_AUTO_WIDTH / w)
            return max(int(w * scale), 4), max(int(h * scale), 2)
        return DEFAULT_MAP

    def _bake(self, resolution):
        """The program's radiance at the centres and the corners of a map's cells."""
        from .kernel.shader.svm import bake_world
        from .shader import tables
        w, h = resolution
        sh = tables.table([self.program], self.program.library)
        radiance, corners = np.zeros((h, w, 3)), np.zeros((h + 1, w + 1, 3))
        bake_world(tables.scratch(sh), sh, 0, radiance, corners)
        return radiance, corners

    def importance_map(self):
        """The WorldMap of a light-sampled world program (None for a constant world, or with
        sampling NONE), built once."""
        if self.program is None or self.sampling == "NONE":
            return None
        if self._map is None:
            radiance, corners = self._bake(self.resolution)
            self._map = WorldMap(radiance, *distribution(radiance, corners))
        return self._map

    @property
    def color(self):
        """The constant radiance, or a world program's mean: what solution methods that do not
        evaluate the program (and the light pick's estimate) take for the world."""
        if self.program is None:
            return self._constant
        if self._mean is None:
            m = self.importance_map()
            radiance = m.radiance if m is not None else self._bake(MEAN_MAP)[0]
            self._mean = np.maximum(np.nan_to_num(mean_radiance(radiance)), 0.0)
        return self._mean

    def sampled(self, constant=True):
        """Whether next-event estimation samples the world. ``constant`` False leaves out a world
        that does not vary, as Cycles does (its background light is enabled only for a shader that
        varies): BSDF sampling alone finds a uniform world at least as well, and a lamp is then not
        passed over for it (a studio's dim world had cost its key light's samples up to 7x the
        variance)."""
        if self.sampling == "NONE" or not float(np.max(self.color)) > 0.0:
            return False
        return constant or self.program is not None
