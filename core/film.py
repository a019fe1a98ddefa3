"""The film: filter importance sampling, per-pixel accumulation, EXR output.

Pixel (x, y) covers [x, x+1) x [y, y+1) with y = 0 the bottom row, Blender's
order. Each sample is drawn from the pixel filter and lands whole in its pixel
(filter importance sampling), so a pixel is a plain mean and its variance is
estimated from the sum of squares. The megakernel's film stage
(kernel/integrator/film.py) adds samples to the sums held here. Sums are
float64, so two films with different seeds merge exactly.

With bounce passes on (K >= 0) the film also keeps, per pixel, the sum of the
light that scattered exactly i times, i = 0..K, and of the rest: the terms of
the Neumann series L = sum_i T^i Le. They are summed from the same samples as
the combined image, so they add up to it up to float rounding. With light groups
it keeps, per group, the light its emitters gave (Cycles' Combined_<group>
passes): groups that hold every emitter add up to the image the same way.
"""
import math

import numpy as np

from .settings import FILTER_TYPES

_BH = (0.35875, 0.48829, 0.14128, 0.01168)
# Cycles (scene/film.cpp, filter_table) scales the user's width w to the filter's support, which
# spans [-support/2, support/2]: a box is w wide, Blackman-Harris 2w, a Gaussian 3w (sigma w/4).
_SUPPORT_SCALE = {"BOX": 1.0, "GAUSSIAN": 3.0, "BLACKMAN_HARRIS": 2.0}
_GAUSS_EDGE = 3.0 * math.sqrt(2.0)      # Cycles' Gaussian is exp(-z^2), z = 6 sqrt(2) x / support
_erf = np.vectorize(math.erf, otypes=[float])


def blackman_harris(x, width):
    """Cycles' Blackman-Harris window: support [-width, width] for filter width ``width``."""
    v = 2.0 * np.pi * (x / (2.0 * width) + 0.5)
    return _BH[0] - _BH[1] * np.cos(v) + _BH[2] * np.cos(2 * v) - _BH[3] * np.cos(3 * v)


def filter_support(filter_type, width):
    """Full width of the filter's support in pixels (offsets lie in [-support/2, support/2])."""
    return _SUPPORT_SCALE[filter_type] * float(width)


def filter_weight(filter_type, x, width):
    """Cycles' unnormalised filter profile at offset ``x`` (pixels); 0 outside the support."""
    x = np.asarray(x, float)
    s = filter_support(filter_type, width)
    if filter_type == "BOX":
        w = np.ones_like(x)
    elif filter_type == "GAUSSIAN":
        w = np.exp(-(2.0 * _GAUSS_EDGE * x / s) ** 2)
    else:
        w = blackman_harris(x, width)
    return np.where(np.abs(x) <= 0.5 * s, w, 0.0)


def filter_cdf(filter_type, x, width):
    """The filter's normalised CDF at offset ``x``, in closed form."""
    t = np.clip(np.asarray(x, float) / filter_support(filter_type, width) + 0.5, 0.0, 1.0)
    if filter_type == "BOX":
        return t
    if filter_type == "GAUSSIAN":
        return 0.5 * (1.0 + _erf(_GAUSS_EDGE * (2.0 * t - 1.0)) / math.erf(_GAUSS_EDGE))
    v = 2.0 * np.pi * t
    return (_BH[0] * v - _BH[1] * np.sin(v) + _BH[2] / 2 * np.sin(2 * v) - _BH[3] / 3 * np.sin(3 * v)) / (
        2.0 * np.pi * _BH[0])


class PixelFilter:
    """Cycles' pixel filter, separable as Cycles' table: x and y offsets are drawn independently
    from the 1D filter by inverting its closed-form CDF, tabulated finely. Kernels take ``table``:
    the inverse CDF at equal steps of u, and ``cdf`` at the offsets ``x`` with its search guide for
    the inverse's two end cells, to ``kernel.sample.filter.filter_offset``."""

    def __init__(self, filter_type, width, table_size=4097, guide_size=4096, inverse_size=2049):
        if filter_type not in FILTER_TYPES:
            raise ValueError(f"filter_type must be one of {FILTER_TYPES}, not {filter_type!r}")
        if not width > 0:
            raise ValueError("filter width must be positive")
        self.filter_type, self.width = filter_type, float(width)
        half = 0.5 * filter_support(filter_type, width)
        self.x = np.linspace(-half, half, table_size)
        self.cdf = filter_cdf(filter_type, self.x, width)
        steps = np.arange(guide_size + 1) / guide_size
        guide = np.clip(np.searchsorted(self.cdf, steps, side="right") - 1, 0, table_size - 2)
        self.inverse = np.interp(np.linspace(0.0, 1.0, inverse_size), self.cdf, self.x)
        self.table = (self.inverse, self.cdf, self.x, guide.astype(np.int64))

    def sample(self, u):
        """Offsets from the pixel centre, shape (N, 2), for u of shape (N, 2) (any shape, elementwise)."""
        from .kernel.sample.filter import filter_sample_batch  # numba loads at the first render
        u = np.asarray(u, dtype=np.float64)
        out = np.empty(u.shape)
        filter_sample_batch(np.ascontiguousarray(u).reshape(-1), self.table, out.reshape(-1))
        return out


def bounce_pass_names(k):
    """Blender pass names of the Neumann terms 0..K and the remainder."""
    return [f"Bounce {i}" for i in range(k + 1)] + [f"Bounce >{k}"]


