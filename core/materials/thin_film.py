"""Thin-film interference's colour table (closure/thin_film.py): the colour-matching functions'
Fourier transforms (tools/import_thin_film_table.py) taken from XYZ to linear Rec.709 (both steps
are linear, so the matrix applies to the transforms) and scaled so that each channel's DC term is 1:
a flat spectrum of reflectance R gives R in every channel. (6, 512): R, G, B real parts, then
imaginary parts."""
from functools import cache
from pathlib import Path

import numpy as np

from ..colorimetry import XYZ_TO_REC709

_TABLE_FILE = Path(__file__).with_name("thin_film_cmf.npy")


@cache
def colour_table():
    xyz = np.load(_TABLE_FILE)
    m = np.array(XYZ_TO_REC709)
    real, imag = xyz[:, :3] @ m.T, xyz[:, 3:] @ m.T
    dc = real[0]
    return np.ascontiguousarray(np.concatenate([real / dc, imag / dc], axis=1).T, np.float64)
