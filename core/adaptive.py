"""Adaptive sampling: Cycles' stopping rule, applied to the film's sums and sums of squares.

Cycles checks, every 16 samples once a pixel has its minimum, whether each pixel's noise is below
the threshold, and stops sampling the pixels that are. Its noise measure (kernel/film/
adaptive_sampling.h, after Dammertz et al. 2010, section 2.1) is

    error = sum_c |I_c - A_c| / (1e-4 + n(I)),   n(I) = sqrt(I) for I < 1, else I,

with I the pixel's mean, I its R+G+B, and A the mean of half of its samples. |I_c - A_c| is half
the difference of two independent half means: a normal variate of standard deviation sigma_c /
sqrt(N), whose expected magnitude is sqrt(2/pi) sigma_c / sqrt(N). Here that expectation is read
from the film's own variance of the mean instead of from a half buffer: the same measure, against
the same threshold, with less noise in the decision. As in Cycles the user's threshold is scaled
by 5, a threshold of 0 means max(0.001, 1 / samples), a minimum of 0 means
max(4, ceil(16 / threshold^0.3)) (64 at the default 0.01), and a pixel that has not converged
keeps its 3x3 neighbourhood sampling, so an isolated pixel is not stopped by chance.

Every check re-tests every pixel, so a stopped pixel next to one that becomes noisy resumes. To keep
the estimate consistent, a stopped pixel is also given the next 16 samples whenever the render has
drawn ``REVISIT`` times as many samples as it has: its count still grows without bound (at 1/16 of
the rate) as the sample count does, and renders of the usual lengths pay little for it.
"""
import math

import numpy as np

STEP = 16           # samples between checks (Cycles' adaptive_step); a power of two
THRESHOLD_SCALE = 5.0
REVISIT = 16
_SQRT_2_OVER_PI = math.sqrt(2.0 / math.pi)


def automatic_threshold(threshold, samples):
    """Cycles' effective noise threshold: 0 means max(0.001, 1 / samples)."""
    return max(0.001, 1.0 / samples) if threshold == 0.0 else float(threshold)


def automatic_min_samples(min_samples, threshold):
    """Cycles' minimum sample count: 0 means max(4, ceil(16 / threshold^0.3))."""
    if min_samples == 0:
        return max(4, math.ceil(16.0 / threshold ** 0.3))
    return max(4, int(min_samples))


def noise_error(film):
    """Cycles' per-pixel noise measure (flat, one per film pixel), expected value from the variance."""
    difference = _SQRT_2_OVER_PI * np.sqrt(film.variance_of_mean().reshape(-1, 3)).sum(axis=1)
    intensity = np.maximum(film.mean().reshape(-1, 3).sum(axis=1), 0.0)
    normalize = np.where(intensity < 1.0, np.sqrt(intensity), intensity)
    return difference / (1e-4 + normalize)


def dilate(mask, width, height):
    """``mask`` (flat, True = still sampling) grown by one pixel in x, then in y: a 3x3 box."""
    m = mask.reshape(height, width).copy()
    m[:, 1:] |= mask.reshape(height, width)[:, :-1]
    m[:, :-1] |= mask.reshape(height, width)[:, 1:]
    grown = m.copy()
    grown[1:] |= m[:-1]
    grown[:-1] |= m[1:]
    return grown.reshape(-1)


class AdaptiveSampling:
    """The schedule and the stopping rule of one render: ``threshold`` and ``min_samples`` are the
    user's settings (0 = automatic, as in Cycles), ``samples`` the render's sample count."""

    def __init__(self, threshold, min_samples, samples):
        self.threshold = automatic_threshold(threshold, samples)
        self.min_samples = automatic_min_samples(min_samples, self.threshold)
        self.samples = int(samples)
        self.active = None          # flat mask of the pixels still sampling; None before the first check

    def is_check(self, sample_count):
        """Whether the film is checked once ``sample_count`` samples have been drawn (Cycles: after
        0-based sample s with s > min_samples and s % STEP == STEP - 1)."""
        return sample_count % STEP == 0 and sample_count - 1 > self.min_samples

    def next_boundary(self, sample):
        """The first sample count after ``sample`` at which a check may change what is sampled: before
        the first check every pixel samples, so up to that check (80 samples at Cycles' default)."""
        boundary = (sample // STEP + 1) * STEP
        while self.active is None and not self.is_check(boundary):
            boundary += STEP
        return boundary

    def check(self, film):
        """Re-test every pixel of ``film``: ``active`` becomes the pixels still sampling."""
        converged = noise_error(film) < THRESHOLD_SCALE * self.threshold
        self.active = dilate(~converged, film.width, film.height)

    def pixels_to_sample(self, film, sample):
        """Flat mask of the pixels that take samples ``sample`` .. the next boundary; None = all."""
        if self.active is None:
            return None
        return self.active | (film.count * REVISIT <= sample)

    @property
    def active_count(self):
        """Pixels still sampling (all of them, -1, before the first check)."""
        return -1 if self.active is None else int(self.active.sum())

    def done(self, film):
        """True when no pixel will take another sample before the render's last one: none is active,
        and none is due a revisit before sample ``samples``."""
        if self.active is None or self.active.any():
            return False
        return not (film.count * REVISIT < self.samples).any()
