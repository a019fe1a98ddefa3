"""The shader program's evaluator: at a shading point, run a material's instructions over its
register file and leave the BSDF's closure row (closure/layout.py), the emission and the shading
normal in a scratch table. The BSDF kernels then read that row as they read a material's constant
row. Each instruction is one node (or one step of a node) of the material's graph, compiled on the
host by core/shader/program.py."""
import math

from ..closure.bsdf import bit_index
from ..closure.bump import glossy_normal, needs_lift
from ..closure.layout import (
    COAT,
    DIFFUSE,
    K_ROUGHNESS,
    LAYER_COAT,
    LAYER_SPECULAR,
    N_COLUMNS,
    S_ASPECT,
    S_ROUGHNESS,
    SPECULAR,
)
from ..closure.microfacet import anisotropic_alphas, fresnel_dielectric
from ..jit import njit
from ..light.world import map_direction
from ..math import add3, cross3, dot3, normalize3, scale3
from ..ray_kind import light_ray
from .context import background_context, fill_context
from .gabor import gabor_texture
from .node_math import blend, hsl_to_rgb, hsv_to_rgb, math_op, rgb_to_hsl, rgb_to_hsv, vector_math
from .noise import noise_texture, white_noise
from .ops import (
    CTX_BACKFACING,
    CTX_DGEN_DX,
    CTX_DGEN_DY,
    CTX_DOBJ_DX,
    CTX_DOBJ_DY,
    CTX_DPDX,
    CTX_DPDY,
    CTX_DUV_DX,
    CTX_DUV_DY,
    CTX_GENERATED,
    CTX_I,
    CTX_N,
    CTX_OBJECT,
    CTX_P,
    CTX_RADIAL,
    CTX_TANGENT,
    CTX_TANGENT_SIGN,
    CTX_UV,
    CURVE_HEADER,
    NORMAL_COAT,
    OP_BLACKBODY,
    OP_BRICK,
    OP_BRIGHT_CONTRAST,
    OP_BUMP,
    OP_CHECKER,
    OP_COMBINE_HSV,
    OP_CONTEXT,
    OP_COPY,
    OP_CURVES,
    OP_EMIT,
    OP_ENVIRONMENT,
    OP_FRESNEL,
    OP_GABOR,
    OP_GAMMA,
    OP_GRADIENT,
    OP_HUE_SAT,
    OP_IMAGE,
    OP_IMAGE_BOX,
    OP_INVERT,
    OP_LAYER_WEIGHT,
    OP_LOBE,
    OP_MAGIC,
    OP_MAP_RANGE,
    OP_MAPPING,
    OP_MATH,
    OP_MIX_COLOR,
    OP_MIX_VECTOR,
    OP_NOISE,
    OP_NORMAL_MAP,
    OP_OFFSET,
    OP_RGB_TO_BW,
    OP_SEPARATE_HSV,
    OP_SET_NORMAL,
    OP_SET_TANGENT,
    OP_SKY,
    OP_TABLE,
    OP_TANGENT,
    OP_TRANSFORM,
    OP_VECTOR_MATH,
    OP_VECTOR_ROTATE,
    OP_VORONOI,
    OP_WAVE,
    OP_WAVELENGTH,
    OP_WHITE_NOISE,
    TABLE_RAMP_CONSTANT,
    TABLE_SIZE,
    TANGENT_UV,
    WIDTH,
)
from .patterns import brick, magic, wave
from .sky import sky_texture
from .spectral import blackbody, wavelength
from .texture import box_image, checker, environment_uv, gradient, image_lookup, projected_uv
from .transform import vector_transform
from .voronoi import voronoi_texture

# The evaluation's state row: each lobe's summed weight (parameters of two lobes of one kind
# average by weight), the emission, the shading normal and whether one was set, the anisotropic
# lobes' tangent (0 where none was set), the coat's normal and whether one was set.
ST_LOBE_WEIGHT = 0          # by bit position (closure/layout.py): four BSDF lobes, the transparency, the coat,
                            # the translucent lobe, the holdout, the sheen
