#!/usr/bin/env python3
"""Ovtigre from the command line, through Blender's Python module (bpy).

  ovtigre_cli.py demo   [--out DIR] [--samples N] [--resolution W H]
  ovtigre_cli.py render FILE.blend [--output PATH] [--samples N] [--seed S] [--frame F]
  ovtigre_cli.py compare FILE.blend [--samples N | --time SECONDS] [--reference-samples M]
                                    [--frame F] [--out DIR]

``render`` does what ``blender -b FILE.blend -E OVTIGRE -o PATH -f F`` does.
The output format follows the extension: .exr (linear Combined) or .png.
"""
import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
METHODS = ("PATH", "DIRECT", "WHITTED", "DISTRIBUTED", "RADIOSITY")    # core.settings.METHODS, without bpy


class CliError(Exception):
    def __init__(self, message, code=1):
        super().__init__(message)
        self.code = code


def _import_ovtigre():
    sys.path.insert(0, str(ROOT / "tests"))
    import checkout_path  # noqa: F401  (the checkout as package 'ovtigre')
    import bpy  # noqa: F401  (fails clearly when bpy is missing)
    import ovtigre
    import bpy as _bpy
    if not hasattr(_bpy.types.Scene, "ovtigre"):
        ovtigre.register()
    return ovtigre


class ProgressBar:
    """A one-line progress bar on stderr, fed by the engine's progress hook."""

    def __init__(self, stream=sys.stderr):
        self.stream = stream
        self.start = time.perf_counter()
        self.tty = stream.isatty()
        self._last = -1

    def __call__(self, fraction, text):
        pct = int(100 * fraction)
        if not self.tty and pct // 10 == self._last // 10 and pct < 100:
            return
        self._last = pct
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        line = f"[{bar}] {pct:3d}% {time.perf_counter() - self.start:6.1f}s {text[:60]}"
        self.stream.write(("\r" + line) if self.tty else line + "\n")
        self.stream.flush()

    def close(self):
        if self.tty:
            self.stream.write("\n")


def _set_output(scene, output):
    suffix = Path(output).suffix.lower()
    fmt = {".exr": "OPEN_EXR", ".png": "PNG"}.get(suffix)
    if fmt is None:
        raise CliError(f"unsupported output extension '{suffix}': use .exr or .png", 2)
    settings = scene.render.image_settings
    settings.file_format = fmt
    if fmt == "OPEN_EXR":
        settings.color_depth = "32"
    scene.render.filepath = str(Path(output).resolve())
    scene.render.use_file_extension = False


def render_scene(scene, output, samples=None, seed=None, method=None, bounce_passes=None, layers=None):
    """Render ``scene`` to ``output``; ``layers`` also writes the film's multi-layer EXR there (variance,
    depth, normal, albedo and the bounce passes: Blender's own EXR writer keeps only Combined)."""
    import bpy
    from ovtigre.addon import engine
    if scene.camera is None:
        raise CliError(f"scene '{scene.name}' has no camera: add one and make it the active camera", 3)
    scene.render.engine = "OVTIGRE"
    if samples is not None:
        scene.ovtigre.samples = samples
    if seed is not None:
        scene.ovtigre.seed = seed
    if method is not None:
        scene.ovtigre.method = method
    if bounce_passes is not None:
        scene.ovtigre.bounce_passes = bounce_passes >= 0
        scene.ovtigre.bounce_pass_count = max(bounce_passes, 0)
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    _set_output(scene, output)
    bar = ProgressBar()
    engine.progress_hooks.append(bar)
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        engine.progress_hooks.remove(bar)
        bar.close()
    errors = engine.last_errors()
    if errors:
        raise CliError("; ".join(errors), 4)
    if not Path(output).exists():
        raise CliError(f"render produced no file at {output}", 4)
    if layers:
        if engine.last_film is None:
            raise CliError("no film to write as layers: the render was cancelled", 4)
        Path(layers).parent.mkdir(parents=True, exist_ok=True)
        engine.last_film.write_exr(layers)
        print(f"wrote {layers}")
    return Path(output)


