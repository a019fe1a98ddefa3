"""The Math, Vector Math and colour nodes with Cycles' definitions: the safe variants where an
operation is undefined (division by 0 gives 0, a negative base to a fractional power gives 0) and
Blender's blend modes. Scalar kernels on floats and 3-tuples."""
import math

from ..jit import njit
from ..math import cross3, dot3, length3, normalize3, scale3, sub3
from .ops import (  # noqa: F401 (generated in ops)
    BLEND_ADD,
    BLEND_BURN,
    BLEND_COLOR,
    BLEND_DARKEN,
    BLEND_DIFFERENCE,
    BLEND_DIVIDE,
    BLEND_DODGE,
    BLEND_EXCLUSION,
    BLEND_HUE,
    BLEND_LIGHTEN,
    BLEND_LINEAR_LIGHT,
    BLEND_MIX,
    BLEND_MULTIPLY,
    BLEND_OVERLAY,
    BLEND_SATURATION,
    BLEND_SCREEN,
    BLEND_SOFT_LIGHT,
    BLEND_SUBTRACT,
    BLEND_VALUE,
    MATH_ABSOLUTE,
    MATH_ADD,
    MATH_ARCCOSINE,
    MATH_ARCSINE,
    MATH_ARCTAN2,
    MATH_ARCTANGENT,
    MATH_CEIL,
    MATH_COMPARE,
    MATH_COSH,
    MATH_COSINE,
    MATH_DEGREES,
    MATH_DIVIDE,
    MATH_EXPONENT,
    MATH_FLOOR,
    MATH_FLOORED_MODULO,
    MATH_FRACT,
    MATH_GREATER_THAN,
    MATH_INVERSE_SQRT,
    MATH_LESS_THAN,
    MATH_LOGARITHM,
    MATH_MAXIMUM,
    MATH_MINIMUM,
    MATH_MODULO,
    MATH_MULTIPLY,
    MATH_MULTIPLY_ADD,
    MATH_PINGPONG,
    MATH_POWER,
    MATH_RADIANS,
    MATH_ROUND,
    MATH_SIGN,
    MATH_SINE,
    MATH_SINH,
    MATH_SMOOTH_MAX,
    MATH_SMOOTH_MIN,
    MATH_SNAP,
    MATH_SQRT,
    MATH_SUBTRACT,
    MATH_TANGENT,
    MATH_TANH,
    MATH_TRUNC,
    MATH_WRAP,
    VMATH_ABSOLUTE,
    VMATH_ADD,
    VMATH_CEIL,
    VMATH_COSINE,
    VMATH_CROSS_PRODUCT,
    VMATH_DISTANCE,
    VMATH_DIVIDE,
    VMATH_DOT_PRODUCT,
    VMATH_FACEFORWARD,
    VMATH_FLOOR,
    VMATH_FRACTION,
    VMATH_LENGTH,
    VMATH_MAXIMUM,
    VMATH_MINIMUM,
    VMATH_MODULO,
    VMATH_MULTIPLY,
    VMATH_MULTIPLY_ADD,
    VMATH_NORMALIZE,
    VMATH_POWER,
    VMATH_PROJECT,
    VMATH_REFLECT,
    VMATH_REFRACT,
    VMATH_SCALE,
    VMATH_SIGN,
    VMATH_SINE,
    VMATH_SNAP,
    VMATH_SUBTRACT,
    VMATH_TANGENT,
    VMATH_WRAP,
)


@njit(inline="always")
def _safe_div(a, b):
    return a / b if b != 0.0 else 0.0


@njit(inline="always")
def _fmod(a, b):
    """C's fmod: the remainder with a's sign (numba has no math.fmod)."""
    return a - b * math.trunc(a / b)


@njit(inline="always")
def _safe_mod(a, b):
    return _fmod(a, b) if b != 0.0 else 0.0


@njit(inline="always")
def _floored_mod(a, b):
    return a - math.floor(a / b) * b if b != 0.0 else 0.0


