#!/usr/bin/env python3
"""Writes core/materials/sheen_ltc.npy: the microfiber sheen's fitted LTC coefficients of Zeltner,
Burley and Chiang, "Practical Multiple-Scattering Sheen Using Linearly Transformed Cosines" (2022),
as Cycles ships them (Apache-2.0), so that our sheen is Cycles' sheen value for value.

The fit is data from the paper (its reference is a volumetric fibre layer simulated by Monte Carlo,
which we do not recompute): three 32 x 32 tables over (roughness rows, cos theta columns), the LTC
matrix's a and b and the layer's albedo. Read them from a Cycles source tree:

    python tools/import_sheen_table.py path/to/cycles/src/scene/shader.tables
"""
import re
import sys

import checkout  # noqa: F401  (the checkout as package 'ovtigre')
import numpy as np

from ovtigre.core.materials import sheen

text = open(sys.argv[1]).read()
body = re.search(r"table_sheen_ltc\[(\d+)\]\s*=\s*\{(.*?)\};", text, re.S)
values = np.array([float(v.strip().rstrip("f")) for v in body.group(2).replace("\n", " ").split(",") if v.strip()])
assert len(values) == int(body.group(1)) == 3 * 32 * 32, len(values)
table = values.reshape(3, 32, 32)
np.save(sheen._TABLE_FILE, table)
print(f"wrote {sheen._TABLE_FILE} {table.shape}; albedo at normal incidence, roughness 0.5: {table[2, 15:17, -1]}")
