"""The light pick run over many numbers in compiled code, for the chi^2 tests of the pick."""
import numpy as np

from ovtigre.core.kernel import jit
from ovtigre.core.kernel.light import importance


@jit.njit(cache=False, allocates=True)
def light_picks(lights, p, n, u):
    """The light importance.choose picks at p, oriented by n, for each number in u."""
    out = np.zeros(u.shape[0], np.int64)
    for i in range(u.shape[0]):
        out[i] = importance.choose(lights, p, n, u[i])[0]
    return out
