#!/usr/bin/env python3
"""Core benchmark on the Cornell box (one area light): speed, overhead against raw Embree, memory.

Prints samples/s, Mrays/s, the raw rates of Embree's C API (closest hit and occlusion, incoherent
rays in the scene's bounds, from the same compiled call the megakernel makes) measured in the same
run, the overhead ratio (total time over the time those raw rates take for the render's own counts
of closest-hit and shadow rays), and peak memory (tracemalloc, numpy included).

  bench_core.py            512x512 at 16 spp
  bench_core.py --quick    256x256 at 8 spp
  bench_core.py --full     1024x1024 at 64 spp (the memory target; minutes)
"""
import argparse
import os
import platform
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import checkout  # noqa: E402,F401  (the checkout as package 'ovtigre')

from ovtigre.core import Renderer, RenderSettings  # noqa: E402
from ovtigre.core.demo_scenes import cornell_box  # noqa: E402
from ovtigre.core.device import embree, rays  # noqa: E402


def cpu_name():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def raw_rates(scene, threads, n=1 << 20, repeats=3):
    """Mrays/s of Embree's C API on this scene: closest hits of rays with random origins in the
    scene's bounds and random directions, and occlusion of segments between two such points."""
    shift = scene.camera.position
    rng = np.random.default_rng(0)
    lo, hi = scene.vertices.min(axis=0), scene.vertices.max(axis=0)
    a = rng.uniform(lo, hi, (n, 3)) - shift
    b = rng.uniform(lo, hi, (n, 3)) - shift
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    seg = b - a
    length = np.linalg.norm(seg, axis=1)
    best = [0.0, 0.0]
    with embree.Scene(scene.vertices, scene.triangles, origin=shift) as es:
        for _ in range(repeats + 1):           # the first pass compiles or loads the batch kernels
            for k, trace in enumerate((lambda: rays.intersect(es, a, d, threads=threads),
                                       lambda: rays.occluded(es, a, seg / length[:, None], tfar=length,
                                                             threads=threads))):
                t0 = time.perf_counter()
                trace()
                best[k] = max(best[k], n / (time.perf_counter() - t0))
    return best[0] / 1e6, best[1] / 1e6


def embree_seconds(stats, rates):
    """The time the raw rates take for a render's closest-hit and shadow rays."""
    closest = stats["rays"] - stats["shadow_rays"]
    return closest / (rates[0] * 1e6) + stats["shadow_rays"] / (rates[1] * 1e6)


_READY = """
import sys, time
sys.path.insert(0, {tools!r})
import checkout
t0 = time.perf_counter()
from ovtigre.core import Renderer, RenderSettings
from ovtigre.core.demo_scenes import cornell_box
Renderer(cornell_box(), RenderSettings(samples=1, threads=1), 8, 8).render()
print(time.perf_counter() - t0)
"""


def compile_seconds():
    """(cold compile, load from the cache) seconds of the megakernel, each in a fresh process with
    an empty kernel cache of its own, then with the cache the first one filled."""
    import subprocess
    import tempfile
    code = _READY.format(tools=str(ROOT / "tools"))
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        return tuple(float(subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True,
                                          text=True).stdout.split()[-1]) for _ in range(2))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_true")
    g.add_argument("--full", action="store_true")
    p.add_argument("--threads", type=int, default=0)
    args = p.parse_args()
    res, spp = (256, 8) if args.quick else (1024, 64) if args.full else (512, 16)
    scene = cornell_box()
    threads = args.threads or os.cpu_count()
    print(f"machine: {cpu_name()}, {os.cpu_count()} cores; threads {threads}; numpy {np.__version__}")
    cold, cached = compile_seconds()
    print(f"megakernel: cold compile {cold:.1f} s (target <= 30), load from the cache {cached:.2f} s (target <= 1)")
    raw = raw_rates(scene, threads)
    t0 = time.perf_counter()
    Renderer(scene, RenderSettings(samples=1, threads=1), 8, 8).render()
    print(f"kernels ready in {time.perf_counter() - t0:.2f} s (compiled, or loaded from the cache)")
    scaling = {}
    for t in sorted({1, threads}):
        r = Renderer(scene, RenderSettings(samples=spp, seed=0, threads=t), res, res)
        t0 = time.perf_counter()
        r.render()
        scaling[t] = time.perf_counter() - t0
        r.close()
    # Timed above, untraced; traced again for memory only (tracing slows allocation down).
    wall = scaling[threads]
    tracemalloc.start()
    r = Renderer(scene, RenderSettings(samples=spp, seed=0, threads=threads), res, res)
    r.render()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    s = r.stats
    paths = res * res * spp
    print(f"Cornell box {res}x{res} @ {spp} spp, max_bounces 12, features {', '.join(s['features'])}")
    print(f"  wall time          {wall:8.2f} s")
    print(f"  samples/s          {paths / wall / 1e6:8.3f} M")
    print(f"  rays               {s['rays'] / 1e6:8.2f} M ({s['rays'] / paths:.2f} per path)")
    print(f"  Mrays/s            {s['rays'] / wall / 1e6:8.3f}")
    pure = embree_seconds(s, raw)
    print(f"  shadow rays        {s['shadow_rays'] / 1e6:8.2f} M")
    print(f"  raw Embree rates   {raw[0]:8.3f} / {raw[1]:.3f} Mrays/s (closest hit / occlusion, same run)")
    print(f"  Embree time        {pure:8.2f} s at those rates ({100 * pure / wall:.0f}% of wall)")
    print(f"  overhead ratio     {wall / pure:8.2f}  (total / Embree; target <= 1.5)")
    if threads > 1:
        print(f"  {threads} threads / 1     {scaling[1] / scaling[threads]:8.2f}x  (target >= 1.8 on 2 threads)")
    print(f"  peak memory        {peak / 2 ** 20:8.1f} MiB (tracemalloc; wave {r.settings.wave_size} paths)")
    r.close()


if __name__ == "__main__":
    main()
