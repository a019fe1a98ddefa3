"""The camera: film position -> primary ray, in Blender's conventions.

The camera looks down its local -Z with +Y up. ``fov`` is the full angle across
the fitted dimension (``sensor_fit``: AUTO fits the larger of width and
height). ``shift`` is in units of the fitted dimension, as Blender's shift_x/y.
"""
from dataclasses import dataclass, field

import numpy as np

from . import warp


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

    def plane_scale(self, width, height):
        fit_horizontal = {"AUTO": width >= height, "HORIZONTAL": True, "VERTICAL": False}[self.sensor_fit]
        if fit_horizontal:
            return 1.0, height / width
        return width / height, 1.0

    def generate_rays(self, film_xy, width, height, u_lens, origin_shift=None):
        """Rays through film positions (pixels, y up from the bottom row).

        Returns origins, unit directions, and (t_start, t_end) from the clip range.
        ``origin_shift`` is subtracted from world positions (camera-relative rendering).
        """
        ax, ay = self.plane_scale(width, height)
        sx = (2.0 * film_xy[:, 0] / width - 1.0) * ax + 2.0 * self.shift[0]
        sy = (2.0 * film_xy[:, 1] / height - 1.0) * ay + 2.0 * self.shift[1]
        n = len(film_xy)
        if self.projection == "ORTHO":
            half = 0.5 * self.ortho_scale
            o_cam = np.stack([sx * half, sy * half, np.zeros(n)], -1)
            d_cam = np.tile([0.0, 0.0, -1.0], (n, 1))
        else:
            t = np.tan(0.5 * self.fov)
            o_cam = np.zeros((n, 3))
            d_cam = np.stack([sx * t, sy * t, -np.ones(n)], -1)
            if self.aperture_radius > 0:
                lens = (warp.regular_polygon(u_lens, self.blades, self.blade_rotation) if self.blades >= 3
                        else warp.concentric_disk(u_lens)) * self.aperture_radius
                focus = d_cam * self.focus_distance
                o_cam = np.concatenate([lens, np.zeros((n, 1))], -1)
                d_cam = focus - o_cam
        d_cam /= np.linalg.norm(d_cam, axis=1, keepdims=True)
        rot = self.matrix[:3, :3]
        o = o_cam @ rot.T + (self.matrix[:3, 3] - (0.0 if origin_shift is None else origin_shift))
        d = d_cam @ rot.T
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        inv_cos = 1.0 / np.abs(d_cam[:, 2])     # clip planes are at fixed view depth
        return o, d, self.clip_start * inv_cos, self.clip_end * inv_cos
