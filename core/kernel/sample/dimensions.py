"""Named sampler dimensions: which pair of a path's random numbers each decision draws.

A path draws pair DIM_FILTER for its pixel offset and DIM_LENS for its lens position, then at
bounce b the four pairs from DIM_BOUNCE0 + DIMS_PER_BOUNCE b on: in this order, the light sample's position,
the BSDF direction, (light pick, Russian roulette) and (lobe pick, lobe choice). The megakernel
(core/kernel/integrator/) reads them from here. Plain constants, no numba: importing
this module stays cheap.
"""
DIM_FILTER, DIM_LENS, DIM_BOUNCE0 = 0, 1, 2
DIM_LIGHT_POSITION, DIM_BSDF_DIRECTION, DIM_LIGHT_PICK_RR, DIM_LOBE = 0, 1, 2, 3     # within a bounce
DIMS_PER_BOUNCE = 4
