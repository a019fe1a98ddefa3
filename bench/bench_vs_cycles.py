#!/usr/bin/env python3
"""Speed against error: Ovtigre beside Cycles on the same machine, in the same run.

For each scene, both engines render a ladder of spp; every image is scored by
relMSE = mean((x - ref)^2 / (ref^2 + 0.01)) against a converged Cycles
reference (cached under build/bench_refs/, made by this script). Reported:
wall time split into sync and render, samples/s, Mrays/s and the share of
time inside embreex (with the raw embreex ray rate measured in this run),
efficiency 1/(relMSE x time) ours/Cycles at 128 spp (the relMSE's mean and the
time's median over three seeds; the engines alternate at every step, so a change
in the machine's speed falls on both) and at equal time, the bias
floor (relMSE at the top of the ladder, both engines), and scaling of export
time and memory with triangle count. Writes out/bench/{results.csv,summary.md,
*.png}.

  bench_vs_cycles.py            96x96, spp 1..256, references at 2048 spp
  bench_vs_cycles.py --quick    48x48, spp 1..64, references at 512 spp, fewer scenes
"""
import argparse
import csv
import json
import math
import os
import platform
import re
import sys
import time
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT / "bench"))
import bpy  # noqa: E402
import checkout  # noqa: E402,F401  (the checkout as package 'ovtigre')
import numpy as np  # noqa: E402

import ovtigre  # noqa: E402

ovtigre.register()
from bench_core import cpu_name, embree_seconds, raw_rates  # noqa: E402

from ovtigre.addon import engine  # noqa: E402
from ovtigre.addon.demo_scene import diffuse_material  # noqa: E402
from ovtigre.addon.sync import sync_scene  # noqa: E402
from ovtigre.core import read_exr_rgb, write_png  # noqa: E402
from ovtigre.core.metrics import relmse  # noqa: E402
from ovtigre.testkit import blender_scenes as bs  # noqa: E402

OUT = ROOT / "out" / "bench"
REFS = ROOT / "build" / "bench_refs"


def grid_mesh_scene(n_tris):
    """A displaced grid of about n_tris triangles under an area light (the 1M-triangle scene)."""
    scene = bs._empty()
    k = max(int(math.sqrt(n_tris / 2)), 2)
    x, y = np.meshgrid(np.linspace(-1.5, 1.5, k + 1), np.linspace(-1.5, 1.5, k + 1), indexing="ij")
    z = 0.15 * np.sin(6 * x) * np.cos(5 * y) + 0.3
    verts = np.stack([x, y, z], -1).reshape(-1, 3)
    idx = np.arange((k + 1) ** 2).reshape(k + 1, k + 1)
    quads = np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]], -1).reshape(-1, 4)
    mesh = bpy.data.meshes.new("Grid")
    mesh.vertices.add(len(verts))
    mesh.vertices.foreach_set("co", verts.astype(np.float32).ravel())
    mesh.loops.add(quads.size)
    mesh.loops.foreach_set("vertex_index", quads.ravel().astype(np.int32))
    mesh.polygons.add(len(quads))
    mesh.polygons.foreach_set("loop_start", (np.arange(len(quads)) * 4).astype(np.int32))
    mesh.update()
    mesh.materials.append(diffuse_material("GridMat", (0.6, 0.6, 0.6)))
    obj = bpy.data.objects.new("Grid", mesh)
    scene.collection.objects.link(obj)
    bs._plane(scene, color=(0.4, 0.4, 0.4))
    light = bpy.data.lights.new("Area", "AREA")
    light.size, light.energy = 1.5, 200.0
    lo = bpy.data.objects.new("Area", light)
    lo.location = (0.3, -0.5, 3.0)
    scene.collection.objects.link(lo)
    bs.black_world(scene)
    bs._camera(scene, (0.0, -4.5, 3.0), (55, 0, 0))
    return scene


def mesh_1m():
    return grid_mesh_scene(1_000_000)


def lamps_no_tree():
    """The 1,000-lamp room with both engines' light trees off: what the tree gains."""
    scene = bs.lamp_room()
    scene.ovtigre.use_light_tree = False
    scene.cycles.use_light_tree = False
    return scene


SCENES = {"cornell": bs.cornell, "glossy": bs.glossy_spheres, "principled": bs.principled_spheres,
          "glass": bs.glass_spheres, "textured": bs.SCENES["image_textures"], "bumped": bs.SCENES["bumped_spheres"],
          "hdri": bs.SCENES["hdri_spheres"], "mesh_1m": mesh_1m, "window_room": bs.window_room,
          "lamps": bs.lamp_room, "lamps_no_tree": lamps_no_tree, "sky": bs.SCENES["sky_noon"]}