def cmd_demo(args):
    _import_ovtigre()
    import bpy
    from ovtigre.addon.demo_scene import build_cornell_box
    from ovtigre.core import read_exr_rgb, write_png
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    build_cornell_box(scene, tuple(args.resolution))
    out = Path(args.out)
    exr = render_scene(scene, out / "cornell.exr", args.samples, args.seed, args.method, args.bounce_passes,
                       args.layers)
    png = out / "cornell.png"
    write_png(png, read_exr_rgb(exr))
    print(f"wrote {exr} and {png}")


def cmd_render(args):
    scene = _open_blend(args.file)
    scene.frame_set(args.frame if args.frame is not None else scene.frame_current)
    output = args.output or str(Path(args.file).with_suffix("")) + f"_{scene.frame_current:04d}.exr"
    path = render_scene(scene, output, args.samples, args.seed, args.method, args.bounce_passes, args.layers)
    print(f"wrote {path}")


def _open_blend(path):
    blend = Path(path)
    if not blend.is_file():
        raise CliError(f"no such .blend file: {blend}", 2)
    _import_ovtigre()
    import bpy
    try:
        bpy.ops.wm.open_mainfile(filepath=str(blend.resolve()))
    except RuntimeError as e:
        raise CliError(f"could not open {blend}: {e}", 2)
    return bpy.context.scene


def cmd_compare(args):
    scene = _open_blend(args.file)
    if scene.camera is None:
        raise CliError(f"scene '{scene.name}' has no camera: add one and make it the active camera", 3)
    if args.frame is not None:
        scene.frame_set(args.frame)
    from ovtigre.addon.compare import compare_scene
    bar = ProgressBar()
    try:
        result, files = compare_scene(scene, Path(args.out), args.samples or 32, args.time or 0.0,
                                      args.reference_samples, progress=bar)
    except (ValueError, RuntimeError) as e:
        raise CliError(str(e), 4)
    finally:
        bar.close()
    print(files["report"].read_text())
    print("wrote " + ", ".join(str(p) for p in files.values()))


def main(argv=None):
    p = argparse.ArgumentParser(prog="ovtigre", description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="render the built-in Cornell box")
    d.add_argument("--out", default="out/demo")
    d.add_argument("--samples", type=int, default=64)
    d.add_argument("--seed", type=int, default=0)
    d.add_argument("--resolution", type=int, nargs=2, default=(256, 256), metavar=("W", "H"))
    d.add_argument("--method", choices=METHODS, help="solution method (default PATH)")
    d.add_argument("--bounce-passes", type=int, metavar="K", help="write passes Bounce 0..K and Bounce >K")
    d.add_argument("--layers", metavar="EXR", help="also write a multi-layer EXR with every pass")
    d.set_defaults(fn=cmd_demo)
    r = sub.add_parser("render", help="render a .blend file with Ovtigre")
    r.add_argument("file")
    r.add_argument("--output", "-o", help="output .exr or .png (default: next to the .blend)")
    r.add_argument("--samples", type=int)
    r.add_argument("--seed", type=int)
    r.add_argument("--frame", "-f", type=int)
    r.add_argument("--method", choices=METHODS, help="solution method (default: the scene's)")
    r.add_argument("--bounce-passes", type=int, metavar="K",
                   help="write passes Bounce 0..K and Bounce >K (-1: off; default: the scene's)")
    r.add_argument("--layers", metavar="EXR", help="also write a multi-layer EXR with every pass")
    r.set_defaults(fn=cmd_render)
    c = sub.add_parser("compare", help="compare Ovtigre with Cycles on a .blend file")
    c.add_argument("file")
    budget = c.add_mutually_exclusive_group()
    budget.add_argument("--samples", type=int, help="samples per pixel for each engine (default 32)")
    budget.add_argument("--time", type=float, help="seconds for each engine (equal-time mode)")
    c.add_argument("--reference-samples", type=int, default=0, help="Cycles samples of a reference render")
    c.add_argument("--frame", "-f", type=int)
    c.add_argument("--out", default="out/compare")
    c.set_defaults(fn=cmd_compare)
    args = p.parse_args(argv)
    try:
        args.fn(args)
    except CliError as e:
        print(f"ovtigre: error: {e}", file=sys.stderr)
        return e.code
    return 0


if __name__ == "__main__":
    sys.exit(main())
