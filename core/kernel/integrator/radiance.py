"""What a path gathers: its radiance and, with bounce passes K >= 0, its Neumann terms, and with
light groups the share each group's emitters gave. Row 0 of ``L`` is the radiance, row 1 + i the
light that scattered i times (the last bounce row everything beyond K), then one row per light
group (params.F_LIGHT_GROUPS of them). Every contribution passes Cycles' sample clamp first, and
the MIS weights of emission live here."""
from ..jit import njit
from .params import F_CLAMP_DIRECT, F_CLAMP_INDIRECT, F_LIGHT_GROUPS, I_USE_BSDF_EMISSION, I_USE_NEE


@njit(inline="always")
def power_heuristic(a, b):
    a2, b2 = a * a, b * b
    return a2 / (a2 + b2) if a2 + b2 > 0.0 else 0.0


@njit(inline="always")
def emission_weight(iopt, prev_pdf, prev_delta, light_pdf):
    """MIS weight of emission that a BSDF-sampled ray reaches."""
    if iopt[I_USE_NEE] == 0:
        return 1.0
    if prev_delta:
        return 1.0
    if iopt[I_USE_BSDF_EMISSION] == 0:
        return 0.0
    return power_heuristic(prev_pdf, light_pdf)


@njit(inline="always")
def clamp_scale(fopt, c, scatterings):
    """Cycles' clamp as a factor: light that scattered at most once is direct, the rest indirect; the
    mean of |RGB| is capped at the setting (0: off)."""
    limit = fopt[F_CLAMP_DIRECT] if scatterings <= 1 else fopt[F_CLAMP_INDIRECT]
    if limit <= 0.0:
        return 1.0
    level = (abs(c[0]) + abs(c[1]) + abs(c[2])) / 3.0
    return limit / level if level > limit else 1.0


@njit
def add(L, fopt, c, scatterings, group):
    """Add contribution c, which scattered ``scatterings`` times, from an emitter of light group
    ``group`` (-1: none)."""
    groups = int(fopt[F_LIGHT_GROUPS])
    k = L.shape[0] - 1 - groups  # bounce rows (K + 2), or 0
    s = clamp_scale(fopt, c, scatterings)
    c = (c[0] * s, c[1] * s, c[2] * s)
    L[0, 0] += c[0]
    L[0, 1] += c[1]
    L[0, 2] += c[2]
    if k > 0:
        row = 1 + min(scatterings, k - 1)
        L[row, 0] += c[0]
        L[row, 1] += c[1]
        L[row, 2] += c[2]
    if 0 <= group < groups:
        row = 1 + k + group
        L[row, 0] += c[0]
        L[row, 1] += c[1]
        L[row, 2] += c[2]


@njit
def add_terms(L, fopt, beta, terms, first, scatterings):
    """Add beta times a radiance given as its Neumann terms (``terms`` (K+2) x 3 flat, term n scattered
    first + n times) or, without bounce passes, as one radiance (3 values). The clamp sees the whole.
    A radiance cache keeps no light groups: this light is in none."""
    k = L.shape[0] - 1 - int(fopt[F_LIGHT_GROUPS])
    n = terms.shape[0] // 3
    total = (0.0, 0.0, 0.0)
    for i in range(n):
        total = (total[0] + terms[3 * i], total[1] + terms[3 * i + 1], total[2] + terms[3 * i + 2])
    total = (beta[0] * total[0], beta[1] * total[1], beta[2] * total[2])
    s = clamp_scale(fopt, total, scatterings)
    L[0, 0] += total[0] * s
    L[0, 1] += total[1] * s
    L[0, 2] += total[2] * s
    if k > 0:
        for i in range(n):
            row = 1 + min(first + i, k - 1)
            L[row, 0] += beta[0] * terms[3 * i] * s
            L[row, 1] += beta[1] * terms[3 * i + 1] * s
            L[row, 2] += beta[2] * terms[3 * i + 2] * s