N_WEIGHTS = 9
ST_EMISSION = N_WEIGHTS
ST_NORMAL = ST_EMISSION + 3
ST_HAS_NORMAL = ST_NORMAL + 3
ST_TANGENT = ST_HAS_NORMAL + 1
ST_COAT_NORMAL = ST_TANGENT + 3
ST_HAS_COAT_NORMAL = ST_COAT_NORMAL + 3
N_STATE = ST_HAS_COAT_NORMAL + 1


@njit(inline="always")
def _v3(r, i):
    return (r[i], r[i + 1], r[i + 2])


@njit(inline="always")
def _put3(r, i, v):
    r[i], r[i + 1], r[i + 2] = v[0], v[1], v[2]


@njit(inline="always")
def _clamp01(x):
    return min(max(x, 0.0), 1.0)


@njit
def _context(ctx, slot, width, tap, scale, reg, out):
    """A context value, moved to the bump tap's offset point for the coordinates that move."""
    for k in range(width):
        x = ctx[slot + k]
        if tap != 0:
            dx = -1
            if slot == CTX_P:
                dx = CTX_DPDX if tap == 1 else CTX_DPDY
            elif slot == CTX_UV:
                dx = CTX_DUV_DX if tap == 1 else CTX_DUV_DY
            elif slot == CTX_GENERATED:
                dx = CTX_DGEN_DX if tap == 1 else CTX_DGEN_DY
            elif slot == CTX_OBJECT:
                dx = CTX_DOBJ_DX if tap == 1 else CTX_DOBJ_DY
            if dx >= 0:
                x += scale * ctx[dx + k]
        reg[out + k] = x


@njit
def _euler(rot):
    """Blender's XYZ Euler rotation matrix, rows."""
    cx, cy, cz = math.cos(rot[0]), math.cos(rot[1]), math.cos(rot[2])
    sx, sy, sz = math.sin(rot[0]), math.sin(rot[1]), math.sin(rot[2])
    return ((cy * cz, sy * sx * cz - cx * sz, sy * cx * cz + sx * sz),
            (cy * sz, sy * sx * sz + cx * cz, sy * cx * sz - sx * cz),
            (-sy, cy * sx, cy * cx))


@njit(inline="always")
def _rotate(m, v):
    return (dot3(m[0], v), dot3(m[1], v), dot3(m[2], v))


@njit(inline="always")
def _rotate_inverse(m, v):
    return (m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2], m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2])


@njit
def _mapping(kind, v, loc, rot, size):
    m = _euler(rot)
    if kind == 0:                                            # Point: T R S v
        return add3(_rotate(m, (v[0] * size[0], v[1] * size[1], v[2] * size[2])), loc)
    if kind == 1:                                            # Texture: the inverse of Point
        w = _rotate_inverse(m, (v[0] - loc[0], v[1] - loc[1], v[2] - loc[2]))
        return (w[0] / size[0] if size[0] != 0.0 else 0.0, w[1] / size[1] if size[1] != 0.0 else 0.0,
                w[2] / size[2] if size[2] != 0.0 else 0.0)
    if kind == 2:                                            # Vector: R S v
        return _rotate(m, (v[0] * size[0], v[1] * size[1], v[2] * size[2]))
    return normalize3(_rotate(m, (v[0] / size[0] if size[0] != 0.0 else 0.0,
                                  v[1] / size[1] if size[1] != 0.0 else 0.0,
                                  v[2] / size[2] if size[2] != 0.0 else 0.0)))