@njit(inline="always")
def _wrap(v, hi, lo):
    r = hi - lo
    return v - r * math.floor((v - lo) / r) if r != 0.0 else lo


@njit(inline="always")
def _snap(a, b):
    return math.floor(_safe_div(a, b)) * b


@njit(inline="always")
def _pingpong(a, b):
    if b == 0.0:
        return 0.0
    x = (a - b) / (b * 2.0)
    return abs((x - math.floor(x)) * b * 2.0 - b)


@njit(inline="always")
def _smin(a, b, c):
    if c != 0.0:
        h = max(c - abs(a - b), 0.0) / c
        return min(a, b) - h * h * h * c / 6.0
    return min(a, b)


@njit(inline="always")
def _safe_pow(a, b):
    if a < 0.0 and b != math.floor(b):
        return 0.0
    if a == 0.0 and b < 0.0:
        return 0.0
    return math.pow(a, b)


@njit(inline="always")
def _sign(a):
    return 1.0 if a > 0.0 else (-1.0 if a < 0.0 else 0.0)


@njit
def math_op(op, a, b, c):
    if op == MATH_ADD:
        return a + b
    if op == MATH_SUBTRACT:
        return a - b
    if op == MATH_MULTIPLY:
        return a * b
    if op == MATH_DIVIDE:
        return _safe_div(a, b)
    if op == MATH_MULTIPLY_ADD:
        return a * b + c
    if op == MATH_POWER:
        return _safe_pow(a, b)
    if op == MATH_LOGARITHM:
        return math.log(a) / math.log(b) if a > 0.0 and b > 0.0 and b != 1.0 else 0.0
    if op == MATH_SQRT:
        return math.sqrt(a) if a > 0.0 else 0.0
    if op == MATH_INVERSE_SQRT:
        return 1.0 / math.sqrt(a) if a > 0.0 else 0.0
    if op == MATH_ABSOLUTE:
        return abs(a)
    if op == MATH_EXPONENT:
        return math.exp(min(a, 700.0))
    if op == MATH_MINIMUM:
        return min(a, b)
    if op == MATH_MAXIMUM:
        return max(a, b)
    if op == MATH_LESS_THAN:
        return 1.0 if a < b else 0.0
    if op == MATH_GREATER_THAN:
        return 1.0 if a > b else 0.0
    if op == MATH_SIGN:
        return _sign(a)
    if op == MATH_COMPARE:
        return 1.0 if abs(a - b) <= max(c, 1e-5) else 0.0
    if op == MATH_SMOOTH_MIN:
        return _smin(a, b, c)
    if op == MATH_SMOOTH_MAX:
        return -_smin(-a, -b, c)
    if op == MATH_ROUND:
        return math.floor(a + 0.5)
    if op == MATH_FLOOR:
        return math.floor(a)
    if op == MATH_CEIL:
        return math.ceil(a)
    if op == MATH_TRUNC:
        return float(math.trunc(a))
    if op == MATH_FRACT:
        return a - math.floor(a)
    if op == MATH_MODULO:
        return _safe_mod(a, b)
    if op == MATH_FLOORED_MODULO:
        return _floored_mod(a, b)
    if op == MATH_WRAP:
        return _wrap(a, b, c)
    if op == MATH_SNAP:
        return _snap(a, b)
    if op == MATH_PINGPONG:
        return _pingpong(a, b)
    if op == MATH_SINE:
        return math.sin(a)
    if op == MATH_COSINE:
        return math.cos(a)
    if op == MATH_TANGENT:
        return math.tan(a)
    if op == MATH_ARCSINE:
        return math.asin(min(max(a, -1.0), 1.0))
    if op == MATH_ARCCOSINE:
        return math.acos(min(max(a, -1.0), 1.0))
    if op == MATH_ARCTANGENT:
        return math.atan(a)
    if op == MATH_ARCTAN2:
        return math.atan2(a, b)
    if op == MATH_SINH:
        return math.sinh(max(min(a, 700.0), -700.0))
    if op == MATH_COSH:
        return math.cosh(max(min(a, 700.0), -700.0))
    if op == MATH_TANH:
        return math.tanh(a)
    if op == MATH_RADIANS:
        return a * (math.pi / 180.0)
    if op == MATH_DEGREES:
        return a * (180.0 / math.pi)
    return 0.0


