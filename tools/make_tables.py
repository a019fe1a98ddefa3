#!/usr/bin/env python3
"""Writes the microfacet tables next to core/materials/microfacet.py: the single-scatter GGX albedo
E(mu, roughness), and rough glass's albedo E(roughness, mu, F0^(1/4)) and its average, entering
and leaving (Cycles' ggx_glass_E, ggx_glass_inv_E and their E_avg). The quadratures run in the
closure kernels (core/kernel/closure/quadrature.py)."""
import checkout  # noqa: F401  (the checkout as package 'ovtigre')
import numpy as np

from ovtigre.core.kernel.closure.microfacet import glass_albedo
from ovtigre.core.materials import microfacet

table = microfacet.compute_albedo_table(n=384)
np.save(microfacet._TABLE_FILE, table)
print(f"wrote {microfacet._TABLE_FILE} {table.shape}, E(1, r=1) = {table[-1, -1]:.4f}")

e, e_avg = microfacet.compute_glass_albedo_tables(n=128, n_avg=64, m_avg=48)
np.savez(microfacet._GLASS_FILE, e=e, e_avg=e_avg)
print(f"wrote {microfacet._GLASS_FILE} E {e.shape}, E_avg {e_avg.shape}; E_avg(r=1, IOR 1.5 side) ~ "
      f"{glass_albedo(e, e_avg, 1.0, 1.0, 1.5)[1]:.4f}")

blend = microfacet.compute_fresnel_blend_table(n=96)
np.save(microfacet._BLEND_FILE, blend.astype(np.float32))
print(f"wrote {microfacet._BLEND_FILE} {blend.shape}")
