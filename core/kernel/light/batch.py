"""Batch kernels: the scalar light kernels over N points, outputs preallocated by the caller
(core/lights.py, for radiosity's lamp term and tests); ``n`` holds each point's orientation for the
light pick (light/importance.py), rows of zeros for none. Serial loops: a light sample costs ~0.1-0.2
us, and prange adds seconds of cold compile (parfors); each point is independent, so a parallel
loop stays possible without changing results."""
from ..jit import njit
from ..math import load3, store3
from . import pick
from .layout import PRIM_AREA, PRIM_PROB


@njit(nogil=True)
def sample_batch(lights, p, n, u, wi, dist, point, normal, Le, pdf, delta):
    for i in range(p.shape[0]):
        s = pick.sample(lights, load3(p, i), load3(n, i), u[i, 0], u[i, 1])
        store3(wi, i, s[0])
        dist[i] = s[1]
        store3(point, i, s[2])
        store3(normal, i, s[3])
        store3(Le, i, s[4])
        pdf[i] = s[5]
        delta[i] = s[6]


@njit(nogil=True)
def hit_batch(lights, which, o, n, d, tmax, Le, pdf):
    """Term j of ray i: analytic light which[j] met by ray i before tmax[i]."""
    for i in range(o.shape[0]):
        oi, ni, di = load3(o, i), load3(n, i), load3(d, i)
        for j in range(which.shape[0]):
            e, pdf[j, i], _ = pick.hit(lights, which[j], oi, ni, di, 0.0, tmax[i])
            Le[j, i, 0], Le[j, i, 1], Le[j, i, 2] = e


@njit(nogil=True)
def escaped_batch(lights, which, o, n, d, Le, pdf):
    """Term j of ray i: sun disc which[j] seen along d[i] from o[i]."""
    for i in range(d.shape[0]):
        oi, ni, di = load3(o, i), load3(n, i), load3(d, i)
        for j in range(which.shape[0]):
            e, pdf[j, i] = pick.escaped(lights, which[j], oi, ni, di)
            Le[j, i, 0], Le[j, i, 1], Le[j, i, 2] = e


@njit(nogil=True)
def triangle_pdf_batch(lights, prim, o, n, t, d, ng, pdf):
    for i in range(prim.shape[0]):
        k = prim[i]
        pdf[i] = pick.triangle_pdf(lights, load3(o, i), load3(n, i), lights.prims[k, PRIM_PROB],
                                   lights.prims[k, PRIM_AREA], t[i], load3(d, i), load3(ng, i))


@njit(nogil=True)
def world_pdf_batch(lights, o, n, d, pdf):
    for i in range(d.shape[0]):
        pdf[i] = pick.world_pdf(lights, load3(o, i), load3(n, i), load3(d, i))