QUICK = ("cornell", "glossy", "glass", "textured", "hdri", "lamps", "lamps_no_tree", "sky")


class CyclesStats:
    """Sync time (until the first 'Sample' status) and peak memory from Cycles' status lines."""

    def __init__(self):
        self.first_sample = None
        self.peak_mb = 0.0

    def __call__(self, *args):
        text = str(args[0])                        # (stats, None)
        if self.first_sample is None and re.search(r"Sample \d+/", text):
            self.first_sample = time.perf_counter()
        m = re.search(r"Peak:?\s*([\d.]+)\s*M", text) or re.search(r"Mem:?\s*([\d.]+)\s*M", text)
        if m:
            self.peak_mb = max(self.peak_mb, float(m.group(1)))


def build(name, res):
    scene = SCENES[name]()
    scene.render.resolution_x = scene.render.resolution_y = res
    return scene


def render(name, engine_name, spp, res, seed, tmp, time_limit=0.0, adaptive_threshold=0.0):
    """One render of a bench scene; ``adaptive_threshold`` > 0 turns on both engines' adaptive sampling
    (automatic minimum) at that noise threshold."""
    scene = build(name, res)
    if engine_name == "CYCLES":
        bs.configure_cycles(scene, spp, seed)
        scene.cycles.time_limit = time_limit
        props = scene.cycles
    else:
        bs.configure_ovtigre(scene, spp, seed, sampler="sobol")
        scene.ovtigre.variance_pass = False
        props = scene.ovtigre
    if adaptive_threshold > 0:
        props.use_adaptive_sampling, props.adaptive_threshold = True, adaptive_threshold
        props.adaptive_min_samples = 0
    stats = CyclesStats()
    bpy.app.handlers.render_stats.append(stats)
    t0 = time.perf_counter()
    try:
        img = read_exr_rgb(bs.render_exr(scene, tmp / f"{name}_{engine_name}_{spp}.exr"))
    finally:
        bpy.app.handlers.render_stats.remove(stats)
    wall = time.perf_counter() - t0
    if engine_name == "CYCLES":
        sync = (stats.first_sample - t0) if stats.first_sample else 0.0
        extra = {"peak_mb": stats.peak_mb}
    else:
        s = engine.last_result().stats
        sync = s["sync_seconds"] + s["build_seconds"]
        extra = {"mrays_per_s": s["mrays_per_second"], "rays": s["rays"], "shadow_rays": s["shadow_rays"],
                 "render_s": s["seconds"], "features": " ".join(s["features"]),
                 "mean_spp": s["samples_per_pixel"]}
    return img, wall, sync, extra


# Efficiency is scored at one spp over 1 + EXTRA_SEEDS seeds per engine (the engines alternating).
EXTRA_SEEDS = 2

REFERENCE_OF = {"lamps_no_tree": "lamps"}      # one picture, one reference: Cycles' with its light tree


def _cost(scored):
    """relMSE x time of one engine's (relMSE, wall) renders: the mean relMSE times the median time."""
    return np.mean([e for e, _ in scored]) * np.median([t for _, t in scored])


def reference(name, res, spp, tmp):
    name = REFERENCE_OF.get(name, name)
    REFS.mkdir(parents=True, exist_ok=True)
    path = REFS / f"{name}_{res}_{spp}.exr"
    if not path.exists():
        img, wall, _, _ = render(name, "CYCLES", spp, res, 99, tmp)
        bs_path = tmp / f"{name}_CYCLES_{spp}.exr"
        bs_path.replace(path)
        (REFS / f"{name}_{res}_{spp}.json").write_text(json.dumps(
            {"blender": bpy.app.version_string, "samples": spp, "seconds": wall, "resolution": res}))
    return read_exr_rgb(path)


