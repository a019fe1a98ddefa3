#!/usr/bin/env python3
"""Adaptive sampling and denoising, beside Cycles on the same machine, in the same run.

Adaptive: each scene is rendered by both engines with adaptive sampling on at Cycles' default noise
threshold (0.01, automatic minimum samples), and uniformly at the same maximum samples; every image
is scored by relMSE against a converged uniform Cycles reference (bench_vs_cycles' cache). Reported:
efficiency 1/(relMSE x wall time) ours/Cycles with both adaptive (the issue's target), each engine's
gain from adaptive sampling, and our mean samples per pixel.
Denoise: the time OIDN takes on a 1920x1080 frame with prefiltered albedo and normal, as the final
render runs it. Writes out/bench/adaptive.md.

  bench_adaptive.py            96x96, at most 2048 spp, references at 8192 spp
  bench_adaptive.py --quick    48x48, at most 1024 spp, references at 4096 spp
"""
import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_vs_cycles as bench  # noqa: E402  (registers the add-on, imports bpy)
import numpy as np  # noqa: E402
from bench_core import cpu_name  # noqa: E402

from ovtigre.addon import denoising  # noqa: E402
from ovtigre.core.metrics import relmse  # noqa: E402

THRESHOLD = 0.01          # Cycles' default
SCENES = ("cornell", "window_room")


def denoise_seconds(width=1920, height=1080):
    rng = np.random.default_rng(0)
    color = rng.gamma(1.0, 0.3, (height, width, 3)).astype(np.float32)
    albedo = np.clip(color, 0, 1)
    normal = rng.normal(size=(height, width, 3)).astype(np.float32)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    d = denoising.denoiser()
    d.denoise(color[:64, :64], albedo[:64, :64], normal[:64, :64])      # first use: weights load
    t0 = time.perf_counter()
    d.denoise(color, albedo, normal)
    return time.perf_counter() - t0, d.path


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--quick", action="store_true")
    args = p.parse_args()
    res, spp, ref_spp = (48, 1024, 4096) if args.quick else (96, 2048, 8192)
    tmp = Path(tempfile.mkdtemp())
    machine = f"{cpu_name()}, {os.cpu_count()} cores, {platform.system()}, Blender {bench.bpy.app.version_string}"
    lines = [f"Machine: {machine}. {res}x{res}, at most {spp} spp, noise threshold {THRESHOLD} on both engines, "
             f"references: Cycles {ref_spp} spp uniform. Ratios compare only within this run.", "",
             "| scene | efficiency ours/Cycles, both adaptive | ours: relMSE, s, mean spp (adaptive / uniform) "
             "| Cycles: relMSE, s (adaptive / uniform) | adaptive gain ours / Cycles |",
             "|---|---|---|---|---|"]
    for eng in ("OVTIGRE", "CYCLES"):          # the first render of a process loads kernels: untimed
        bench.render(SCENES[0], eng, 1, res, 1, tmp)
    for name in SCENES:
        ref = bench.reference(name, res, ref_spp, tmp)
        runs = {}
        for eng in ("OVTIGRE", "CYCLES"):
            for mode, thr in (("adaptive", THRESHOLD), ("uniform", 0.0)):
                img, wall, _, extra = bench.render(name, eng, spp, res, 1, tmp, adaptive_threshold=thr)
                runs[eng, mode] = (relmse(img, ref), wall, extra.get("mean_spp", float("nan")))
                print(f"  {name:12s} {eng:8s} {mode:8s} relMSE {runs[eng, mode][0]:.3e} in {wall:.2f} s", flush=True)

        def eff(key, runs=runs):
            return 1.0 / (runs[key][0] * runs[key][1])

        o, c = ("OVTIGRE", "adaptive"), ("CYCLES", "adaptive")
        ou, cu = ("OVTIGRE", "uniform"), ("CYCLES", "uniform")
        lines.append(f"| {name} | {eff(o) / eff(c):.3f} | {runs[o][0]:.2e}, {runs[o][1]:.2f}, {runs[o][2]:.0f} / "
                     f"{runs[ou][0]:.2e}, {runs[ou][1]:.2f}, {spp} | {runs[c][0]:.2e}, {runs[c][1]:.2f} / "
                     f"{runs[cu][0]:.2e}, {runs[cu][1]:.2f} | {eff(o) / eff(ou):.2f} / {eff(c) / eff(cu):.2f} |")
    seconds, path = denoise_seconds()
    lines += ["", f"Denoise, 1920x1080, OIDN from {path} (albedo and normal prefiltered, three filter runs): "
                  f"{seconds:.2f} s"]
    bench.OUT.mkdir(parents=True, exist_ok=True)
    (bench.OUT / "adaptive.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
