"""The camera's parameters, in Blender's conventions (the kernel that makes primary rays from them
is core/kernel/integrator/init_from_camera.py).

The camera looks down its local -Z with +Y up. ``fov`` is the full angle across
the fitted dimension (``sensor_fit``: AUTO fits the larger of width and
height). ``shift`` is in units of the fitted dimension, as Blender's shift_x/y.
"""
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Camera:
    matrix: np.ndarray = field(default_factory=lambda: np.eye(4))
    projection: str = "PERSP"         # PERSP | ORTHO
    fov: float = np.radians(39.6)     # Blender's default 50 mm lens on a 36 mm sensor
    ortho_scale: float = 6.0
    sensor_fit: str = "AUTO"          # AUTO | HORIZONTAL | VERTICAL
    shift: tuple = (0.0, 0.0)
    clip_start: float = 0.1
    clip_end: float = 100.0
    aperture_radius: float = 0.0      # thin lens; 0 = pinhole
    focus_distance: float = 10.0
    blades: int = 0                   # 0 = round aperture, >= 3 polygonal
    blade_rotation: float = 0.0

    def __post_init__(self):
        self.matrix = np.asarray(self.matrix, np.float64).reshape(4, 4)
        if self.projection not in ("PERSP", "ORTHO"):
            raise ValueError(f"unknown camera projection {self.projection!r}")

    @property
    def position(self):
        return self.matrix[:3, 3].copy()

    @property
    def forward(self):
        f = -self.matrix[:3, 2]
        return f / np.linalg.norm(f)

    def pixel_footprint(self, width, height):
        """(width, angle): a pixel's footprint at distance t is width + t angle (metres)."""
        fitted = max(width, height) if self.sensor_fit == "AUTO" else (width if self.sensor_fit == "HORIZONTAL"
                                                                        else height)
        if self.projection == "ORTHO":
            return self.ortho_scale / fitted, 0.0
        return 0.0, 2.0 * np.tan(0.5 * self.fov) / fitted

    def plane_scale(self, width, height):
        fit_horizontal = {"AUTO": width >= height, "HORIZONTAL": True, "VERTICAL": False}[self.sensor_fit]
        if fit_horizontal:
            return 1.0, height / width
        return width / height, 1.0
