"""The Sky Texture's stored numbers (tools/import_sky_tables.py writes them): Hosek and Wilkie's XYZ
model, and the single-scattering atmosphere's spectra."""
import os
from functools import cache

import numpy as np

TABLE_FILE = os.path.join(os.path.dirname(__file__), "sky_tables.npz")


@cache
def tables():
    with np.load(TABLE_FILE) as stored:
        return {key: stored[key] for key in stored.files}
