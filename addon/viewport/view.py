"""The 3D view's camera: a core Camera from the view's matrices, as the viewport's drawing uses them.

``view_matrix`` is world to view and ``window_matrix`` the OpenGL projection (region_data's). With
square pixels, a perspective projection gives the core camera's horizontal field of view
(tan(fov/2) = 1 / P00), its shift (the off-centre terms P02 and P12) and its clip planes; an
orthographic one its scale. Blender's orthographic views put the near plane behind the view point:
the camera is moved back to it.
"""
from dataclasses import dataclass

import numpy as np

from ...core import Camera


@dataclass(frozen=True)
class View:
    """What one viewport image depends on besides the scene: the view and the image's size."""
    view_matrix: tuple          # 4x4, row-major, world -> view
    window_matrix: tuple        # 4x4, row-major, the projection
    width: int
    height: int
    camera_view: bool = False   # looking through the scene camera (its depth of field applies)

    @staticmethod
    def of(view_matrix, window_matrix, width, height, camera_view=False):
        return View(_rows(view_matrix), _rows(window_matrix), int(width), int(height), bool(camera_view))


def _rows(matrix):
    """A 4x4 matrix as nested tuples: a View compares (and hashes) by value."""
    return tuple(tuple(float(x) for x in row) for row in np.asarray(matrix, np.float64))


def camera_from_view(view, lens=None):
    """The core Camera drawing ``view``; ``lens`` (a core Camera, e.g. the scene camera's in camera
    view) lends its depth of field."""
    p = np.array(view.window_matrix, np.float64)
    to_world = np.linalg.inv(np.array(view.view_matrix, np.float64))
    for axis in range(3):
        to_world[:3, axis] /= max(np.linalg.norm(to_world[:3, axis]), 1e-300)
    aspect = p[0, 0] / p[1, 1] if p[1, 1] != 0.0 else 1.0            # height / width
    kw = {}
    if p[3, 3] == 0.0:                                                # perspective
        near, far = p[2, 3] / (p[2, 2] - 1.0), p[2, 3] / (p[2, 2] + 1.0)
        kw = dict(projection="PERSP", fov=2.0 * np.arctan(1.0 / p[0, 0]),
                  shift=(0.5 * p[0, 2], 0.5 * p[1, 2] * aspect))
    else:
        near, far = (p[2, 3] + 1.0) / p[2, 2], (p[2, 3] - 1.0) / p[2, 2]
        if near < 0.0:
            to_world[:3, 3] += to_world[:3, 2] * -near                 # back to the near plane
            near, far = 0.0, far - near
        kw = dict(projection="ORTHO", ortho_scale=2.0 / p[0, 0], shift=(-0.5 * p[0, 3], -0.5 * p[1, 3] * aspect))
    if lens is not None and lens.aperture_radius > 0.0 and kw["projection"] == "PERSP":
        kw.update(aperture_radius=lens.aperture_radius, focus_distance=lens.focus_distance, blades=lens.blades,
                  blade_rotation=lens.blade_rotation)
    return Camera(matrix=to_world, sensor_fit="HORIZONTAL", clip_start=max(near, 0.0), clip_end=max(far, near),
                  **kw)


def view_of_region(region, region_data):
    """The View of a 3D view's region (inside view_update or view_draw)."""
    return View.of(region_data.view_matrix, region_data.window_matrix, region.width, region.height,
                   region_data.view_perspective == "CAMERA")
