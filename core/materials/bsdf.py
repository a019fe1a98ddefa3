"""A BSDF at N shading points: a weighted sum of the lobes the scene uses.

Sampling picks one lobe per point in proportion to its weight's luminance and
returns the one-sample MIS estimate over all lobes (the mixture pdf).
"""
import numpy as np

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])


class BSDF:
    def __init__(self, lobes):
        self.lobes = lobes      # name -> (Lobe, weight (N, 3))

    def _selection(self):
        lum = np.stack([w @ LUMINANCE for _, w in self.lobes.values()], axis=1)
        total = lum.sum(1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            p = np.where(total > 0, lum / np.where(total > 0, total, 1.0), 1.0 / lum.shape[1])
        return p

    def eval(self, wo, wi):
        """f*|cos| summed over lobes and the mixture pdf."""
        f = 0.0
        pdf = 0.0
        single = len(self.lobes) == 1
        p_sel = None if single else self._selection()
        for k, (lobe, w) in enumerate(self.lobes.values()):
            if lobe.is_delta:
                continue
            f = f + lobe.eval(w, wo, wi)
            lp = lobe.pdf(wo, wi)
            pdf = pdf + (lp if single else p_sel[:, k] * lp)
        return f, pdf

    def sample(self, wo, u):
        """wi, weight f*cos/pdf, pdf, is_delta."""
        items = list(self.lobes.values())
        if len(items) == 1:
            lobe, w = items[0]
            wi, weight, pdf = lobe.sample(w, wo, u)
            return wi, weight, pdf, np.full(len(wo), lobe.is_delta)
        p_sel = self._selection()
        cdf = np.cumsum(p_sel, axis=1)
        choice = np.minimum((u[:, :1] >= cdf).sum(1), len(items) - 1)
        # Reuse u[:,0] within the chosen interval so the lobe gets a fresh uniform.
        lo = np.where(choice > 0, np.take_along_axis(cdf, np.maximum(choice - 1, 0)[:, None], 1)[:, 0], 0.0)
        width = np.take_along_axis(p_sel, choice[:, None], 1)[:, 0]
        u = u.copy()
        u[:, 0] = np.clip((u[:, 0] - lo) / np.maximum(width, 1e-12), 0.0, np.nextafter(1.0, 0.0))
        wi = np.zeros_like(wo)
        delta = np.zeros(len(wo), bool)
        for k, (lobe, w) in enumerate(items):
            m = choice == k
            if m.any():
                wi[m], _, _ = lobe.sample(w[m], wo[m], u[m])
                delta[m] = lobe.is_delta
        f, pdf = self.eval(wo, wi)
        with np.errstate(invalid="ignore", divide="ignore"):
            weight = np.where(pdf[:, None] > 0, f / np.where(pdf > 0, pdf, 1.0)[:, None], 0.0)
        return wi, weight, pdf, delta
