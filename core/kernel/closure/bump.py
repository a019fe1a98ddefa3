"""Shading with a bumped or normal-mapped normal n, as Cycles shades it (its default Bump Map
Correction), against the unbumped shading normal n0 and the facet normal ng:

- the BSDF is 0 for light directions on the other side of n0 than n says (wi and n on opposite
  sides of the unbumped surface): for every lobe in light samples, for the diffuse-kind lobes only
  in BSDF samples (Cycles' bump_shadowing_term: a glossy lobe's sample there is kept);
- diffuse lobes (the sheen too, on its own normal) are softened at the terminator by the Smith G1
  of GGX with alpha^2 = tan^2(n0, n) / 8 at cos = |n0 . wi| (Conty Estevez et al. 2019, "A
  microfacet-based shadowing function to solve the bump terminator problem");
- glossy lobes see n lifted towards ng just enough that the mirror direction of the viewer stays
  above the facet (threshold min(0.9 cos, 0.01)); the diffuse lobe keeps n, the sheen lies between
  it and the coat's; a coat with a normal of its own (Coat Normal, or the smooth surface under a
  bumped base) is shaded on that, lifted alike, with its own side test.

Light samples and BSDF samples see the same integrand except where a glossy lobe reflects light
from behind the unbumped surface (a sliver where the bump tilts the normal steeply): Cycles' own
difference, kept so that a sharp coat on a strongly tilted Coat Normal matches it (without it, a
coat of roughness 0.05 on a 45-degree Coat Normal had 92% of blocks within 4 sigma of Cycles, ours
darker; with it, 100%)."""
import math

from ..jit import njit
from ..math import add3, dot3, madd3, normalize3, scale3, sub3
from .layout import COAT, CONDUCTOR, GLASS, SPECULAR

GLOSSY_LOBES = CONDUCTOR | SPECULAR | GLASS | COAT      # the microfacet lobes Cycles shades on a lifted normal


@njit
def lift_for_reflection(ng, wo, n):
    """n turned towards ng in their plane until the reflection of wo about it clears the facet."""
    cz = dot3(wo, ng)
    if cz <= 0.0:
        return n
    r = madd3(scale3(wo, -1.0), n, 2.0 * dot3(n, wo))
    threshold = min(0.9 * cz, 0.01)
    if dot3(ng, r) >= threshold:
        return n
    x = normalize3(madd3(n, ng, -dot3(n, ng)))
    if x[0] == 0.0 and x[1] == 0.0 and x[2] == 0.0:
        return n
    cx = dot3(wo, x)
    a = cx * cx + cz * cz
    if not a > 0.0:
        return n
    b = 2.0 * (a + cz * threshold)
    c = (threshold + cz) * (threshold + cz)
    root = math.sqrt(max(b * b - 4.0 * a * c, 0.0))
    nz2 = 0.25 * (b + root) / a if cx < 0.0 else 0.25 * (b - root) / a
    nz2 = min(max(nz2, 0.0), 1.0)
    return madd3(scale3(x, math.sqrt(1.0 - nz2)), ng, math.sqrt(nz2))


@njit(inline="always")
def glossy_normal(ng, d, n):
    """(the glossy lobes' normal at a point shaded with n and seen along d: n lifted for reflection,
    whether that normal faces the viewer; where it does not, the caller keeps its unlifted normals)."""
    lifted = lift_for_reflection(ng, scale3(d, -1.0), n)
    return lifted, dot3(lifted, d) < 0.0


@njit(inline="always")
def needs_lift(lobes, ns, ng):
    """Whether a point with these lobes and no normal of the shader's own has a glossy lobe on a
    smooth normal that is not the facet's: Cycles lifts there too, not only under bumps."""
    return lobes & GLOSSY_LOBES != 0 and (ns[0] != ng[0] or ns[1] != ng[1] or ns[2] != ng[2])


@njit
def shadowing(n0, n, wi):
    """(visible, diffuse softening) of light from wi at a point shaded with n instead of n0."""
    c0i, c0n, cni = dot3(n0, wi), dot3(n0, n), dot3(n, wi)
    if c0i * c0n * cni < 0.0:
        return 0.0, 0.0
    cos_d, cos_i = abs(c0n), abs(c0i)
    if cos_d >= 1.0 or cos_i >= 1.0:
        return 1.0, 1.0
    if cos_i < 1e-6:
        return 1.0, 0.0
    alpha2 = min(max(0.125 * (1.0 / (cos_d * cos_d) - 1.0), 0.0), 1.0)
    tan2_i = max(1.0 / (cos_i * cos_i) - 1.0, 0.0)
    return 1.0, 1.0 / (1.0 + 0.5 * (math.sqrt(1.0 + alpha2 * tan2_i) - 1.0))


@njit
def corrected(f, f_diffuse, f_sheen, f_coat, n0, nd, n_sheen, ng_lobes, nc, wi, sampled):
    """f_r cos of all lobes with the correction, from f (all lobes) and the parts shaded on normals
    of their own: f_diffuse (the diffuse lobe, on nd), f_sheen (on n_sheen; softened like it) and
    f_coat (on nc); the others are shaded on ng_lobes (nd lifted). ``sampled``: wi is the BSDF's
    own sample, which the glossy lobes keep on either side of n0."""
    visible_d, g = shadowing(n0, nd, wi)
    visible_s, g_s = shadowing(n0, n_sheen, wi)
    kd, ks = visible_d * g, visible_s * g_s
    kg, kc = (1.0, 1.0) if sampled else (shadowing(n0, ng_lobes, wi)[0], shadowing(n0, nc, wi)[0])
    rest = sub3(sub3(sub3(f, f_diffuse), f_sheen), f_coat)
    return add3(add3(scale3(rest, kg), scale3(f_diffuse, kd)), add3(scale3(f_sheen, ks), scale3(f_coat, kc)))