@njit(inline="always")
def _each(op, a, b):
    return (math_op(op, a[0], b[0], 0.0), math_op(op, a[1], b[1], 0.0), math_op(op, a[2], b[2], 0.0))


@njit
def vector_math(op, a, b, c, s):
    """(vector, value) of the Vector Math node; ``s`` is the Scale input (SCALE) and REFRACT's IOR."""
    zero = (0.0, 0.0, 0.0)
    if op == VMATH_ADD:
        return (a[0] + b[0], a[1] + b[1], a[2] + b[2]), 0.0
    if op == VMATH_SUBTRACT:
        return sub3(a, b), 0.0
    if op == VMATH_MULTIPLY:
        return (a[0] * b[0], a[1] * b[1], a[2] * b[2]), 0.0
    if op == VMATH_DIVIDE:
        return _each(MATH_DIVIDE, a, b), 0.0
    if op == VMATH_MULTIPLY_ADD:
        return (a[0] * b[0] + c[0], a[1] * b[1] + c[1], a[2] * b[2] + c[2]), 0.0
    if op == VMATH_CROSS_PRODUCT:
        return cross3(a, b), 0.0
    if op == VMATH_PROJECT:
        bb = dot3(b, b)
        return (scale3(b, dot3(a, b) / bb) if bb != 0.0 else zero), 0.0
    if op == VMATH_REFLECT:
        n = normalize3(b)
        return sub3(a, scale3(n, 2.0 * dot3(n, a))), 0.0
    if op == VMATH_REFRACT:
        n, i = normalize3(b), a
        d = dot3(n, i)
        k = 1.0 - s * s * (1.0 - d * d)
        if k < 0.0:
            return zero, 0.0
        return sub3(scale3(i, s), scale3(n, s * d + math.sqrt(k))), 0.0
    if op == VMATH_FACEFORWARD:
        return (a if dot3(c, b) < 0.0 else scale3(a, -1.0)), 0.0
    if op == VMATH_DOT_PRODUCT:
        return zero, dot3(a, b)
    if op == VMATH_DISTANCE:
        return zero, length3(sub3(a, b))
    if op == VMATH_LENGTH:
        return zero, length3(a)
    if op == VMATH_SCALE:
        return scale3(a, s), 0.0
    if op == VMATH_NORMALIZE:
        return normalize3(a), 0.0
    if op == VMATH_ABSOLUTE:
        return (abs(a[0]), abs(a[1]), abs(a[2])), 0.0
    if op == VMATH_POWER:
        return _each(MATH_POWER, a, b), 0.0
    if op == VMATH_SIGN:
        return (_sign(a[0]), _sign(a[1]), _sign(a[2])), 0.0
    if op == VMATH_MINIMUM:
        return (min(a[0], b[0]), min(a[1], b[1]), min(a[2], b[2])), 0.0
    if op == VMATH_MAXIMUM:
        return (max(a[0], b[0]), max(a[1], b[1]), max(a[2], b[2])), 0.0
    if op == VMATH_FLOOR:
        return (math.floor(a[0]), math.floor(a[1]), math.floor(a[2])), 0.0
    if op == VMATH_CEIL:
        return (math.ceil(a[0]), math.ceil(a[1]), math.ceil(a[2])), 0.0
    if op == VMATH_FRACTION:
        return (a[0] - math.floor(a[0]), a[1] - math.floor(a[1]), a[2] - math.floor(a[2])), 0.0
    if op == VMATH_MODULO:
        return _each(MATH_MODULO, a, b), 0.0
    if op == VMATH_WRAP:
        return (_wrap(a[0], b[0], c[0]), _wrap(a[1], b[1], c[1]), _wrap(a[2], b[2], c[2])), 0.0
    if op == VMATH_SNAP:
        return _each(MATH_SNAP, a, b), 0.0
    if op == VMATH_SINE:
        return (math.sin(a[0]), math.sin(a[1]), math.sin(a[2])), 0.0
    if op == VMATH_COSINE:
        return (math.cos(a[0]), math.cos(a[1]), math.cos(a[2])), 0.0
    if op == VMATH_TANGENT:
        return (math.tan(a[0]), math.tan(a[1]), math.tan(a[2])), 0.0
    return zero, 0.0


