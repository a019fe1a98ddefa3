"""The shading point's context for a shader program (ops.CTX_*): position, normals, the direction
to the viewer, the per-corner attributes interpolated at the hit, and the bump taps' offsets.

Geometry.tangents holds the UV map's tangent and sign, then (where a program reads them) the radial
tangents' per-corner vectors (ops.CTX_RADIAL): both are linear in what Cycles interpolates.

The taps sit a pixel footprint away along the triangle's two edges, (spread_base + t spread_angle)
with t the ray's length, as Cycles' ray differentials put them; every coordinate that moves with P
(UV, generated, object) moves by the same barycentric step."""
import math

import numpy as np

from .. import ray_flags as rk
from ..jit import njit
from ..math import scale3, sub3
from .ops import (
    CTX_ATTRIBUTES,
    CTX_BACKFACING,
    CTX_DGEN_DX,
    CTX_DGEN_DY,
    CTX_DIFFUSE_DEPTH,
    CTX_DOBJ_DX,
    CTX_DOBJ_DY,
    CTX_DPDX,
    CTX_DPDY,
    CTX_DUV_DX,
    CTX_DUV_DY,
    CTX_GENERATED,
    CTX_GLOSSY_DEPTH,
    CTX_I,
    CTX_IS_CAMERA,
    CTX_IS_DIFFUSE,
    CTX_IS_GLOSSY,
    CTX_IS_REFLECTION,
    CTX_IS_SHADOW,
    CTX_IS_SINGULAR,
    CTX_IS_TRANSMISSION,
    CTX_N,
    CTX_NG,
    CTX_OBJECT,
    CTX_P,
    CTX_RADIAL,
    CTX_RAY_DEPTH,
    CTX_RAY_LENGTH,
    CTX_TANGENT,
    CTX_TANGENT_SIGN,
    CTX_TRANSMISSION_DEPTH,
    CTX_TRANSPARENT_DEPTH,
    CTX_UV,
)

FLT_MAX = 3.4028234663852886e38     # Cycles' ray length for the world


@njit(inline="always")
def _put(ctx, slot, v):
    ctx[slot], ctx[slot + 1], ctx[slot + 2] = v[0], v[1], v[2]


@njit
def _attribute(ctx, table, prim, u, v, width, slot, dx_slot, dy_slot, du, dv, first=0):
    """Interpolate columns first .. first + width - 1 of a per-corner attribute (F, 3, >= first + width)
    at (u, v), and their steps for the taps."""
    w = 1.0 - u - v
    for k in range(width):
        c = first + k
        a0, a1, a2 = np.float64(table[prim, 0, c]), np.float64(table[prim, 1, c]), np.float64(table[prim, 2, c])
        ctx[slot + k] = w * a0 + u * a1 + v * a2
        if dx_slot >= 0:
            ctx[dx_slot + k] = (a1 - a0) * du
            ctx[dy_slot + k] = (a2 - a0) * dv


@njit
def _light_path(ctx, ray, length):
    """Light Path's outputs for ``ray`` (kernel/ray_flags.py) of that length."""
    flags = int(ray[rk.FLAGS])
    ctx[CTX_IS_CAMERA] = ray[rk.IS_CAMERA]
    ctx[CTX_RAY_LENGTH] = length
    ctx[CTX_RAY_DEPTH] = ray[rk.DEPTH]
    ctx[CTX_IS_DIFFUSE] = 1.0 if flags & rk.DIFFUSE else 0.0
    ctx[CTX_IS_GLOSSY] = 1.0 if flags & rk.GLOSSY else 0.0
    ctx[CTX_IS_SINGULAR] = 1.0 if flags & rk.SINGULAR else 0.0
    ctx[CTX_IS_REFLECTION] = 1.0 if flags & rk.REFLECT else 0.0
    ctx[CTX_IS_TRANSMISSION] = 1.0 if flags & rk.TRANSMIT else 0.0
    ctx[CTX_DIFFUSE_DEPTH] = ray[rk.DIFFUSE_DEPTH]
    ctx[CTX_GLOSSY_DEPTH] = ray[rk.GLOSSY_DEPTH]
    ctx[CTX_TRANSMISSION_DEPTH] = ray[rk.TRANSMISSION_DEPTH]
    ctx[CTX_IS_SHADOW] = 1.0 if flags & rk.SHADOW else 0.0
    ctx[CTX_TRANSPARENT_DEPTH] = ray[rk.TRANSPARENT_DEPTH]


