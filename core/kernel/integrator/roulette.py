"""Russian roulette, as Cycles plays it: at a surface hit, before the surface shades, the path goes on
with probability min(sqrt(max throughput), 1) and its throughput is divided by that. The hit's own
emission (and holdout) is counted before the roulette, at the undivided throughput, and a ray that
leaves the scene is never ended by it, so the world, and a lamp a ray finds, always count in full.
Ending the ray where it leaves a vertex instead would throw away what escapes: on a studio scene a
dark glossy card's reflection of the world through the floor had up to 85x Cycles' variance.

The roulette starts at vertex I_RR_MIN (Cycles: Min Light Bounces + 2, the hit after the second
scattering). A hit the path reached through a transparent surface is not played for: a pass does not
scatter, and ending paths there would add noise to what is seen through leaves and cards for little
saved work (Cycles plays there too, from the second transparent bounce).
"""
import math

from ..jit import njit
from ..math import max3
from .params import I_RR_MIN
from .path_state import THROUGHPUT_EMISSION, get3


@njit(inline="always")
def continuation_probability(s, iopt, bounce, passed):
    """The chance the path goes on at this hit (vertex ``bounce``; ``passed``: the ray came through a
    transparent surface)."""
    if passed or bounce < iopt[I_RR_MIN]:
        return 1.0
    return min(math.sqrt(max3(get3(s, THROUGHPUT_EMISSION))), 1.0)
