"""Image and procedural textures as Cycles evaluates them.

Images are rows from the bottom (Blender's pixel order), RGBA or one grey channel, as bytes, half
floats (byte pairs in the byte pool) or float32 (core/shader/library.py stores them). Pixel
centres sit at (i + 0.5) / width. Interpolation is Closest, Linear or Cubic (a uniform cubic
B-spline, Cycles' "Cubic"); extension is Repeat, Extend, Clip (transparent black outside the image:
Closest cuts off at [0, 1], Linear and Cubic fade into the black texels beyond, as Cycles' CPU
filter does) or Mirror. Bytes of an sRGB image are filtered as stored and decoded to linear after filtering,
as Cycles does for images it keeps compressed as sRGB."""
import math

from ..jit import njit
from ..math import map_to_sphere
from .ops import (  # noqa: F401
    N_TEX,
    POOL_BYTES,
    POOL_HALVES,
    TEX_CHANNELS,
    TEX_HEIGHT,
    TEX_OFFSET,
    TEX_POOL,
    TEX_SRGB,
    TEX_WIDTH,
)


@njit(inline="always")
def _wrap(i, n, extension):
    """The texel index for integer coordinate i, or -1 for none (Clip outside)."""
    if extension == 0:                       # Repeat
        i %= n
        return i + n if i < 0 else i
    if extension == 1:                       # Extend
        return min(max(i, 0), n - 1)
    if extension == 2:                       # Clip
        return i if 0 <= i < n else -1
    period = 2 * n                           # Mirror
    i %= period
    if i < 0:
        i += period
    return i if i < n else period - 1 - i


@njit(inline="always")
def _half(tex_bytes, k):
    """The IEEE half float at byte k of the byte pool (little-endian)."""
    h = int(tex_bytes[k]) | (int(tex_bytes[k + 1]) << 8)
    e, m = (h >> 10) & 0x1F, h & 0x3FF
    if e == 31:
        v = math.inf if m == 0 else math.nan
    else:
        v = math.ldexp(float(m), -24) if e == 0 else math.ldexp(float(m + 1024), e - 25)
    return -v if h & 0x8000 else v


@njit(inline="always")
def _texel(tex_bytes, tex_floats, pool, channels, offset, width, x, y):
    if x < 0 or y < 0:
        return 0.0, 0.0, 0.0, 0.0
    i = channels * (y * width + x)
    if pool == POOL_BYTES:
        k, s = offset + i, 1.0 / 255.0
        if channels == 1:
            c = tex_bytes[k] * s
            return c, c, c, 1.0
        return tex_bytes[k] * s, tex_bytes[k + 1] * s, tex_bytes[k + 2] * s, tex_bytes[k + 3] * s
    if pool == POOL_HALVES:
        k = offset + 2 * i
        if channels == 1:
            c = _half(tex_bytes, k)
            return c, c, c, 1.0
        return _half(tex_bytes, k), _half(tex_bytes, k + 2), _half(tex_bytes, k + 4), _half(tex_bytes, k + 6)
    k = offset + i
    if channels == 1:
        c = float(tex_floats[k])
        return c, c, c, 1.0
    return (float(tex_floats[k]), float(tex_floats[k + 1]), float(tex_floats[k + 2]),
            float(tex_floats[k + 3]))


