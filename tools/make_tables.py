#!/usr/bin/env python3
"""Writes core/materials/ggx_albedo.npy: the single-scatter GGX albedo E(mu, roughness) table."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
import checkout_path  # noqa: E402,F401
import numpy as np  # noqa: E402

from ovtigre.core.materials import microfacet  # noqa: E402

table = microfacet.compute_albedo_table(n=96)
np.save(microfacet._TABLE_FILE, table)
print(f"wrote {microfacet._TABLE_FILE} {table.shape}, E(1, r=1) = {table[-1, -1]:.4f}")
