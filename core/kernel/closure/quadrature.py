"""Midpoint quadratures over visible normals that build the microfacet tables (offline, and the
Fresnel-blend curves of a scene's specular layers): n x n visible normals from wo at mu.

- GGX_ALBEDO: E(mu) of single-scatter GGX reflection for F = 1, the mean of G2/G1;
- FRESNEL_BLEND: Cycles' layer estimate, the mean of clip((F(wo.h) - F0) / (1 - F0), 0, 1), a
  reflection below the horizon counting 0 (not weighted by G2/G1, as in Cycles);
- GLASS_ALBEDO: E(mu) of rough glass, F G2/G1 reflected + (1 - F) G2/G1 refracted, each where its
  direction is on the right side (what the glass lobe's sample weights average to).
"""
import math

from ..jit import njit
from ..math import dot3
from .microfacet import f0_from_ior, fresnel_dielectric, ggx_lambda, reflect, refract, sample_visible_normal

GGX_ALBEDO, FRESNEL_BLEND, GLASS_ALBEDO = 0, 1, 2


@njit
def _integrand(kind, wo, h, a2, eta):
    wr = reflect(wo, h)
    lo = ggx_lambda(wo[2], a2)
    g_r = (1.0 + lo) / (1.0 + lo + ggx_lambda(wr[2], a2)) if wr[2] > 0.0 else 0.0
    if kind == GGX_ALBEDO:
        return g_r
    f = fresnel_dielectric(min(max(dot3(wo, h), 0.0), 1.0), eta)
    if kind == FRESNEL_BLEND:
        f0 = f0_from_ior(eta)
        return min(max((f - f0) / (1.0 - f0), 0.0), 1.0) if wr[2] > 0.0 else 0.0
    wt, ok = refract(wo, h, eta)
    g_t = (1.0 + lo) / (1.0 + lo + ggx_lambda(wt[2], a2)) if (ok and wt[2] < 0.0) else 0.0
    return f * g_r + (1.0 - f) * g_t


@njit
def vndf_quadrature(kind, mu, alpha, eta, n, out):
    """out[p] = the mean of the integrand ``kind`` at (mu[p], alpha[p], eta[p]) over n x n visible normals."""
    for p in range(mu.shape[0]):
        wo = (math.sqrt(1.0 - mu[p] * mu[p]), 0.0, mu[p])
        a2 = alpha[p] * alpha[p]
        total = 0.0
        for i in range(n):
            for j in range(n):
                h = sample_visible_normal(wo, alpha[p], alpha[p], (i + 0.5) / n, (j + 0.5) / n)
                total += _integrand(kind, wo, h, a2, eta[p])
        out[p] = total / (n * n)