@njit(inline="always")
def _bspline(t):
    t2, t3 = t * t, t * t * t
    return ((1.0 - t) ** 3 / 6.0, (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0, t3 / 6.0)


@njit(inline="always")
def srgb_to_linear(c):
    if c < 0.04045:
        return max(c, 0.0) * (1.0 / 12.92)
    return ((c + 0.055) * (1.0 / 1.055)) ** 2.4


@njit
def image_lookup(tex_info, tex_bytes, tex_floats, tex, u, v, interpolation, extension):
    """(r, g, b, a) of texture ``tex`` at (u, v)."""
    pool, offset, channels = tex_info[tex, TEX_POOL], tex_info[tex, TEX_OFFSET], tex_info[tex, TEX_CHANNELS]
    w, h = tex_info[tex, TEX_WIDTH], tex_info[tex, TEX_HEIGHT]
    if not (math.isfinite(u) and math.isfinite(v)):
        return 0.0, 0.0, 0.0, 0.0
    r = g = b = a = 0.0
    if interpolation == 0:
        if extension == 2 and (u < 0.0 or u > 1.0 or v < 0.0 or v > 1.0):
            return 0.0, 0.0, 0.0, 0.0
        x, y = _wrap(int(math.floor(u * w)), w, extension), _wrap(int(math.floor(v * h)), h, extension)
        r, g, b, a = _texel(tex_bytes, tex_floats, pool, channels, offset, w, x, y if x >= 0 else -1)
    elif interpolation == 1:
        fx, fy = u * w - 0.5, v * h - 0.5
        ix, iy = int(math.floor(fx)), int(math.floor(fy))
        tx, ty = fx - ix, fy - iy
        for j in range(2):
            yj = _wrap(iy + j, h, extension)
            wy = ty if j else 1.0 - ty
            for i in range(2):
                xi = _wrap(ix + i, w, extension)
                wgt = wy * (tx if i else 1.0 - tx)
                t = _texel(tex_bytes, tex_floats, pool, channels, offset, w, xi, yj if xi >= 0 else -1)
                r, g, b, a = r + wgt * t[0], g + wgt * t[1], b + wgt * t[2], a + wgt * t[3]
    else:
        fx, fy = u * w - 0.5, v * h - 0.5
        ix, iy = int(math.floor(fx)), int(math.floor(fy))
        wx, wy = _bspline(fx - ix), _bspline(fy - iy)
        for j in range(4):
            yj = _wrap(iy + j - 1, h, extension)
            for i in range(4):
                xi = _wrap(ix + i - 1, w, extension)
                wgt = wy[j] * wx[i]
                t = _texel(tex_bytes, tex_floats, pool, channels, offset, w, xi, yj if xi >= 0 else -1)
                r, g, b, a = r + wgt * t[0], g + wgt * t[1], b + wgt * t[2], a + wgt * t[3]
    if tex_info[tex, TEX_SRGB] != 0:
        r, g, b = srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b)
    return r, g, b, a


@njit
def checker(p, scale):
    """1 where the Checker texture shows Color1, else 0 (Cycles' cell test, nudged off the cell
    borders of integer coordinates)."""
    x = (p[0] * scale + 1e-6) * 0.999999
    y = (p[1] * scale + 1e-6) * 0.999999
    z = (p[2] * scale + 1e-6) * 0.999999
    xi, yi, zi = abs(int(math.floor(x))), abs(int(math.floor(y))), abs(int(math.floor(z)))
    return 1.0 if ((xi % 2 == yi % 2) == (zi % 2 != 0)) else 0.0


@njit
def gradient(kind, p):
    """The Gradient texture's value at p, clamped to [0, 1] (kind: ops.GRADIENT)."""
    x, y, z = p
    if kind == 0:
        f = x
    elif kind == 1:
        r = max(x, 0.0)
        f = r * r
    elif kind == 2:
        r = min(max(x, 0.0), 1.0)
        t = r * r
        f = 3.0 * t - 2.0 * t * r
    elif kind == 3:
        f = 0.5 * (x + y)
    elif kind == 6:
        f = math.atan2(y, x) / (2.0 * math.pi) + 0.5
    else:
        r = max(0.999999 - math.sqrt(x * x + y * y + z * z), 0.0)
        f = r * r if kind == 5 else r
    return min(max(f, 0.0), 1.0)


@njit
def environment_uv(projection, d):
    """Image coordinates of direction d on an environment map (Cycles' conventions): equirectangular,
    u = 0.5 - azimuth / 2 pi from +X towards +Y and v = 1 - polar angle / pi from +Z; or a mirror ball
    photographed along +Y."""
    x, y, z = d
    n = math.sqrt(x * x + y * y + z * z)
    if not n > 0.0:
        return 0.0, 0.0
    x, y, z = x / n, y / n, z / n
    if projection == 0:
        return 0.5 - math.atan2(y, x) / (2.0 * math.pi), 1.0 - math.acos(min(max(z, -1.0), 1.0)) / math.pi
    y -= 1.0
    div = 2.0 * math.sqrt(max(-0.5 * y, 0.0))
    if div > 0.0:
        x, z = x / div, z / div
    return 0.5 * (x + 1.0), 0.5 * (z + 1.0)


