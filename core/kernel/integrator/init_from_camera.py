"""The camera stage: a film position and a lens sample -> the primary ray, in Blender's conventions
(core/camera.py documents them). The pixel filter is importance-sampled: the sample lands whole in its
pixel at an offset drawn from the filter."""

from ..jit import njit
from ..math import normalize3, round_f32, scale3
from ..sample.dimensions import DIM_FILTER, DIM_LENS
from ..sample.filter import filter_offset
from ..sample.sampler import sample_2d_pixel
from ..sample.warp import concentric_disk, regular_polygon
from .params import (
    CAM_APERTURE,
    CAM_BLADE_ROTATION,
    CAM_BLADES,
    CAM_CLIP,
    CAM_FOCUS,
    CAM_ORTHO,
    CAM_ORTHO_HALF,
    CAM_PLANE,
    CAM_POS,
    CAM_ROT,
    CAM_SHIFT,
    CAM_TAN_HALF_FOV,
    I_HEIGHT,
    I_SAMPLER,
    I_WIDTH,
)
from .path_state import (
    DIFFUSE_DEPTH,
    GLOSSY_DEPTH,
    PREV_DELTA,
    PREV_NORMAL,
    PREV_PDF,
    RAY_DIRECTION,
    RAY_FLAGS,
    RAY_ORIGIN,
    RAY_TMAX,
    RAY_TMIN,
    RAYS,
    SHADOW_RAYS,
    THROUGHPUT,
    THROUGHPUT_EMISSION,
    TRANSMISSION_DEPTH,
    TRANSPARENT_BACKGROUND,
    TRANSPARENT_DEPTH,
    set3,
)


@njit(inline="always")
def _rotate(cam, v):
    r = CAM_ROT
    return (cam[r] * v[0] + cam[r + 1] * v[1] + cam[r + 2] * v[2],
            cam[r + 3] * v[0] + cam[r + 4] * v[1] + cam[r + 5] * v[2],
            cam[r + 6] * v[0] + cam[r + 7] * v[1] + cam[r + 8] * v[2])


@njit
def camera_ray(cam, width, height, x, y, u_lens0, u_lens1):
    """(origin, unit direction, t_start, t_end) of the ray through film position (x, y) in pixels,
    y up from the bottom row; positions relative to the origin shift."""
    sx = (2.0 * x / width - 1.0) * cam[CAM_PLANE] + 2.0 * cam[CAM_SHIFT]
    sy = (2.0 * y / height - 1.0) * cam[CAM_PLANE + 1] + 2.0 * cam[CAM_SHIFT + 1]
    if cam[CAM_ORTHO] != 0.0:
        half = cam[CAM_ORTHO_HALF]
        o_cam = (sx * half, sy * half, 0.0)
        d_cam = (0.0, 0.0, -1.0)
    else:
        t = cam[CAM_TAN_HALF_FOV]
        o_cam = (0.0, 0.0, 0.0)
        d_cam = (sx * t, sy * t, -1.0)
        radius = cam[CAM_APERTURE]
        if radius > 0.0:
            blades = int(cam[CAM_BLADES])
            if blades >= 3:
                lx, ly = regular_polygon(u_lens0, u_lens1, blades, cam[CAM_BLADE_ROTATION])
            else:
                lx, ly = concentric_disk(u_lens0, u_lens1)
            focus = scale3(d_cam, cam[CAM_FOCUS])
            o_cam = (lx * radius, ly * radius, 0.0)
            d_cam = (focus[0] - o_cam[0], focus[1] - o_cam[1], focus[2])
    d_cam = normalize3(d_cam)
    o = _rotate(cam, o_cam)
    o = (o[0] + cam[CAM_POS], o[1] + cam[CAM_POS + 1], o[2] + cam[CAM_POS + 2])
    d = normalize3(_rotate(cam, d_cam))
    inv_cos = 1.0 / abs(d_cam[2])          # clip planes lie at fixed view depths
    return o, d, cam[CAM_CLIP] * inv_cos, cam[CAM_CLIP + 1] * inv_cos


@njit(inline="always")
def init_from_camera(s, cam, pixel_filter, iopt, pixel, sample, px, py):
    """Start the path of sample ``sample`` in pixel (px, py) (its sampler row ``pixel``) in state row s."""
    kind = iopt[I_SAMPLER]
    f0, f1 = sample_2d_pixel(kind, pixel, sample, DIM_FILTER)
    x = px + 0.5 + filter_offset(f0, pixel_filter)
    y = py + 0.5 + filter_offset(f1, pixel_filter)
    u0, u1 = (sample_2d_pixel(kind, pixel, sample, DIM_LENS) if cam[CAM_APERTURE] > 0.0 else (0.5, 0.5))
    o, d, t0, t1 = camera_ray(cam, iopt[I_WIDTH], iopt[I_HEIGHT], x, y, u0, u1)
    set3(s, RAY_ORIGIN, round_f32((o[0] + d[0] * t0, o[1] + d[1] * t0, o[2] + d[2] * t0)))   # float32, as the scene
    set3(s, RAY_DIRECTION, d)
    s[RAY_TMAX] = t1 - t0
    set3(s, THROUGHPUT, (1.0, 1.0, 1.0))
    set3(s, THROUGHPUT_EMISSION, (1.0, 1.0, 1.0))
    s[PREV_PDF] = 0.0
    s[PREV_DELTA] = 1.0
    s[RAYS] = 0.0
    s[SHADOW_RAYS] = 0.0
    s[RAY_FLAGS] = s[DIFFUSE_DEPTH] = s[GLOSSY_DEPTH] = s[TRANSMISSION_DEPTH] = 0.0
    s[TRANSPARENT_BACKGROUND] = 1.0          # (Film > Transparent decides whether the world then hides)
    s[TRANSPARENT_DEPTH] = 0.0
    s[RAY_TMIN] = 0.0
    set3(s, PREV_NORMAL, (0.0, 0.0, 0.0))