@njit
def _table(tables, offset, x, constant):
    """A baked ramp (TABLE_SIZE RGBA entries over [0, 1]) at x: (r, g, b, a)."""
    f = _clamp01(x) * (TABLE_SIZE - 1) if math.isfinite(x) else 0.0
    i = min(int(f), TABLE_SIZE - 1)
    t = 0.0 if constant else f - i
    j = min(i + 1, TABLE_SIZE - 1)
    a, b = offset + 4 * i, offset + 4 * j
    return ((1 - t) * tables[a] + t * tables[b], (1 - t) * tables[a + 1] + t * tables[b + 1],
            (1 - t) * tables[a + 2] + t * tables[b + 2], (1 - t) * tables[a + 3] + t * tables[b + 3])


@njit
def _curve(tables, block, channel, x):
    """Curve ``channel`` (0..3) of a curves block at x; past its range along the end segments where
    the block extrapolates, else flat."""
    lo, hi, extrapolate = tables[block], tables[block + 1], tables[block + 2] != 0.0
    base = block + CURVE_HEADER + channel * TABLE_SIZE
    if not math.isfinite(x):
        return 0.0
    f = (x - lo) / (hi - lo) * (TABLE_SIZE - 1) if hi > lo else 0.0
    if f < 0.0:
        return tables[base] + (f * (tables[base + 1] - tables[base]) if extrapolate else 0.0)
    if f >= TABLE_SIZE - 1:
        last = base + TABLE_SIZE - 1
        return tables[last] + ((f - (TABLE_SIZE - 1)) * (tables[last] - tables[last - 1]) if extrapolate else 0.0)
    i = int(f)
    t = f - i
    return (1 - t) * tables[base + i] + t * tables[base + i + 1]


@njit
def _rotate_about(p, axis, angle):
    """p turned by ``angle`` about the unit ``axis`` (Rodrigues' formula)."""
    c, s = math.cos(angle), math.sin(angle)
    k = dot3(axis, p) * (1.0 - c)
    x = cross3(axis, p)
    return (p[0] * c + x[0] * s + axis[0] * k, p[1] * c + x[1] * s + axis[1] * k, p[2] * c + x[2] * s + axis[2] * k)


@njit
def _vector_rotate(kind, v, centre, axis, angle, rotation, invert):
    """Cycles' Vector Rotate: v turned about centre by an axis and angle, a fixed axis, or an XYZ Euler."""
    p = (v[0] - centre[0], v[1] - centre[1], v[2] - centre[2])
    if kind == 4:
        m = _euler(rotation)
        return add3(_rotate_inverse(m, p) if invert else _rotate(m, p), centre)
    if kind != 0:
        axis = (1.0 if kind == 1 else 0.0, 1.0 if kind == 2 else 0.0, 1.0 if kind == 3 else 0.0)
    length = math.sqrt(dot3(axis, axis))
    if length == 0.0:
        return v
    return add3(_rotate_about(p, scale3(axis, 1.0 / length), -angle if invert else angle), centre)


@njit
def _map_range(kind, x, from_min, from_max, to_min, to_max, steps, clamp, vector):
    if from_max == from_min and not vector:
        return 0.0
    f = (x - from_min) / (from_max - from_min) if from_max != from_min else 0.0
    if kind == 1:
        f = math.floor(f * (steps + 1.0)) / steps if steps > 0.0 else 0.0
    elif kind == 2:
        f = _clamp01(f)
        f = f * f * (3.0 - 2.0 * f)
    elif kind == 3:
        f = _clamp01(f)
        f = f * f * f * (f * (f * 6.0 - 15.0) + 10.0)
    out = to_min + f * (to_max - to_min)
    if clamp and kind <= 1:
        out = min(max(out, min(to_min, to_max)), max(to_min, to_max))
    return out