def scaling(counts):
    rows = []
    for n in counts:
        scene = grid_mesh_scene(n)
        scene.render.engine = "OVTIGRE"
        dg = bpy.context.evaluated_depsgraph_get()
        from ovtigre.core.device import embree
        t0 = time.perf_counter()
        core_scene, _ = sync_scene(dg, 64, 64)
        sync = time.perf_counter() - t0
        t1 = time.perf_counter()
        bvh = embree.Scene(core_scene.vertices, core_scene.triangles, origin=core_scene.camera.position)
        build_s = time.perf_counter() - t1
        bvh.close()
        del core_scene, bvh
        tracemalloc.start()                      # a second pass for memory: tracing slows allocation down
        core_scene, _ = sync_scene(dg, 64, 64)
        bvh = embree.Scene(core_scene.vertices, core_scene.triangles, origin=core_scene.camera.position)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        bvh.close()
        rows.append({"triangles": core_scene.triangle_count, "sync_s": sync, "bvh_s": build_s,
                     "peak_mib": peak / 2 ** 20})
        print(f"  scaling: {core_scene.triangle_count:>9,} triangles: sync {sync:.2f} s, embree build "
              f"{build_s:.2f} s, peak {peak / 2 ** 20:.0f} MiB", flush=True)
    return rows


def texture_memory(tmp, n):
    """Table rows: each kind of image file at n x n, Cycles' memory for it beside ours (target: ours <= Cycles').
    Cycles reports whole MiB, so n is large enough for a one-byte grey image to show (2048: 4 MiB)."""
    from ovtigre.testkit.texture_memory import KINDS, costs
    rows = ["", f"Texture memory of one {n}x{n} image (Cycles: its peak memory's growth over a 1x1 image of the kind).",
            "", "| image file | Cycles (MiB) | ours (MiB) | ours / Cycles |", "|---|---|---|---|"]
    for kind in KINDS:
        cycles, ours = costs(tmp, kind, n)
        rows.append(f"| {kind} | {cycles:.0f} | {ours:.2f} | {ours / max(cycles, 1e-9):.2f} |")
    return rows


