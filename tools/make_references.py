#!/usr/bin/env python3
"""Renders the converged Cycles references for testkit/blender_scenes.py into references/.

Each scene is rendered twice with different seeds (a, b) so that tests can
estimate the reference's own noise. The Blender version and settings go into
references/manifest.json.
"""
import argparse
import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
import bpy  # noqa: E402
import checkout  # noqa: E402,F401  (the checkout as package 'ovtigre')

from ovtigre.testkit import blender_scenes as bs  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--samples", type=int, default=4096, help="Cycles samples per seed")
    p.add_argument("--only", nargs="*", help="scene names (default: all)")
    args = p.parse_args()
    out = ROOT / "references"
    out.mkdir(exist_ok=True)
    manifest_path = out / "manifest.json"
    manifest = json.loads(manifest_path.read_text()) if manifest_path.exists() else {"scenes": {}}
    for name in args.only or list(bs.SCENES):
        t0 = time.perf_counter()
        for half, seed in (("a", 1), ("b", 2)):
            scene = bs.SCENES[name]()
            bs.configure_cycles(scene, args.samples, seed)
            # Light groups' passes ride along in a multi-layer file (core.imageio.read_exr_pass).
            bs.render_exr(scene, out / f"{name}_{half}.exr", multilayer=len(scene.view_layers[0].lightgroups) > 0)
        manifest["scenes"][name] = {
            "blender": bpy.app.version_string, "engine": "CYCLES", "samples_per_half": args.samples,
            "seeds": [1, 2], "resolution": list(bs.RES), "max_bounces": bs.max_bounces(scene),
            "filter": "BLACKMAN_HARRIS 1.5", "adaptive": False, "denoise": False, "clamps": 0,
            "light_threshold": 0, "blur_glossy": 0, "seconds": round(time.perf_counter() - t0, 1)}
        print(f"{name}: {manifest['scenes'][name]['seconds']} s", flush=True)
    manifest_path.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