@njit
def rgb_to_hsv(c):
    r, g, b = c
    cmax = max(r, max(g, b))
    cmin = min(r, min(g, b))
    cdelta = cmax - cmin
    v = cmax
    s = cdelta / cmax if cmax != 0.0 else 0.0
    h = 0.0
    if s != 0.0:
        cr, cg, cb = (cmax - r) / cdelta, (cmax - g) / cdelta, (cmax - b) / cdelta
        if r == cmax:
            h = cb - cg
        elif g == cmax:
            h = 2.0 + cr - cb
        else:
            h = 4.0 + cg - cr
        h /= 6.0
        if h < 0.0:
            h += 1.0
    return (h, s, v)


@njit
def rgb_to_hsl(c):
    r, g, b = c
    cmax = max(r, max(g, b))
    cmin = min(r, min(g, b))
    light = min(1.0, (cmax + cmin) / 2.0)
    if cmax == cmin:
        return (0.0, 0.0, light)
    d = cmax - cmin
    s = d / (2.0 - cmax - cmin) if light > 0.5 else d / (cmax + cmin)
    if cmax == r:
        h = (g - b) / d + (6.0 if g < b else 0.0)
    elif cmax == g:
        h = (b - r) / d + 2.0
    else:
        h = (r - g) / d + 4.0
    return (h / 6.0, s, light)


@njit
def hsl_to_rgb(hsl):
    h, s, light = hsl
    chroma = (1.0 - abs(2.0 * light - 1.0)) * s
    r = min(max(abs(h * 6.0 - 3.0) - 1.0, 0.0), 1.0)
    g = min(max(2.0 - abs(h * 6.0 - 2.0), 0.0), 1.0)
    b = min(max(2.0 - abs(h * 6.0 - 4.0), 0.0), 1.0)
    return ((r - 0.5) * chroma + light, (g - 0.5) * chroma + light, (b - 0.5) * chroma + light)


@njit
def hsv_to_rgb(hsv):
    h, s, v = hsv
    if s == 0.0:
        return (v, v, v)
    if h == 1.0:
        h = 0.0
    h *= 6.0
    i = math.floor(h)
    f = h - i
    p, q, t = v * (1.0 - s), v * (1.0 - s * f), v * (1.0 - s * (1.0 - f))
    if i == 0.0:
        return (v, t, p)
    if i == 1.0:
        return (q, v, p)
    if i == 2.0:
        return (p, v, t)
    if i == 3.0:
        return (p, q, v)
    if i == 4.0:
        return (t, p, v)
    return (v, p, q)


@njit(inline="always")
def _lerp3(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)


@njit(inline="always")
def _burn(a, b, t, tm):
    tmp = tm + t * b
    if tmp <= 0.0:
        return 0.0
    tmp = 1.0 - (1.0 - a) / tmp
    return min(max(tmp, 0.0), 1.0)


@njit(inline="always")
def _dodge(a, b, t):
    if a == 0.0:
        return 0.0
    tmp = 1.0 - t * b
    if tmp <= 0.0:
        return 1.0
    return min(a / tmp, 1.0)


@njit(inline="always")
def _overlay(a, b, t, tm):
    if a < 0.5:
        return a * (tm + 2.0 * t * b)
    return 1.0 - (tm + 2.0 * t * (1.0 - b)) * (1.0 - a)


@njit(inline="always")
def _soft(a, b, t, tm):
    scr = 1.0 - (1.0 - b) * (1.0 - a)
    return tm * a + t * ((1.0 - a) * b * a + a * scr)


@njit(inline="always")
def _div(a, b, t, tm):
    return tm * a + t * a / b if b != 0.0 else a


