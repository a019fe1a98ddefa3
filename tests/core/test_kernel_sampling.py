"""The sampling kernels as the megakernel calls them: scalar, from an @njit loop, with plain ints.

Each scalar kernel called per point from compiled code must give the numbers of the batch path
(the same bits), and the samplers must keep the numbers they had as numpy code,
so that a seed renders the same image before and after the port.
"""
import numpy as np
import pytest

from ovtigre.core import warp
from ovtigre.core.film import PixelFilter
from ovtigre.core.kernel.jit import njit
from ovtigre.core.kernel.math import orthonormal_basis, to_world
from ovtigre.core.kernel.sample import warp as kw
from ovtigre.core.kernel.sample.filter import filter_offset
from ovtigre.core.kernel.sample.sampler import KEPT_PAIRS, KINDS, begin_pixel, pixel_keys, sample_2d, sample_2d_pixel
from ovtigre.core.rng import Sampler

# (kind, seed, pixel key, sample index, dimension pair, (u0, u1)) from the numpy sampler before the port.
GOLDEN = [
    ("sobol", 0x0, 0, 0, 0, ("0x1.3d9826d400000p-1", "0x1.b381ddf200000p-1")),
    ("sobol", 0x5, 77, 3, 4, ("0x1.cc3ed20400000p-2", "0x1.5d2ba1ec00000p-1")),
    ("sobol", 0x3039, 4000000000, 65535, 2, ("0x1.2d10cb2400000p-1", "0x1.733c115000000p-1")),
    ("sobol", 0xffffffff, 123456, 1048576, 41, ("0x1.d0d8b49800000p-3", "0x1.5ae7350000000p-5")),
    ("random", 0x0, 0, 0, 0, ("0x1.df21572000000p-1", "0x1.1fbef28c00000p-2")),
    ("random", 0x5, 77, 3, 4, ("0x1.8a32e56200000p-1", "0x1.41775c8400000p-2")),
    ("random", 0x3039, 4000000000, 65535, 2, ("0x1.702a400800000p-2", "0x1.2acb67ac00000p-1")),
    ("random", 0xffffffff, 123456, 1048576, 41, ("0x1.1cf65cd000000p-3", "0x1.b12f09bc00000p-1")),
]


@njit(cache=False, allocates=True)
def _samples_scalar(kind, seed, dimension, pixel_key, sample_index):
    out = np.empty((len(pixel_key), 2))
    for i in range(len(pixel_key)):
        out[i, 0], out[i, 1] = sample_2d(kind, seed, pixel_key[i], sample_index[i], dimension)
    return out


@njit(cache=False, allocates=True)
def _samples_by_pixel_row(kind, seed, pixel_keys_, samples, dims, keys):
    """What the megakernel draws: pixel after pixel, each pixel's samples, each sample's pairs in ``dims``."""
    out = np.empty((len(pixel_keys_), len(samples), len(dims), 2))
    for i in range(len(pixel_keys_)):
        begin_pixel(keys, seed, pixel_keys_[i])
        for j in range(len(samples)):
            for k in range(len(dims)):
                out[i, j, k, 0], out[i, j, k, 1] = sample_2d_pixel(kind, keys, samples[j], dims[k])
    return out


@njit(cache=False, allocates=True)
def _samples_hashed(kind, seed, pixel_keys_, samples, dims):
    out = np.empty((len(pixel_keys_), len(samples), len(dims), 2))
    for i in range(len(pixel_keys_)):
        for j in range(len(samples)):
            for k in range(len(dims)):
                out[i, j, k, 0], out[i, j, k, 1] = sample_2d(kind, seed, pixel_keys_[i], samples[j], dims[k])
    return out