def light_group_pass_name(group):
    """Cycles' pass name of a light group."""
    return f"Combined_{group}"


class Film:
    AOVS = {"depth": 1, "normal": 3, "albedo": 3}

    def __init__(self, width, height, bounce_passes=-1, light_groups=()):
        self.width, self.height = int(width), int(height)
        n = self.width * self.height
        self.bounce_passes = int(bounce_passes)
        self.light_groups = tuple(light_groups)
        # The split passes' sums: the bounce terms (K + 2 rows, where on), then one row per light group.
        self._bounce_rows = self.bounce_passes + 2 if self.bounce_passes >= 0 else 0
        rows = self._bounce_rows + len(self.light_groups)
        self.pass_sum = np.zeros((rows, n, 3)) if rows else None
        self.sum = np.zeros((n, 3))
        self.sum_sq = np.zeros((n, 3))
        self.count = np.zeros(n)
        self.aov_sum = {k: np.zeros((n, c)) for k, c in self.AOVS.items()}
        self.aov_count = np.zeros(n)
        self.alpha_sum = np.zeros(n)    # samples whose camera ray met the scene (Film > Transparent)
        self.nonfinite_samples = 0      # samples that needed the finite guard; 0 in a healthy render
        self.negative_samples = 0       # samples with a negative component; 0 in a healthy render

    @property
    def pixel_count(self):
        return self.width * self.height

    def merge(self, other):
        """Add another film's samples (e.g. rendered with another seed)."""
        if (other.width, other.height) != (self.width, self.height):
            raise ValueError("films of different sizes cannot be merged")
        self.sum += other.sum
        self.sum_sq += other.sum_sq
        self.count += other.count
        for k in self.aov_sum:
            self.aov_sum[k] += other.aov_sum[k]
        self.aov_count += other.aov_count
        self.alpha_sum += other.alpha_sum
        if (other.bounce_passes, other.light_groups) != (self.bounce_passes, self.light_groups):
            raise ValueError("films with different bounce passes or light groups cannot be merged")
        if self.pass_sum is not None:
            self.pass_sum += other.pass_sum
        self.nonfinite_samples += other.nonfinite_samples
        self.negative_samples += other.negative_samples
        return self

    def _image(self, flat):
        return flat.reshape(self.height, self.width, -1)

    def mean(self):
        """(H, W, 3) radiance, bottom row first."""
        with np.errstate(invalid="ignore", divide="ignore"):
            m = self.sum / np.maximum(self.count, 1)[:, None]
        return self._image(m)

    def rgba(self):
        """(H, W, 4): the mean radiance and the alpha, bottom row first."""
        return np.concatenate([self.mean(), self.alpha()[..., None]], axis=-1)

    def bounce(self, i):
        """(H, W, 3) mean of Neumann term i (i = K+1 is everything beyond K)."""
        return self._image(self.pass_sum[i] / np.maximum(self.count, 1)[:, None])

    def light_group(self, g):
        """(H, W, 3) mean of the light that light group g's emitters gave."""
        return self._image(self.pass_sum[self._bounce_rows + g] / np.maximum(self.count, 1)[:, None])

    def split_passes(self):
        """{Blender pass name: (H, W, 3) mean} of the bounce passes and the light groups."""
        out = {}
        if self.bounce_passes >= 0:
            out.update({name: self.bounce(i) for i, name in enumerate(bounce_pass_names(self.bounce_passes))})
        out.update({light_group_pass_name(g): self.light_group(i) for i, g in enumerate(self.light_groups)})
        return out

    def variance_of_mean(self):
        """Per-pixel variance of the mean estimate, (H, W, 3)."""
        n = np.maximum(self.count, 2)[:, None]
        mean = self.sum / n
        var = np.maximum(self.sum_sq / n - mean ** 2, 0.0) * n / (n - 1)
        return self._image(var / n)

    def alpha(self):
        """(H, W) coverage: 1 where every sample's camera ray met the scene; 1 without Film > Transparent."""
        return self._image(self.alpha_sum / np.maximum(self.count, 1))[..., 0]

    def aov(self, name):
        a = self.aov_sum[name] / np.maximum(self.aov_count, 1)[:, None]
        if name == "normal":
            length = np.linalg.norm(a, axis=1, keepdims=True)
            a = np.where(length > 0, a / np.where(length > 0, length, 1.0), 0.0)
        return self._image(a)

    @property
    def samples_per_pixel(self):
        return float(self.count.mean()) if self.pixel_count else 0.0

    def write_exr(self, path):
        """Multi-layer EXR: RGBA (alpha: Film > Transparent's coverage, 1 without it), variance, depth,
        normal, albedo and any bounce and light group passes (top row first)."""
        import OpenEXR

        def top_first(img):
            return np.ascontiguousarray(img[::-1].astype(np.float32))

        rgba = top_first(self.rgba())
        channels = {"RGBA": rgba,
                    "variance.RGB": top_first(self.variance_of_mean()),
                    "depth.Z": top_first(self.aov("depth"))[..., 0],
                    "normal.XYZ": top_first(self.aov("normal")),
                    "albedo.RGB": top_first(self.aov("albedo"))}
        for name, image in self.split_passes().items():
            channels[f"{name}.RGB"] = top_first(image)
        header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
        with OpenEXR.File(header, channels) as f:
            f.write(str(path))

