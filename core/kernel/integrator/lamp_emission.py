"""A lamp's node graph that varies over the lamp or with distance (a texture, Light Falloff's Linear
or Constant output): the factor its emission multiplies the lamp's strength by, evaluated where a
light sample, a BSDF ray or a camera ray reaches the lamp, after the shadow ray (in the world's
scratch, as integrator/emission.py evaluates a varying emitter).

The light table's LE holds the strength times the graph's estimated mean (``estimates``, once at
sync), so the light pick weighs the lamp by what it sends out; the evaluated factor is divided by
that mean again."""
from ..jit import njit
from ..light import surface
from ..light.layout import POS, SHADER, SHADER_SCALE, SUN
from ..light.pick import sample_lamp
from ..light.row import col3
from ..math import LUMINANCE, add3, neg3
from ..ray_kind import light_ray
from ..shader.context import FLT_MAX, lamp_context
from ..shader.svm import ST_EMISSION, evaluate


@njit
def _graph(shading, sh, tag, rows, k, q, d, t, ray):
    n, uv = surface.normal_uv(tag, rows, k, q, d)
    space = sh.space
    if tag[k] == SUN:
        lamp_context(shading.ctx, neg3(d), n, uv, d, FLT_MAX, ray)
    else:
        lamp_context(shading.ctx, (q[0] + space[0], q[1] + space[1], q[2] + space[2]), n, uv, d, t, ray)
    evaluate(sh, int(rows[k, SHADER]), shading.ctx, shading.reg, shading.state, shading.closures.params)
    st = shading.state
    return max(st[ST_EMISSION], 0.0), max(st[ST_EMISSION + 1], 0.0), max(st[ST_EMISSION + 2], 0.0)


@njit
def lamp_le(shading, sh, tag, rows, k, q, d, t, ray):
    """The factor on lamp k's LE at its point q, reached along d at distance t (a sun: any q, t)."""
    g = _graph(shading, sh, tag, rows, k, q, d, t, ray)
    s = rows[k, SHADER_SCALE]
    return g[0] * s, g[1] * s, g[2] * s


# Where ``estimates`` looks at a lamp from: 14 directions at distance 1 (the axes and the diagonals),
# with 4 points on the lamp from each.
_VIEWS = ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0),
          (0.57735, 0.57735, 0.57735), (-0.57735, 0.57735, 0.57735), (0.57735, -0.57735, 0.57735),
          (-0.57735, -0.57735, 0.57735), (0.57735, 0.57735, -0.57735), (-0.57735, 0.57735, -0.57735),
          (0.57735, -0.57735, -0.57735), (-0.57735, -0.57735, -0.57735))
_POINTS = ((0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75))


@njit(nogil=True)
def estimates(shading, sh, tag, rows, ks, out):
    """out[i]: the luminance-weighted mean of lamp ks[i]'s graph over the light it sends towards
    _VIEWS from its centre (0 where it sends none there)."""
    for i in range(ks.shape[0]):
        k = ks[i]
        sent, shaded = 0.0, 0.0
        for j in range(len(_VIEWS)):
            p = add3(col3(rows, k, POS), _VIEWS[j])
            for m in range(len(_POINTS)):
                wi, dist, q, _, Le, pdf, _ = sample_lamp(tag, rows, k, p, _POINTS[m][0], _POINTS[m][1])
                if not pdf > 0.0:
                    continue
                g = _graph(shading, sh, tag, rows, k, q, wi, dist, light_ray(1))
                lum = LUMINANCE[0] * Le[0] + LUMINANCE[1] * Le[1] + LUMINANCE[2] * Le[2]
                sent += lum
                shaded += lum * (LUMINANCE[0] * g[0] + LUMINANCE[1] * g[1] + LUMINANCE[2] * g[2])
        out[i] = shaded / sent if sent > 0.0 else 0.0
