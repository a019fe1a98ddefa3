#!/usr/bin/env python3
"""The viewport's Rendered mode (addon/viewport/session.py), headless: what an artist waits for.

- latency from a view change to the first (coarse) image, and to the first full-resolution pass,
  on the Cornell box in a 1280x720 viewport (median of several camera moves, kernels warm);
- how long a newer change waits for the pass in flight to stop;
- the export after a material edit on a scene of about a million triangles (a depsgraph update,
  as view_update receives it): the translation alone, and with the renderer's tables rebuilt.
Writes out/bench/viewport.md. The draw itself needs a GPU context and is not timed here.

  bench_viewport.py            1280x720, 7 camera moves, 1M triangles
  bench_viewport.py --quick    1280x720, 3 camera moves, 250k triangles
"""
import argparse
import os
import platform
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT / "tools"), str(Path(__file__).resolve().parent)]
import bpy  # noqa: E402
import checkout  # noqa: E402,F401  (the checkout as package 'ovtigre')
from bench_core import cpu_name  # noqa: E402

import ovtigre  # noqa: E402

if not hasattr(bpy.types.Scene, "ovtigre"):
    ovtigre.register()
from ovtigre.addon.properties import viewport_settings  # noqa: E402
from ovtigre.addon.viewport.session import ViewportSession  # noqa: E402
from ovtigre.addon.viewport.view import View  # noqa: E402
from ovtigre.testkit import blender_scenes as bs  # noqa: E402


def view(scene, width, height, dx=0.0):
    m = scene.camera.matrix_world.copy()
    m.translation.x += dx
    projection = scene.camera.calc_matrix_camera(bpy.context.evaluated_depsgraph_get(), x=width, y=height)
    return View.of(m.inverted(), projection, width, height)


def session_for(scene, samples=64):
    scene.ovtigre.viewport_samples = samples
    return ViewportSession(viewport_settings(scene.ovtigre), coarse_scale=scene.ovtigre.viewport_coarse_scale)


def camera_moves(moves, width=1280, height=720):
    scene = bs.cornell()
    session = session_for(scene)
    try:
        session.sync(bpy.context.evaluated_depsgraph_get(), view(scene, width, height))
        session.wait(samples=1, timeout=600)                  # kernels compiled or loaded
        coarse, full, stops = [], [], []
        for i in range(moves):
            session.set_view(view(scene, width, height, 0.01 * (i + 1)))
            stops.append(session.stats.get("stop_seconds", 0.0))
            session.stats.pop("first_pass_latency", None)
            frame = session.wait(samples=1, timeout=600)
            coarse.append(session.stats["coarse_latency"])
            full.append(frame.latency)
        return statistics.median(coarse), statistics.median(full), max(stops)
    finally:
        session.close()


def material_edit(triangles):
    scene = bs.cornell()
    segments = max(int((triangles / 4) ** 0.5), 8)        # a UV sphere of s rings has about 4 s^2 triangles
    bpy.ops.mesh.primitive_uv_sphere_add(segments=2 * segments, ring_count=segments, radius=0.2,
                                         location=(0.0, 0.0, 0.3))
    sphere = bpy.context.active_object
    sphere.data.materials.append(bpy.data.materials["White"])
    session = session_for(scene)
    times = []

    def on_update(_scene, depsgraph):
        session.sync(depsgraph, view(scene, 320, 180))
        times.append((session.stats["export_seconds"], session.stats["update_seconds"]))
    try:
        session.sync(bpy.context.evaluated_depsgraph_get(), view(scene, 320, 180))
        count = session.renderer.scene.triangle_count
        bpy.app.handlers.depsgraph_update_post.append(on_update)
        color = bpy.data.materials["Red"].node_tree.nodes["Diffuse BSDF"].inputs["Color"]
        for i in range(3):
            color.default_value = (0.5 + 0.1 * i, 0.1, 0.1, 1.0)
            bpy.context.evaluated_depsgraph_get().update()
        return count, min(t[0] for t in times), min(t[1] for t in times)
    finally:
        bpy.app.handlers.depsgraph_update_post.remove(on_update)
        session.close()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--quick", action="store_true")
    args = p.parse_args()
    moves, triangles = (3, 250_000) if args.quick else (7, 1_000_000)
    coarse, full, stop = camera_moves(moves)
    count, export, update = material_edit(triangles)
    lines = [f"# Viewport ({cpu_name()}, {os.cpu_count()} cores, {platform.python_version()})", "",
             "| measure | seconds | target |", "|---|---|---|",
             f"| view change -> first coarse image (1280x720, 1/8 scale) | {coarse:.3f} | <= 0.100 |",
             f"| view change -> first full-resolution 1-spp pass | {full:.3f} | reported |",
             f"| longest wait for the pass in flight to stop | {stop:.3f} | <= 0.5 |",
             f"| material edit, {count:,} triangles: export | {export:.3f} | <= 0.050 |",
             f"| material edit, {count:,} triangles: export and tables rebuilt | {update:.3f} | reported |"]
    text = "\n".join(lines)
    print(text)
    out = ROOT / "out" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    (out / "viewport.md").write_text(text + "\n")


if __name__ == "__main__":
    main()