@njit
def _bump(reg, block, normal_in, invert, ctx):
    """Cycles' bump: the height's surface gradient from its taps at P + w dPdx and P + w dPdy, w the
    filter width (block: strength, distance, h_c, h_x, h_y, w)."""
    strength, distance = max(reg[block], 0.0), reg[block + 1]
    h_c, h_x, h_y = reg[block + 2], reg[block + 3], reg[block + 4]
    w = max(reg[block + 5], 1e-6)
    n = normal_in
    dpdx, dpdy = scale3(_v3(ctx, CTX_DPDX), w), scale3(_v3(ctx, CTX_DPDY), w)
    rx, ry = cross3(dpdy, n), cross3(n, dpdx)
    det = dot3(dpdx, rx)
    grad = add3(scale3(rx, h_x - h_c), scale3(ry, h_y - h_c))
    if invert:
        distance = -distance
    sign = 1.0 if det > 0.0 else (-1.0 if det < 0.0 else 0.0)
    out = normalize3(add3(scale3(n, abs(det)), scale3(grad, -distance * sign)))
    if out[0] == 0.0 and out[1] == 0.0 and out[2] == 0.0:
        out = n
    return normalize3(add3(scale3(out, strength), scale3(n, 1.0 - strength)))


@njit
def _normal_map(space, strength, color, ctx):
    n_shade = _v3(ctx, CTX_N)
    back = ctx[CTX_BACKFACING] != 0.0
    c = (2.0 * color[0] - 1.0, 2.0 * color[1] - 1.0, 2.0 * color[2] - 1.0)
    if space == 0:
        n = scale3(n_shade, -1.0) if back else n_shade         # the front side's frame
        t = _v3(ctx, CTX_TANGENT)
        b = scale3(cross3(n, t), ctx[CTX_TANGENT_SIGN])
        out = normalize3(add3(add3(scale3(t, c[0]), scale3(b, c[1])), scale3(n, c[2])))
    else:
        out = normalize3(c)                                     # world space (object: the host converts)
    if back:
        out = scale3(out, -1.0)
    if strength != 1.0:
        s = max(strength, 0.0)
        out = normalize3(add3(n_shade, scale3((out[0] - n_shade[0], out[1] - n_shade[1], out[2] - n_shade[2]), s)))
    if out[0] == 0.0 and out[1] == 0.0 and out[2] == 0.0:
        out = n_shade
    return out


@njit
def _tangent(kind, ctx):
    """Cycles' Tangent node: the radial or UV map tangent made perpendicular to the shading normal."""
    v = _v3(ctx, CTX_TANGENT) if kind == TANGENT_UV else _v3(ctx, CTX_RADIAL + 3 * kind)
    n = _v3(ctx, CTX_N)
    return cross3(n, normalize3(cross3(v, n)))


@njit
def _layer_weight(blend_in, n, ctx):
    i = _v3(ctx, CTX_I)
    cos = dot3(i, n)
    b = min(max(blend_in, 0.0), 1.0 - 1e-5)
    eta = max(1.0 - b, 1e-5)
    eta = eta if ctx[CTX_BACKFACING] != 0.0 else 1.0 / eta
    fres = fresnel_dielectric(abs(cos), eta)
    f = abs(cos)
    if b != 0.5:
        e = 2.0 * b if b < 0.5 else 0.5 / (1.0 - b)
        f = f ** e
    return fres, 1.0 - f


@njit
def _fresnel(ior, n, ctx):
    eta = max(ior, 1e-5)
    eta = 1.0 / eta if ctx[CTX_BACKFACING] != 0.0 else eta
    cos = dot3(_v3(ctx, CTX_I), n)
    return fresnel_dielectric(abs(cos), eta)


@njit
def _lobe(row, state, bit, col, reg, block, ncols, w):
    """Add a lobe: weight block[0:3] x w to the row's weight, and its parameters averaged into the
    row's by weight (a lobe's first parameters replace the defaults, even at weight 0: what reads a
    row evaluated where the lobe is absent, such as a layer's IOR for its blend curves, sees them)."""
    k = bit_index(bit)
    weight = (max(reg[block] * w, 0.0), max(reg[block + 1] * w, 0.0), max(reg[block + 2] * w, 0.0))
    wb = weight[0] + weight[1] + weight[2]
    wa = state[ST_LOBE_WEIGHT + k]
    if not wb > 0.0:
        if wa == 0.0:
            for j in range(3, ncols):
                row[0, col + j] = reg[block + j]
        return
    t = wb / (wa + wb)
    for j in range(3):
        row[0, col + j] += weight[j]
    for j in range(3, ncols):
        row[0, col + j] = (1.0 - t) * row[0, col + j] + t * reg[block + j]
    state[ST_LOBE_WEIGHT + k] = wa + wb


