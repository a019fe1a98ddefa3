"""Colour-space constants shared by the kernels and the host (plain Python: importing it does not
import numba)."""

# CIE XYZ (D65) to linear Rec.709, the IEC 61966-2-1 matrix.
XYZ_TO_REC709 = ((3.2409699, -1.5373832, -0.4986108), (-0.9692436, 1.8759675, 0.0415551),
                 (0.0556301, -0.2039770, 1.0569715))
