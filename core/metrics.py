"""Image comparison: relMSE, block z-tests against a reference, verdicts.

Used by the tests, the benchmark and the compare command alike. Images are
(H, W, 3) float arrays; variances are variances of the per-pixel mean.
"""
from dataclasses import dataclass

import numpy as np


def relmse(x, ref, eps=0.01):
    """mean((x - ref)^2 / (ref^2 + eps))."""
    x, ref = np.asarray(x, np.float64), np.asarray(ref, np.float64)
    return float(np.mean((x - ref) ** 2 / (ref ** 2 + eps)))


def block_sum(img, b):
    h, w = img.shape[:2]
    h2, w2 = h - h % b, w - w % b
    return img[:h2, :w2].reshape(h2 // b, b, w2 // b, b, -1).sum(axis=(1, 3))


def block_means(img, b=4):
    return block_sum(img, b) / (b * b)


def block_var(var_img, b=4):
    """Variance of a block mean from per-pixel variances (pixels independent)."""
    return block_sum(var_img, b) / (b * b) ** 2


@dataclass
class BlockTest:
    z: np.ndarray             # (Bh, Bw, 3)
    pass_fraction: float      # blocks whose channels are all within k sigma
    mean_ratio: np.ndarray    # image mean / reference mean, per channel
    k: float
    worst_block: tuple        # (by, bx, channel) of the largest |z|

    def passed(self, min_fraction=0.99, mean_tolerance=0.015):
        return bool(self.pass_fraction >= min_fraction and np.all(np.abs(self.mean_ratio - 1) <= mean_tolerance))

    def __str__(self):
        return (f"{100 * self.pass_fraction:.2f}% of blocks within {self.k:g} sigma; "
                f"mean ratio {np.array2string(self.mean_ratio, precision=4)}; "
                f"worst |z| {np.abs(self.z).max():.2f} at block {self.worst_block}")


def block_ztest(img, var, ref, ref_var=None, b=4, k=4.0, rel_floor=1e-4, image_floor=1e-3):
    """z = (block mean - reference block mean) / sqrt(var + ref_var + floors), per channel.

    Two floors stand in for what sample variances cannot see:
    * ``rel_floor`` x the block's value: the rounding of a float32 accumulation of a few
      thousand samples (Cycles' render buffers); noise-free pixels such as a constant
      background differ by that much with no sample variance;
    * ``image_floor`` x the image's mean: a block where every sample of one engine is
      exactly 0 (light found by no path at this spp) has a variance estimate of 0, so
      differences below 0.1% of the image's mean are not resolved.
    """
    m, r = block_means(img, b), block_means(ref, b)
    v = block_var(var, b)
    if ref_var is not None:
        v = v + block_var(ref_var, b)
    image_mean = np.abs(ref).reshape(-1, ref.shape[-1]).mean(axis=0)
    v = v + (rel_floor * np.abs(r)) ** 2 + (image_floor * image_mean) ** 2
    z = (m - r) / np.sqrt(np.maximum(v, 1e-30))
    within = (np.abs(z) <= k).all(axis=-1)
    c = ref.shape[-1]
    ratio = img.reshape(-1, c).mean(0) / np.maximum(ref.reshape(-1, c).mean(0), 1e-300)
    worst = np.unravel_index(np.argmax(np.abs(z)), z.shape)
    return BlockTest(z, float(within.mean()), ratio, k, tuple(int(i) for i in worst))


def two_seed_variance(a, b):
    """Per-pixel variance of the mean of two independent renders, from their difference."""
    return (np.asarray(a) - np.asarray(b)) ** 2 / 4.0