def plot(results, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  (matplotlib missing: no plots; `make bench` installs it)")
        return
    names = sorted({r["scene"] for r in results})
    fig, axes = plt.subplots(1, len(names), figsize=(4 * len(names), 3.4), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        for eng, style in (("OVTIGRE", "o-"), ("CYCLES", "s--")):
            rows = [r for r in results if r["scene"] == name and r["engine"] == eng]
            ax.loglog([r["seconds"] for r in rows], [r["relmse"] for r in rows], style, label=eng.title())
        ax.set_title(name)
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("relMSE")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--scenes", nargs="*")
    args = p.parse_args()
    res, top, ref_spp = (48, 64, 512) if args.quick else (96, 256, 2048)
    names = args.scenes or (list(QUICK) if args.quick else list(SCENES))
    ladder = [2 ** i for i in range(int(math.log2(top)) + 1)]
    OUT.mkdir(parents=True, exist_ok=True)
    import tempfile
    tmp = Path(tempfile.mkdtemp())
    machine = f"{cpu_name()}, {os.cpu_count()} cores, {platform.system()}, Blender {bpy.app.version_string}"
    print(f"machine: {machine}")
    print(f"resolution {res}x{res}, spp ladder {ladder}, references {ref_spp} spp Cycles")
    results, summary = [], []
    for name in names:
        ref = reference(name, res, ref_spp, tmp)
        build(name, res)
        core_scene, _ = sync_scene(bpy.context.evaluated_depsgraph_get(), res, res)
        raw = raw_rates(core_scene, 0, n=1 << 18) if core_scene.triangle_count else (float("nan"),) * 2
        rows = {"OVTIGRE": [], "CYCLES": []}
        at = 128 if 128 in ladder else ladder[-1]
        scored = {eng: [] for eng in rows}          # (relMSE, wall) of the renders at `at`
        # The engines alternate at each step, so a change in the machine's speed during the run
        # (other guests on the host) falls on both.
        for spp in ladder:
            for eng in rows:
                img, wall, sync, extra = render(name, eng, spp, res, 1, tmp)
                row = {"scene": name, "engine": eng, "spp": spp, "seconds": wall, "sync_seconds": sync,
                       "render_seconds": wall - sync, "relmse": relmse(img, ref),
                       "samples_per_s": res * res * spp / max(wall - sync, 1e-9), **extra}
                rows[eng].append(row)
                results.append(row)
                if spp == at:
                    scored[eng].append((row["relmse"], wall))
                if spp == ladder[-1]:
                    write_png(OUT / f"{name}_{eng.lower()}_{spp}spp.png", img)
        for seed in range(2, 2 + EXTRA_SEEDS):
            for eng in rows:
                img, wall, _, _ = render(name, eng, at, res, seed, tmp)
                scored[eng].append((relmse(img, ref), wall))
        for eng in rows:
            print(f"  {name:10s} {eng:8s} " + " ".join(f"{r['spp']}:{r['relmse']:.2e}/{r['seconds']:.2f}s"
                                                      for r in rows[eng]), flush=True)
        o = {r["spp"]: r for r in rows["OVTIGRE"]}
        c = {r["spp"]: r for r in rows["CYCLES"]}
        eff = _cost(scored["CYCLES"]) / _cost(scored["OVTIGRE"])
        # Equal time: Cycles gets our wall time at that spp (its time limit), then both are scored.
        img, wall, _, _ = render(name, "CYCLES", 1 << 20, res, 2, tmp, time_limit=o[at]["render_seconds"])
        eq = relmse(img, ref) / o[at]["relmse"]
        ours_img = read_exr_rgb(tmp / f"{name}_OVTIGRE_{at}.exr")
        gap = np.zeros((res, 2, 3))
        write_png(OUT / f"{name}_strip_equal_time.png", np.concatenate([ours_img, gap, img, gap, ref], axis=1))
        top_o, top_c = o[ladder[-1]], c[ladder[-1]]
        summary.append({"scene": name, "spp_eff": at, "efficiency": eff,
                        "equal_time": eq,
                        "bias_ours": top_o["relmse"], "bias_cycles": top_c["relmse"],
                        "ours_sps": top_o["samples_per_s"], "cycles_sps": top_c["samples_per_s"],
                        "mrays": top_o["mrays_per_s"], "raw": raw[0],
                        "overhead": top_o["render_s"] / embree_seconds(top_o, raw),
                        "sync_ours": top_o["sync_seconds"], "sync_cycles": top_c["sync_seconds"],
                        "cycles_mem": top_c.get("peak_mb", float("nan")),
                        "triangles": core_scene.triangle_count})
        write_png(OUT / f"{name}_reference.png", ref)
    with open(OUT / "results.csv", "w", newline="") as f:
        keys = sorted({k for r in results for k in r})
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(results)
    plot(results, OUT / "error_vs_time.png")
    lines = [f"Machine: {machine}. {res}x{res}, references: Cycles {ref_spp} spp. Ratios compare only within "
             f"this run. Efficiency: 1 / (relMSE x wall time), the relMSE's mean and the time's median over "
             f"{1 + EXTRA_SEEDS} seeds, the engines alternating.", "",
             "| scene | triangles | efficiency ours/Cycles (spp) | relMSE Cycles/ours at our time "
             "| relMSE at top spp ours / Cycles | samples/s ours / Cycles | Mrays/s ours | overhead (total / Embree) "
             "| raw Embree Mrays/s | sync s ours / Cycles | Cycles memory (MiB) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summary:
        lines.append(f"| {s['scene']} | {s['triangles']:,} | {s['efficiency']:.3f} ({s['spp_eff']}) | "
                     f"{s['equal_time']:.3f} | {s['bias_ours']:.2e} / {s['bias_cycles']:.2e} | "
                     f"{s['ours_sps']:,.0f} / {s['cycles_sps']:,.0f} | {s['mrays']:.2f} | "
                     f"{s['overhead']:.2f} | {s['raw']:.1f} | {s['sync_ours']:.2f} / "
                     f"{s['sync_cycles']:.2f} | {s['cycles_mem']:.0f} |")
    if not args.quick:
        lines += ["", "Render time against resolution (Cornell box, 16 spp): time per pixel-sample should stay flat.",
                  "", "| resolution | Ovtigre render (s) | ns per pixel-sample | Cycles render (s) |",
                  "|---|---|---|---|"]
        for r in (48, 96, 192):
            _, w_o, s_o, _ = render("cornell", "OVTIGRE", 16, r, 1, tmp)
            _, w_c, s_c, _ = render("cornell", "CYCLES", 16, r, 1, tmp)
            lines.append(f"| {r}x{r} | {w_o - s_o:.2f} | {1e9 * (w_o - s_o) / (r * r * 16):.0f} | {w_c - s_c:.2f} |")
        lines += ["", "| triangles | sync (s) | embree build (s) | peak memory (MiB) |", "|---|---|---|---|"]
        for r in scaling([10_000, 100_000, 1_000_000]):
            lines.append(f"| {r['triangles']:,} | {r['sync_s']:.2f} | {r['bvh_s']:.2f} | {r['peak_mib']:.0f} |")
    lines += texture_memory(tmp, 2048)
    (OUT / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {OUT}/results.csv, summary.md, error_vs_time.png and image strips")


if __name__ == "__main__":
    main()
