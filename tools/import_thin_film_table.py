#!/usr/bin/env python3
"""Writes core/materials/thin_film_cmf.npy: the Fourier transforms of the CIE 1931 2-degree XYZ
colour-matching functions, resampled over frequency, that thin-film interference integrates its
Airy sum against (Belcour and Barla 2017, section 4), as Cycles ships them (Apache-2.0), so that our
iridescence is Cycles' value for value.

512 rows over optical path differences 0 to 60000 / (2 pi) nm, each X, Y, Z real parts then X, Y, Z
imaginary parts (core/materials/thin_film.py takes them to the working colour space). The numbers
are data: the standard's table through a cubic spline and an FFT. Read them from a Cycles source tree:

    python tools/import_thin_film_table.py path/to/cycles/src/scene/shader.tables
"""
import re
import sys

import checkout  # noqa: F401  (the checkout as package 'ovtigre')
import numpy as np

from ovtigre.core.materials import thin_film

text = open(sys.argv[1]).read()
body = re.search(r"table_thin_film_cmf\[(\d+)\]\[6\]\s*=\s*\{(.*?)\};", text, re.S)
values = [float(v.strip().rstrip("f")) for v in re.sub(r"[{}]", " ", body.group(2)).split(",") if v.strip()]
table = np.array(values).reshape(int(body.group(1)), 6)
assert table.shape == (512, 6), table.shape
np.save(thin_film._TABLE_FILE, table)
print(f"wrote {thin_film._TABLE_FILE} {table.shape}; DC term (X, Y, Z): {table[0, :3]}")
