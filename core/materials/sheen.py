"""The microfiber sheen's LTC table (closure/sheen.py): (a, b, albedo) over roughness rows and
cos theta columns, 32 x 32 each, on uniform grids over [0, 1] (Zeltner et al. 2022's fit,
written by tools/import_sheen_table.py)."""
from functools import cache
from pathlib import Path

import numpy as np

_TABLE_FILE = Path(__file__).with_name("sheen_ltc.npy")


@cache
def ltc_table():
    return np.ascontiguousarray(np.load(_TABLE_FILE), np.float64)
