#!/usr/bin/env python3
"""Writes core/shader/sky_tables.npz: the measured and fitted numbers Blender's Sky Texture is built
from, so that our skies are Cycles' value for value. Data only:

* Hosek and Wilkie's (2012) XYZ model: for each of X, Y, Z, albedo 0 and 1, turbidity 1..10, the six
  Bezier control points (over solar elevation^(1/3)) of the nine sky-dome coefficients and of the
  zenith radiance;
* the single-scattering (Nishita) atmosphere's spectra at 21 wavelengths, 380..780 nm: the sun's
  irradiance at the top of the atmosphere, Rayleigh's scattering and ozone's absorption
  coefficients, and the CIE 1931 colour-matching functions it integrates them against.

Read them from Blender's sky library (Apache-2.0 / its authors' licence for the data):

    python tools/import_sky_tables.py path/to/cycles/third_party/sky/source
"""
import os
import re
import sys

import checkout  # noqa: F401  (the checkout as package 'ovtigre')
import numpy as np

from ovtigre.core.shader import sky_tables

NUMBER = r"[-+]?\d*\.?\d+(?:[eE][-+]?\d+)?"


def _array(text, name):
    body = re.search(rf"\b{name}\[\]\s*(?:\[\d+\])?\s*=\s*\{{(.*?)\}};", text, re.S)
    if body is None:
        raise SystemExit(f"{name} not found")
    cleaned = re.sub(r"//[^\n]*", "", body.group(1))
    return np.array([float(v) for v in re.findall(NUMBER + r"(?=f?\s*[,}\s])", cleaned + " ")])


source = sys.argv[1]
hosek = open(os.path.join(source, "sky_hosek_data.h")).read()
single = open(os.path.join(source, "sky_single_scattering.cpp")).read()

configs = np.stack([_array(hosek, f"datasetXYZ{c}") for c in (1, 2, 3)]).reshape(3, 2, 10, 6, 9)
radiances = np.stack([_array(hosek, f"datasetXYZRad{c}") for c in (1, 2, 3)]).reshape(3, 2, 10, 6)
tables = {
    "hosek_configs": configs,
    "hosek_radiances": radiances,
    "nishita_irradiance": _array(single, "IRRADIANCE"),
    "nishita_rayleigh": _array(single, "RAYLEIGH_COEFF"),
    "nishita_ozone": _array(single, "OZONE_COEFF"),
    "nishita_cmf": _array(single, "CMF_XYZ").reshape(21, 3),
}
for key in ("nishita_irradiance", "nishita_rayleigh", "nishita_ozone"):
    assert tables[key].shape == (21,), (key, tables[key].shape)
np.savez_compressed(sky_tables.TABLE_FILE, **tables)
print(f"wrote {sky_tables.TABLE_FILE}: " + ", ".join(f"{k} {v.shape}" for k, v in tables.items()))