@njit
def evaluate(sh, m, ctx, reg, state, row):
    """Run material m's program; the closure row is ``row[0]`` (1, N_COLUMNS), the emission and normal go to
    ``state`` (ST_*). Returns the lobe mask of the lobes that carry weight."""
    for j in range(N_COLUMNS):
        row[0, j] = sh.defaults[j]
    for j in range(N_STATE):
        state[j] = 0.0
    c0 = sh.register_start[m]
    for j in range(sh.register_count[m]):
        reg[j] = sh.registers[c0 + j]
    code = sh.code
    tables = sh.tables
    tap, tap_scale = 0, 1.0
    pc = sh.code_start[m]
    for _ in range(sh.code_count[m]):
        op, a, b, c, d, e, f, g = (code[pc], code[pc + 1], code[pc + 2], code[pc + 3], code[pc + 4],
                                   code[pc + 5], code[pc + 6], code[pc + 7])
        pc += WIDTH
        if op == OP_CONTEXT:
            _context(ctx, a, b, tap, tap_scale, reg, c)
        elif op == OP_COPY:
            for k in range(b):
                reg[c + k] = reg[a + k]
        elif op == OP_MATH:
            x = math_op(a, reg[b], reg[c], reg[d])
            reg[e] = _clamp01(x) if f else x
        elif op == OP_VECTOR_MATH:
            vec, val = vector_math(a, _v3(reg, b), _v3(reg, c), _v3(reg, d), reg[e])
            _put3(reg, f, vec)
            reg[g] = val
        elif op == OP_MIX_COLOR:
            col = blend(a, _clamp01(reg[b]) if f & 1 else reg[b], _v3(reg, c), _v3(reg, d))
            if f & 2:
                col = (_clamp01(col[0]), _clamp01(col[1]), _clamp01(col[2]))
            _put3(reg, e, col)
        elif op == OP_MIX_VECTOR:
            for k in range(3):
                t = reg[a + k] if e == 3 else reg[a]
                reg[d + k] = (1.0 - t) * reg[b + k] + t * reg[c + k]
        elif op == OP_IMAGE:
            iu, iv = projected_uv(g, _v3(reg, b))
            r, gg, bb, al = image_lookup(sh.tex_info, sh.tex_bytes, sh.tex_floats, a, iu, iv, e, f)
            _put3(reg, c, (r, gg, bb))
            reg[d] = al
        elif op == OP_IMAGE_BOX:
            r, gg, bb, al = box_image(sh.tex_info, sh.tex_bytes, sh.tex_floats, a, _v3(reg, b), _v3(reg, c), reg[c + 3],
                                      f, g)
            _put3(reg, d, (r, gg, bb))
            reg[e] = al
        elif op == OP_GABOR:
            reg[c], reg[d], reg[e] = gabor_texture(b, _v3(reg, a), reg[a + 3], reg[a + 4], reg[a + 5], reg[a + 6],
                                                   _v3(reg, a + 7))
        elif op == OP_SKY:
            _put3(reg, e, sky_texture(a, reg, c, _v3(reg, b), sh.tex_info, sh.tex_bytes, sh.tex_floats, d))
        elif op == OP_ENVIRONMENT:
            eu, ev = environment_uv(f, _v3(reg, b))
            r, gg, bb, al = image_lookup(sh.tex_info, sh.tex_bytes, sh.tex_floats, a, eu, ev, e, 0)
            _put3(reg, c, (r, gg, bb))
            reg[d] = al
        elif op == OP_NOISE:
            fac, col = noise_texture(b, c, d & 1, d & 2, _v3(reg, a), reg[a + 3], reg[a + 4], reg[a + 5], reg[a + 6],
                                     reg[a + 7], reg[a + 8], reg[a + 9], reg[a + 10])
            _put3(reg, e, col)
            reg[f] = fac
        elif op == OP_WHITE_NOISE:
            val, col = white_noise(c, _v3(reg, a), reg[b])
            _put3(reg, d, col)
            reg[e] = val
        elif op == OP_VORONOI:
            dist, col, pos, vw, radius = voronoi_texture(b, c, d & 7, d & 8, _v3(reg, a), reg[a + 3], reg[a + 4],
                                                         reg[a + 5], reg[a + 6], reg[a + 7], reg[a + 8], reg[a + 9],
                                                         reg[a + 10])
            reg[e] = dist
            _put3(reg, e + 1, col)
            _put3(reg, e + 4, pos)
            reg[e + 7], reg[e + 8] = vw, radius
        elif op == OP_WAVE:
            fac = wave(b, c, d, scale3(_v3(reg, a), reg[a + 3]), reg[a + 4], reg[a + 5], reg[a + 6], reg[a + 7],
                       reg[a + 8])
            _put3(reg, e, (fac, fac, fac))
            reg[f] = fac
        elif op == OP_MAGIC:
            col = magic(_v3(reg, a), reg[b], c, reg[b + 1])
            _put3(reg, d, col)
            reg[e] = (col[0] + col[1] + col[2]) / 3.0
        elif op == OP_BRICK:
            tint, mortar = brick(scale3(_v3(reg, a), reg[a + 12]), reg[a + 13], reg[a + 14], reg[a + 15], reg[a + 16],
                                 reg[a + 17], reg[a + 18], b, reg[a + 19], c)
            col = _v3(reg, a + 3)
            if mortar != 1.0:
                col = add3(scale3(col, 1.0 - tint), scale3(_v3(reg, a + 6), tint))
            _put3(reg, d, add3(scale3(col, 1.0 - mortar), scale3(_v3(reg, a + 9), mortar)))
            reg[e] = mortar
        elif op == OP_CHECKER:
            t = checker(_v3(reg, a), reg[d])
            _put3(reg, e, _v3(reg, b) if t > 0.5 else _v3(reg, c))
            reg[f] = t
        elif op == OP_GRADIENT:
            g = gradient(a, _v3(reg, b))
            _put3(reg, c, (g, g, g))
            reg[d] = g
        elif op == OP_MAPPING:
            _put3(reg, f, _mapping(a, _v3(reg, b), _v3(reg, c), _v3(reg, d), _v3(reg, e)))
        elif op == OP_TABLE:
            r, gg, bb, al = _table(tables, a, reg[b], e == TABLE_RAMP_CONSTANT)
            _put3(reg, c, (r, gg, bb))
            reg[d] = al
        elif op == OP_CURVES:
            t = _clamp01(reg[b])
            for k in range(3):
                x = reg[c + k]
                y = _curve(tables, a, k, _curve(tables, a, 3, x) if e == 0 else x)
                reg[d + k] = (1.0 - t) * x + t * y
        elif op == OP_RGB_TO_BW:
            reg[b] = 0.2126 * reg[a] + 0.7152 * reg[a + 1] + 0.0722 * reg[a + 2]
        elif op == OP_BLACKBODY:
            _put3(reg, b, blackbody(reg[a]))
        elif op == OP_WAVELENGTH:
            _put3(reg, b, wavelength(reg[a]))
        elif op == OP_INVERT:
            t = reg[a]
            for k in range(3):
                reg[c + k] = (1.0 - t) * reg[b + k] + t * (1.0 - reg[b + k])
        elif op == OP_MAP_RANGE:
            reg[e] = _map_range(a, reg[b], reg[c], reg[d], reg[d + 1], reg[d + 2], reg[d + 3], f & 1 != 0, f & 2 != 0)
        elif op == OP_OFFSET:
            tap, tap_scale = a, max(reg[b], 1e-6)
        elif op == OP_BUMP:
            n_in = _v3(reg, b)
            _put3(reg, c, _bump(reg, a, n_in, d != 0, ctx))
        elif op == OP_NORMAL_MAP:
            _put3(reg, d, _normal_map(a, reg[b], _v3(reg, c), ctx))
        elif op == OP_SEPARATE_HSV:
            _put3(reg, b, rgb_to_hsl(_v3(reg, a)) if c else rgb_to_hsv(_v3(reg, a)))
        elif op == OP_COMBINE_HSV:
            _put3(reg, b, hsl_to_rgb(_v3(reg, a)) if c else hsv_to_rgb(_v3(reg, a)))
        elif op == OP_VECTOR_ROTATE:
            _put3(reg, e, _vector_rotate(a, _v3(reg, b), _v3(reg, c), _v3(reg, d), reg[d + 3], _v3(reg, d + 4), f != 0))
        elif op == OP_HUE_SAT:
            col = _v3(reg, b)
            h, s, v = rgb_to_hsv(col)
            h = h + reg[a] + 0.5
            h -= math.floor(h)
            out = hsv_to_rgb((h, _clamp01(s * reg[a + 1]), v * reg[a + 2]))
            t = reg[a + 3]
            _put3(reg, c, (max(t * out[0] + (1 - t) * col[0], 0.0), max(t * out[1] + (1 - t) * col[1], 0.0),
                           max(t * out[2] + (1 - t) * col[2], 0.0)))
        elif op == OP_BRIGHT_CONTRAST:
            k1 = 1.0 + reg[c]
            k0 = reg[b] - reg[c] * 0.5
            for k in range(3):
                reg[d + k] = max(k1 * reg[a + k] + k0, 0.0)
        elif op == OP_GAMMA:
            for k in range(3):
                x = reg[a + k]
                reg[c + k] = 1.0 if reg[b] == 0.0 else (x ** reg[b] if x > 0.0 else x)
        elif op == OP_LAYER_WEIGHT:
            fr, facing = _layer_weight(reg[a], _v3(reg, b), ctx)
            reg[c], reg[d] = fr, facing
        elif op == OP_FRESNEL:
            reg[c] = _fresnel(reg[a], _v3(reg, b), ctx)
        elif op == OP_LOBE:
            _lobe(row, state, a, b, reg, c, d, reg[e])
        elif op == OP_EMIT:
            s = reg[b] * reg[c]
            for k in range(3):
                state[ST_EMISSION + k] += reg[a + k] * s
        elif op == OP_TANGENT:
            _put3(reg, b, _tangent(a, ctx))
        elif op == OP_TRANSFORM:
            _put3(reg, f, vector_transform(sh.space, a, b, c, _v3(reg, d), reg, e))
        elif op == OP_SET_TANGENT:
            _put3(state, ST_TANGENT, _v3(reg, a))
        elif op == OP_SET_NORMAL:
            n = normalize3(_v3(reg, a))
            if n[0] != 0.0 or n[1] != 0.0 or n[2] != 0.0:
                slot = ST_COAT_NORMAL if b == NORMAL_COAT else ST_NORMAL
                _put3(state, slot, n)
                state[slot + 3] = 1.0
    mask = 0
    for k in range(N_WEIGHTS):
        if state[ST_LOBE_WEIGHT + k] > 0.0:
            mask |= 1 << k
    return mask


