"""Named sampler dimensions: which pair of a path's random numbers each decision draws.

A path draws pair DIM_FILTER for its pixel offset and DIM_LENS for its lens position, then at
bounce b the three pairs from DIM_BOUNCE0 + DIMS_PER_BOUNCE b on: in this order, the light sample
(its first number also picks the light), the BSDF direction (its first number also picks the lobe)
and (Russian roulette, a lobe's own discrete choice: glass reflects or refracts). Picks reuse a
coordinate of the pair they precede, rescaled, so each light's and each lobe's samples keep the
pair's 2-D stratification. The megakernel
(core/kernel/integrator/) reads them from here. Plain constants, no numba: importing
this module stays cheap.
"""
DIM_FILTER, DIM_LENS, DIM_BOUNCE0 = 0, 1, 2
DIM_LIGHT, DIM_BSDF, DIM_RR_CHOICE = 0, 1, 2     # within a bounce
DIMS_PER_BOUNCE = 3