@njit(inline="always")
def fill_context(ctx, geo, prim, u, v, p, ng, ns, d, back, t, spread_base, spread_angle, space, ray):
    """``space``: Shaders.space, whose first three entries are the origin shift p is relative to."""
    _light_path(ctx, ray, t)
    _put(ctx, CTX_P, (p[0] + space[0], p[1] + space[1], p[2] + space[2]))
    _put(ctx, CTX_N, ns)
    _put(ctx, CTX_NG, ng)
    _put(ctx, CTX_I, scale3(d, -1.0))
    ctx[CTX_BACKFACING] = 1.0 if back else 0.0
    c = geo.corners
    c0 = (np.float64(c[prim, 0, 0]), np.float64(c[prim, 0, 1]), np.float64(c[prim, 0, 2]))
    e1 = sub3((np.float64(c[prim, 1, 0]), np.float64(c[prim, 1, 1]), np.float64(c[prim, 1, 2])), c0)
    e2 = sub3((np.float64(c[prim, 2, 0]), np.float64(c[prim, 2, 1]), np.float64(c[prim, 2, 2])), c0)
    step = spread_base + t * spread_angle
    l1, l2 = math.sqrt(e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2), math.sqrt(e2[0] ** 2 + e2[1] ** 2 + e2[2] ** 2)
    du, dv = step / l1 if l1 > 0.0 else 0.0, step / l2 if l2 > 0.0 else 0.0
    _put(ctx, CTX_DPDX, scale3(e1, du))
    _put(ctx, CTX_DPDY, scale3(e2, dv))
    if geo.uvs.shape[0] > 0:
        _attribute(ctx, geo.uvs, prim, u, v, 2, CTX_UV, CTX_DUV_DX, CTX_DUV_DY, du, dv)
    if geo.generated.shape[0] > 0:
        _attribute(ctx, geo.generated, prim, u, v, 3, CTX_GENERATED, CTX_DGEN_DX, CTX_DGEN_DY, du, dv)
    table = geo.object_attributes
    if table.shape[0] > 0:
        _attribute(ctx, table, prim, u, v, 3, CTX_OBJECT, CTX_DOBJ_DX, CTX_DOBJ_DY, du, dv)
        if table.shape[2] > 3:
            _attribute(ctx, table, prim, u, v, table.shape[2] - 3, CTX_ATTRIBUTES, -1, -1, 0.0, 0.0, 3)
    if geo.tangents.shape[0] > 0:
        _attribute(ctx, geo.tangents, prim, u, v, 3, CTX_TANGENT, -1, -1, 0.0, 0.0)
        w = 1.0 - u - v
        ctx[CTX_TANGENT_SIGN] = (w * geo.tangents[prim, 0, 3] + u * geo.tangents[prim, 1, 3]
                                 + v * geo.tangents[prim, 2, 3])
        if geo.tangents.shape[2] > 4:
            _attribute(ctx, geo.tangents, prim, u, v, 9, CTX_RADIAL, -1, -1, 0.0, 0.0, 4)


@njit
def background_context(ctx, d, ray):
    """The world's context for a ray leaving along d, as Cycles sets it for background shaders:
    position, generated and object coordinates are the direction, the normals and the incoming
    vector its opposite; no UV, no tangent, nothing moves for bump taps."""
    for k in range(ctx.shape[0]):
        ctx[k] = 0.0
    _light_path(ctx, ray, FLT_MAX)
    back = scale3(d, -1.0)
    for slot in (CTX_P, CTX_GENERATED, CTX_OBJECT):
        _put(ctx, slot, d)
    for slot in (CTX_N, CTX_NG, CTX_I):
        _put(ctx, slot, back)


@njit
def lamp_context(ctx, p, n, uv, d, t, ray):
    """A lamp's context at its point p (in world space; for a sun its direction -d, as Cycles
    places it), normal n and UV (light/surface.py), reached along d at distance t, as Cycles sets it
    for a lamp's shader: the Light Path node's ray kinds all read 0 (Cycles evaluates lamps as
    emission, for every ray alike), its ray length is t; generated and object coordinates are the
    program's own (the lamp's transform at sync, applied to the position); no tangent."""
    for k in range(ctx.shape[0]):
        ctx[k] = 0.0
    ctx[CTX_RAY_LENGTH] = t
    ctx[CTX_RAY_DEPTH] = ray[rk.DEPTH]
    ctx[CTX_DIFFUSE_DEPTH] = ray[rk.DIFFUSE_DEPTH]
    ctx[CTX_GLOSSY_DEPTH] = ray[rk.GLOSSY_DEPTH]
    ctx[CTX_TRANSMISSION_DEPTH] = ray[rk.TRANSMISSION_DEPTH]
    ctx[CTX_TRANSPARENT_DEPTH] = ray[rk.TRANSPARENT_DEPTH]
    _put(ctx, CTX_P, p)
    for slot in (CTX_N, CTX_NG):
        _put(ctx, slot, n)
    _put(ctx, CTX_I, scale3(d, -1.0))
    ctx[CTX_UV], ctx[CTX_UV + 1] = uv[0], uv[1]