@njit(inline="always")
def layer_curve(sh, sc, m, layer, roughness):
    """The layer's Fresnel-blend curve of material m at this roughness, into the scratch row."""
    curves = sh.layer_blend[m, layer]
    x = min(max(roughness, 0.0), 1.0) * (curves.shape[0] - 1)
    i = min(int(x), curves.shape[0] - 2)
    f = x - i
    for k in range(curves.shape[1]):
        sc.layer_blend[0, layer, k] = (1.0 - f) * curves[i, k] + f * curves[i + 1, k]


@njit(inline="always")
def shade_point(shading, sh, geo, m, prim, u, v, p, ng, ns, d, back, t, spread_base, spread_angle, ray):
    """Evaluate material m's program at a hit into ``shading.closures`` row 0; returns the shading
    frame's normal, the diffuse lobe's, the coat's and the coat's before lifting: the program's normal n
    where it set one, else the smooth normal ns, lifted so that the viewer's mirror direction clears the
    facet (the glossy lobes' normal, closure/bump.py; Cycles lifts wherever N differs from Ng), and n;
    the coat's likewise where the program set one, else the first two (the sheen lies between the
    diffuse normal and the unlifted coat's, as in Cycles).

    Inlined where it is called (with fill_context and layer_curve), so that the shading, shader and
    geometry tables (about 270 words) do not go through the stack at every hit; evaluate is not."""
    ctx, sc = shading.ctx, shading.closures
    fill_context(ctx, geo, prim, u, v, p, ng, ns, d, back, t, spread_base, spread_angle, sh.space, ray)
    mask = evaluate(sh, m, ctx, shading.reg, shading.state, sc.params)
    sc.lobes[0] = mask
    if mask & SPECULAR and mask & DIFFUSE:
        r = anisotropic_alphas(sc.params[0, S_ROUGHNESS], sc.params[0, S_ASPECT])[2]
        layer_curve(sh, sc, m, LAYER_SPECULAR, r)
    if mask & COAT:
        layer_curve(sh, sc, m, LAYER_COAT, sc.params[0, K_ROUGHNESS])
    state = shading.state
    n_lobes, n = ns, ns
    if state[ST_HAS_NORMAL] != 0.0:
        nb = (state[ST_NORMAL], state[ST_NORMAL + 1], state[ST_NORMAL + 2])
        lifted, facing = glossy_normal(ng, d, nb)
        if facing:
            n_lobes, n = lifted, nb
    elif needs_lift(mask, ns, ng):
        lifted, facing = glossy_normal(ng, d, ns)
        if facing:
            n_lobes = lifted
    nc, nc_raw = n_lobes, n
    if mask & COAT and state[ST_HAS_COAT_NORMAL] != 0.0:
        nb = (state[ST_COAT_NORMAL], state[ST_COAT_NORMAL + 1], state[ST_COAT_NORMAL + 2])
        lifted, facing = glossy_normal(ng, d, nb)
        if facing:
            nc, nc_raw = lifted, nb
    return n_lobes, n, nc, nc_raw