@njit
def blend(mode, t, a, b):
    """Blender's colour blend of b over a with factor t (the Mix node's Color mode)."""
    tm = 1.0 - t
    if mode == BLEND_MIX:
        return _lerp3(a, b, t)
    if mode == BLEND_ADD:
        return (a[0] + t * b[0], a[1] + t * b[1], a[2] + t * b[2])
    if mode == BLEND_MULTIPLY:
        return (a[0] * (tm + t * b[0]), a[1] * (tm + t * b[1]), a[2] * (tm + t * b[2]))
    if mode == BLEND_SCREEN:
        return (1.0 - (tm + t * (1.0 - b[0])) * (1.0 - a[0]), 1.0 - (tm + t * (1.0 - b[1])) * (1.0 - a[1]),
                1.0 - (tm + t * (1.0 - b[2])) * (1.0 - a[2]))
    if mode == BLEND_OVERLAY:
        return (_overlay(a[0], b[0], t, tm), _overlay(a[1], b[1], t, tm), _overlay(a[2], b[2], t, tm))
    if mode == BLEND_SUBTRACT:
        return (a[0] - t * b[0], a[1] - t * b[1], a[2] - t * b[2])
    if mode == BLEND_DIVIDE:
        return (_div(a[0], b[0], t, tm), _div(a[1], b[1], t, tm), _div(a[2], b[2], t, tm))
    if mode == BLEND_DIFFERENCE:
        return _lerp3(a, (abs(a[0] - b[0]), abs(a[1] - b[1]), abs(a[2] - b[2])), t)
    if mode == BLEND_EXCLUSION:
        e = _lerp3(a, (a[0] + b[0] - 2.0 * a[0] * b[0], a[1] + b[1] - 2.0 * a[1] * b[1],
                       a[2] + b[2] - 2.0 * a[2] * b[2]), t)
        return (max(e[0], 0.0), max(e[1], 0.0), max(e[2], 0.0))
    if mode == BLEND_DARKEN:
        return _lerp3(a, (min(a[0], b[0]), min(a[1], b[1]), min(a[2], b[2])), t)
    if mode == BLEND_LIGHTEN:
        return _lerp3(a, (max(a[0], b[0]), max(a[1], b[1]), max(a[2], b[2])), t)
    if mode == BLEND_DODGE:
        return (_dodge(a[0], b[0], t), _dodge(a[1], b[1], t), _dodge(a[2], b[2], t))
    if mode == BLEND_BURN:
        return (_burn(a[0], b[0], t, tm), _burn(a[1], b[1], t, tm), _burn(a[2], b[2], t, tm))
    if mode == BLEND_SOFT_LIGHT:
        return (_soft(a[0], b[0], t, tm), _soft(a[1], b[1], t, tm), _soft(a[2], b[2], t, tm))
    if mode == BLEND_LINEAR_LIGHT:
        return (a[0] + t * (2.0 * b[0] - 1.0), a[1] + t * (2.0 * b[1] - 1.0), a[2] + t * (2.0 * b[2] - 1.0))
    hsv_a = rgb_to_hsv(a)
    hsv_b = rgb_to_hsv(b)
    if mode == BLEND_HUE:
        if hsv_b[1] == 0.0:
            return a
        return _lerp3(a, hsv_to_rgb((hsv_b[0], hsv_a[1], hsv_a[2])), t)
    if mode == BLEND_SATURATION:
        if hsv_a[1] == 0.0:
            return a
        return hsv_to_rgb((hsv_a[0], tm * hsv_a[1] + t * hsv_b[1], hsv_a[2]))
    if mode == BLEND_VALUE:
        return hsv_to_rgb((hsv_a[0], hsv_a[1], tm * hsv_a[2] + t * hsv_b[2]))
    if mode == BLEND_COLOR:
        if hsv_b[1] == 0.0:
            return a
        return _lerp3(a, hsv_to_rgb((hsv_b[0], hsv_b[1], hsv_a[2])), t)
    return a
