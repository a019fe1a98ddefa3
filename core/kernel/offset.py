"""Float-robust ray origins from kernels: the integer-ULP step off a surface (Waechter & Binder 2019)
that core/accel.offset_origin applies to batches, and the shadow segment to a light sample.

Points and normals are float32, as the scene is; the step is 256 ULPs along the normal, or a fixed
1/65536 within 1/32 of the origin, where ULPs are too fine to clear the surface.
"""
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from .jit import njit
from .math import dot3, round_f32, scale3, sub3

_INT_SCALE = 256.0
_FLOAT_SCALE = np.float32(1.0 / 65536.0)
_ORIGIN = 1.0 / 32.0
_PAST_ULPS = 8
INF = float("inf")


@intrinsic
def _f32_bits(typingctx, x):
    def codegen(context, builder, sig, args):
        return builder.bitcast(args[0], ir.IntType(32))
    return types.int32(types.float32), codegen


@intrinsic
def _bits_f32(typingctx, x):
    def codegen(context, builder, sig, args):
        return builder.bitcast(args[0], ir.FloatType())
    return types.float32(types.int32), codegen


@njit(inline="always")
def _offset1(p, n):
    p32, n32 = np.float32(p), np.float32(n)
    if abs(p32) < _ORIGIN:
        return np.float32(p32 + _FLOAT_SCALE * n32)
    step = np.int32(np.float32(_INT_SCALE) * n32)
    bits = _f32_bits(p32)
    return _bits_f32(np.int32(bits - step) if p32 < 0 else np.int32(bits + step))


@njit(inline="always")
def offset_origin(p, ng):
    """p moved off its surface along the unit normal ng: float32 values, as float64s."""
    return round_f32((_offset1(p[0], ng[0]), _offset1(p[1], ng[1]), _offset1(p[2], ng[2])))


@njit(inline="always")
def spawn(p, p_lifted, ng, above):
    """The origin of a ray leaving the surface at p on the side of ng (``above``) or against it;
    rays above start from the lifted point."""
    if above:
        return offset_origin(p_lifted, ng)
    return offset_origin(p, scale3(ng, -1.0))


@njit(inline="always")
def past(t):
    """The ray distance a few float32 ULPs beyond t > 0: where a ray that passed through a surface at t
    resumes, from its own origin (Cycles' intersection_t_offset, with a margin for Embree's
    scaled compare)."""
    return np.float64(_bits_f32(np.int32(_f32_bits(np.float32(t)) + _PAST_ULPS)))


@njit(inline="always")
def shadow_segment(origin, wi, dist, q, nq):
    """(direction, length) of the shadow ray from ``origin`` to the light sample at q (normal nq, zero
    where the light has no surface), its far end pulled off the light towards the origin; distant
    samples (dist inf) keep wi and an unbounded length; 0 where the origin is already past the end."""
    if not dist < INF:
        return wi, INF
    side = -1.0 if dot3(nq, sub3(origin, q)) < 0.0 else 1.0
    v = sub3(offset_origin(q, scale3(nq, side)), origin)
    length = np.sqrt(dot3(v, v))
    if not dot3(v, wi) > 0.0:
        return wi, 0.0
    return scale3(v, 1.0 / max(length, 1e-300)), length