@njit
def world_radiance(shading, sh, m, d, ray):
    """Le along d of the world's program m (its emission) for ``ray`` (kernel/ray_flags.py),
    evaluated in the world's own scratch."""
    background_context(shading.ctx, d, ray)
    evaluate(sh, m, shading.ctx, shading.reg, shading.state, shading.closures.params)
    st = shading.state
    return (st[ST_EMISSION], st[ST_EMISSION + 1], st[ST_EMISSION + 2])


@njit(nogil=True)
def bake_world(shading, sh, m, centres, corners):
    """The world's radiance for rays that are not camera rays at the centre (``centres`` (H, W, 3))
    and the corners (``corners`` (H + 1, W + 1, 3)) of each cell of an equirectangular map, laid out
    as light/world.py samples it."""
    h, w = centres.shape[0], centres.shape[1]
    for j in range(h):
        for i in range(w):
            le = world_radiance(shading, sh, m, map_direction((i + 0.5) / w, (j + 0.5) / h), light_ray(1))
            centres[j, i, 0], centres[j, i, 1], centres[j, i, 2] = le
    for j in range(h + 1):
        for i in range(w + 1):
            le = world_radiance(shading, sh, m, map_direction(i / w, j / h), light_ray(1))
            corners[j, i, 0], corners[j, i, 1], corners[j, i, 2] = le