@njit
def projected_uv(projection, co):
    """Image coordinates of ``co`` by the Image Texture's projection (ops.PROJECT_*): flat (x, y), or
    the texture space (0..1)^3 taken about its centre onto a sphere (math.map_to_sphere) or a tube
    about Z (v the height), as Cycles maps them."""
    if projection == 0:
        return co[0], co[1]
    x, y, z = 2.0 * co[0] - 1.0, 2.0 * co[1] - 1.0, 2.0 * co[2] - 1.0
    if projection == 1:
        return map_to_sphere(x, y, z)
    r = math.sqrt(x * x + y * y)
    if not r > 0.0:
        return 0.0, 0.0
    return (1.0 - math.atan2(x / r, y / r) / math.pi) * 0.5, (z + 1.0) * 0.5


@njit
def box_weights(n, blend):
    """The weights of the Box projection's three faces (facing X, Y, Z) for object-space normal n:
    one face where n is well inside its corner of the barycentric triangle |n| / |n|_1, the blend
    zones between two or three faces widening with ``blend`` (Cycles' seven zones)."""
    ax, ay, az = abs(n[0]), abs(n[1]), abs(n[2])
    s = ax + ay + az
    if not s > 0.0:
        return 1.0, 0.0, 0.0
    ax, ay, az = ax / s, ay / s, az / s
    limit = 0.5 * (1.0 + blend)
    if ax > limit * (ax + ay) and ax > limit * (ax + az):
        return 1.0, 0.0, 0.0
    if ay > limit * (ax + ay) and ay > limit * (ay + az):
        return 0.0, 1.0, 0.0
    if az > limit * (ax + az) and az > limit * (ay + az):
        return 0.0, 0.0, 1.0
    if not blend > 0.0:
        return 1.0, 0.0, 0.0
    edge = 1.0 - limit
    if az < edge * (ax + ay):
        w = min(max((ax / (ax + ay) - 0.5 * (1.0 - blend)) / blend, 0.0), 1.0)
        return w, 1.0 - w, 0.0
    if ax < edge * (ay + az):
        w = min(max((ay / (ay + az) - 0.5 * (1.0 - blend)) / blend, 0.0), 1.0)
        return 0.0, w, 1.0 - w
    if ay < edge * (ax + az):
        w = min(max((ax / (ax + az) - 0.5 * (1.0 - blend)) / blend, 0.0), 1.0)
        return w, 0.0, 1.0 - w
    k = 1.0 / (2.0 * limit - 1.0)
    return (((2.0 - limit) * ax + (limit - 1.0)) * k, ((2.0 - limit) * ay + (limit - 1.0)) * k,
            ((2.0 - limit) * az + (limit - 1.0)) * k)


@njit
def box_image(tex_info, tex_bytes, tex_floats, tex, co, n, blend, interpolation, extension):
    """(r, g, b, a) of the Box projection: the image on each face, its coordinates turned so that no
    face shows it mirrored, weighted by box_weights."""
    w = box_weights(n, blend)
    r = g = b = a = 0.0
    for face in range(3):
        if not w[face] > 0.0:
            continue
        if face == 0:
            u, v = (1.0 - co[1] if n[0] < 0.0 else co[1]), co[2]
        elif face == 1:
            u, v = (1.0 - co[0] if n[1] > 0.0 else co[0]), co[2]
        else:
            u, v = (1.0 - co[1] if n[2] > 0.0 else co[1]), co[0]
        c = image_lookup(tex_info, tex_bytes, tex_floats, tex, u, v, interpolation, extension)
        r, g, b, a = r + w[face] * c[0], g + w[face] * c[1], b + w[face] * c[2], a + w[face] * c[3]
    return r, g, b, a