@pytest.mark.parametrize("kind", list(KINDS))
def test_a_pixels_kept_keys_give_the_numbers_of_the_hash(kind):
    """The keys a pixel's row keeps (begin_pixel, sample_2d_pixel) give the bits of sample_2d, for pairs
    drawn first, again and in any order, beyond KEPT_PAIRS, and from a row a pixel before had filled."""
    rng = np.random.default_rng(7)
    pixels = np.array([5, 5, 6, 1 << 33, 0])                  # a pixel again, after another
    samples = np.array([0, 1, 17, 3, 1 << 31])
    dims = np.array([4, 0, 4, KEPT_PAIRS - 1, KEPT_PAIRS, KEPT_PAIRS + 9, 1, *rng.integers(0, KEPT_PAIRS, 8)])
    kept = _samples_by_pixel_row(KINDS[kind], 0x5EED, pixels, samples, dims, pixel_keys())
    assert np.array_equal(kept, _samples_hashed(KINDS[kind], 0x5EED, pixels, samples, dims))


@pytest.mark.parametrize("kind,seed,pixel,sample,dim,expected", GOLDEN)
def test_samplers_keep_the_numbers_of_the_numpy_port(kind, seed, pixel, sample, dim, expected):
    u = Sampler(seed, kind).get2d(dim, np.array([pixel], np.uint32), np.array([sample], np.uint32))[0]
    assert (float(u[0]).hex(), float(u[1]).hex()) == expected


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("dim", [0, 1, 5, 37])
def test_scalar_sampler_in_a_loop_is_the_batch(kind, dim):
    """int64 keys from compiled code (a megakernel's pixel index, beyond 2^32 too) give the bits
    of Sampler.get2d on the same keys as uint32."""
    rng = np.random.default_rng(dim)
    n = 4096
    pixel = rng.integers(0, 1 << 34, n)
    sample = np.concatenate([np.arange(n // 2), rng.integers(0, 1 << 32, n - n // 2)])
    seed = 0xDEADBEEF
    scalar = _samples_scalar(KINDS[kind], seed, dim, pixel, sample)
    batch = Sampler(seed, kind).get2d(dim, pixel.astype(np.uint32), sample.astype(np.uint32))
    assert np.array_equal(scalar, batch)
    assert ((batch >= 0) & (batch < 1)).all()


@njit(cache=False, allocates=True)
def _warps_scalar(u, one_minus_cos_max, n, blades, rotation):
    m = len(u)
    disk, polygon, bary = np.empty((m, 2)), np.empty((m, 2)), np.empty((m, 2))
    cosine, sphere, cone, world = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
    t_all, b_all, pdfs = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 2))
    for i in range(m):
        u0, u1 = u[i, 0], u[i, 1]
        disk[i, 0], disk[i, 1] = kw.concentric_disk(u0, u1)
        polygon[i, 0], polygon[i, 1] = kw.regular_polygon(u0, u1, blades, rotation)
        bary[i, 0], bary[i, 1] = kw.uniform_triangle(u0, u1)
        c = kw.cosine_hemisphere(u0, u1)
        cosine[i, 0], cosine[i, 1], cosine[i, 2] = c
        sphere[i, 0], sphere[i, 1], sphere[i, 2] = kw.uniform_sphere(u0, u1)
        cone[i, 0], cone[i, 1], cone[i, 2] = kw.uniform_cone(u0, u1, one_minus_cos_max[i])
        ni = (n[i, 0], n[i, 1], n[i, 2])
        t, b = orthonormal_basis(ni)
        t_all[i, 0], t_all[i, 1], t_all[i, 2] = t
        b_all[i, 0], b_all[i, 1], b_all[i, 2] = b
        world[i, 0], world[i, 1], world[i, 2] = to_world(c, t, b, ni)
        pdfs[i, 0] = kw.cosine_hemisphere_pdf(c[2])
        pdfs[i, 1] = kw.uniform_cone_pdf(one_minus_cos_max[i])
    return disk, polygon, bary, cosine, sphere, cone, t_all, b_all, world, pdfs


def test_scalar_warps_in_a_loop_are_the_batch():
    rng = np.random.default_rng(3)
    m = 20000
    u = rng.random((m, 2))
    u[:4] = [(0.5, 0.5), (0.5, 0.9), (0.1, 0.5), (0.0, 0.0)]       # the disk's centre and axes
    cos_max = 1.0 - rng.random(m) * 10.0 ** rng.uniform(-12, 0, m)
    omc = 1.0 - cos_max                 # what the batch computes from cos_max
    n = rng.normal(size=(m, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    n[:2] = [(0, 0, 1.0), (0, 0, -1.0)]
    blades, rotation = 6, 0.3
    disk, polygon, bary, cosine, sphere, cone, t, b, world, pdfs = _warps_scalar(u, omc, n, blades, rotation)
    assert np.array_equal(disk, warp.concentric_disk(u))
    assert np.array_equal(polygon, warp.regular_polygon(u, blades, rotation))
    assert np.array_equal(bary, np.stack(warp.uniform_triangle(u), -1))
    assert np.array_equal(cosine, warp.cosine_hemisphere(u))
    assert np.array_equal(sphere, warp.uniform_sphere(u))
    assert np.array_equal(cone, warp.uniform_cone(u, cos_max))
    t_batch, b_batch = warp.orthonormal_basis(n)
    assert np.array_equal(t, t_batch) and np.array_equal(b, b_batch)
    assert np.array_equal(world, warp.to_world(cosine, n))
    assert np.array_equal(pdfs[:, 0], warp.cosine_hemisphere_pdf(cosine[:, 2]))
    assert np.array_equal(pdfs[:, 1], warp.uniform_cone_pdf(omc))
    assert warp.UNIFORM_SPHERE_PDF == kw.UNIFORM_SPHERE_PDF
    # The frames are orthonormal and right-handed, so to_world keeps lengths.
    assert np.allclose(np.cross(t, b), n, atol=1e-12)
    assert np.allclose(np.linalg.norm(world, axis=1), 1.0, atol=1e-12)


@njit(cache=False, allocates=True)
def _filter_scalar(u, table):
    out = np.empty_like(u)
    for i in range(len(u)):
        out[i, 0] = filter_offset(u[i, 0], table)
        out[i, 1] = filter_offset(u[i, 1], table)
    return out


@pytest.mark.parametrize("guide_size", [256, None])
@pytest.mark.parametrize("filter_type,width", [("BOX", 1.0), ("GAUSSIAN", 1.5), ("BLACKMAN_HARRIS", 2.0)])
def test_scalar_filter_in_a_loop_is_the_batch_and_inverts_the_table(filter_type, width, guide_size):
    """Between the inverse table's end cells the offsets are its linear interpolation in u; in the end
    cells, np.interp's inverse of the tabulated CDF to the bit, whatever the guide's size (None: the
    default); either way the CDF at the offset is u within the tables' resolution."""
    f = PixelFilter(filter_type, width, **({} if guide_size is None else {"guide_size": guide_size}))
    g, n = len(f.table[3]) - 1, len(f.inverse) - 1
    rng = np.random.default_rng(1)
    u = rng.random((40000, 2))
    u[:6] = [(0.0, f.cdf[1]), (f.cdf[2048], f.cdf[-2]), (np.nextafter(1.0, 0.0), 0.5), (1 / g, (g - 1) / g),
             (np.nextafter(1 / g, 0.0), np.nextafter(0.5, 1.0)),         # the guide's step boundaries
             (1 / n, np.nextafter((n - 1) / n, 0.0))]                   # the inverse table's inner edges
    u[6:2006] = rng.random((2000, 2)) / n                                # its first cell
    scalar = _filter_scalar(u, f.table)
    assert np.array_equal(scalar, f.sample(u))
    t = u * n
    inner = (t >= 1.0) & (t < n - 1)
    i = np.floor(t[inner]).astype(np.int64)
    assert np.array_equal(scalar[inner], f.inverse[i] + (t[inner] - i) * (f.inverse[i + 1] - f.inverse[i]))
    assert np.array_equal(scalar[~inner], np.interp(u[~inner], f.cdf, f.x))
    assert (~inner).sum() > 2000 and inner.sum() > 70000
    assert np.abs(scalar).max() <= f.x[-1]
    # The inner cells' straight lines in u stay within a step of the CDF table's own inverse: the
    # density it tabulates changes little over one cell.
    assert np.abs(np.interp(scalar[inner], f.x, f.cdf) - u[inner]).max() < 1.0 / n
