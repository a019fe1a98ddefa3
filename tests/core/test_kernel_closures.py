"""The closure kernels called one shading point at a time from compiled code (as the megakernel
does) give what the batch path gives, bit for bit."""
import numpy as np

from ovtigre.core.kernel.closure.bsdf import FLAT, bsdf_at, bsdf_eval, bsdf_eval_lobes, bsdf_sample, material_albedo
from ovtigre.core.kernel.closure.layout import CONDUCTOR, GLASS
from ovtigre.core.kernel.jit import njit
from ovtigre.core.materials import Material, MaterialTable

MATERIALS = [
    Material("Diffuse", diffuse=(0.7, 0.5, 0.3)),
    Material("Principled", diffuse=(0.6, 0.6, 0.6),
             lobes={"specular": {"weight": (1, 1, 1), "roughness": 0.4, "eta": 1.45, "tint": (1, 0.8, 0.6)},
                    "conductor": {"weight": (0.3, 0.3, 0.3), "roughness": 0.3, "f0": (0.9, 0.6, 0.3),
                                  "f82": (0.8, 0.8, 0.8)}}),
    Material("Rough glass", diffuse=(0, 0, 0), lobes={"glass": {"weight": (0.9, 0.8, 1), "roughness": 0.5, "eta": 1.5,
                                                                 "multiscatter": 1.0, "tint_reflection": 0.0}}),
    Material("Smooth glass and coat", diffuse=(0, 0, 0),
             lobes={"glass": {"weight": (1, 1, 1), "roughness": 0.0, "eta": 1.33},
                    "specular": {"weight": (1, 1, 1), "roughness": 0.05, "eta": 1.5}}),
    Material("Mirror", diffuse=(0, 0, 0), lobes={"conductor": {"weight": (1, 1, 1), "roughness": 0.0}}),
    Material("Emitter", diffuse=(0, 0, 0), emission=(1, 1, 1)),
]


@njit(cache=False, allocates=True)
def one_point_at_a_time(c, mid, entering, wo, wi, u, lobes):
    n = mid.shape[0]
    f, pdf, f_lobes, albedo = np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3))
    wi_s, w_s, pdf_s, delta_s = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n), np.zeros(n, np.bool_)
    for i in range(n):
        wo_i = (wo[i, 0], wo[i, 1], wo[i, 2])
        wi_i = (wi[i, 0], wi[i, 1], wi[i, 2])
        at = bsdf_at(c, mid[i], wo_i, FLAT)
        f_i, pdf[i] = bsdf_eval(c, mid[i], at, wo_i, wi_i, entering[i], FLAT)
        fl_i = bsdf_eval_lobes(c, mid[i], at, wo_i, wi_i, entering[i], lobes, FLAT)
        a_i = material_albedo(c, mid[i])
        d_i, w_i, pdf_s[i], delta_s[i], _ = bsdf_sample(c, mid[i], at, wo_i, entering[i], u[i, 0], u[i, 1], u[i, 2],
                                                        FLAT)
        for k in range(3):
            f[i, k], f_lobes[i, k], albedo[i, k] = f_i[k], fl_i[k], a_i[k]
            wi_s[i, k], w_s[i, k] = d_i[k], w_i[k]
    return f, pdf, f_lobes, albedo, wi_s, w_s, pdf_s, delta_s


def test_scalar_kernels_match_the_batch_path():
    rng = np.random.default_rng(7)
    n = 4000
    table = MaterialTable(MATERIALS)
    mid = rng.integers(0, len(MATERIALS), n)
    entering = rng.random(n) < 0.5
    wo = rng.normal(size=(n, 3))
    wo[:, 2] = np.abs(wo[:, 2]) + 1e-3
    wo /= np.linalg.norm(wo, axis=1, keepdims=True)
    wi = rng.normal(size=(n, 3))
    wi /= np.linalg.norm(wi, axis=1, keepdims=True)
    u = rng.random((n, 3))
    bsdf = table.bsdf(mid, wo, entering)
    f, pdf = bsdf.eval(wo, wi)
    batch = (f, pdf, bsdf.eval_lobes(wo, wi, {"conductor", "glass"}), table.albedo(mid), *bsdf.sample(wo, u))
    scalar = one_point_at_a_time(table.closures, mid.astype(np.int64), entering, wo, wi, u, CONDUCTOR | GLASS)
    names = ("f", "pdf", "f of conductor and glass", "albedo", "sampled wi", "weight", "sample pdf", "delta")
    for name, a, b in zip(names, batch, scalar, strict=True):
        np.testing.assert_array_equal(a, b, err_msg=name)
    # The case mix is exercised: deltas, failed samples, emitters without lobes, glass both ways.
    delta, sample_pdf = batch[7], batch[6]
    assert delta.any() and (~delta).any() and (sample_pdf == 0).any() and (pdf > 0).mean() > 0.3
    assert (batch[4][:, 2] < 0).any() and np.all(batch[1][mid == len(MATERIALS) - 1] == 0)
