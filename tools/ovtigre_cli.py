#!/usr/bin/env python3
"""Ovtigre from the command line, through Blender's Python module (bpy).

  ovtigre_cli.py demo   [--out DIR] [--samples N] [--resolution W H]
  ovtigre_cli.py render FILE.blend [--output PATH] [--samples N] [--seed S] [--frame F]
                                   [--cluster local:N|tcp://HOST:PORT|tls://HOST:PORT [--frames A-B]]
  ovtigre_cli.py compare FILE.blend [--samples N | --time SECONDS] [--reference-samples M]
                                    [--frame F] [--out DIR]

``render`` does what ``blender -b FILE.blend -E OVTIGRE -o PATH -f F`` does.
The output format follows the extension: .exr (linear Combined) or .png.
"""
import argparse
import sys
import time
from pathlib import Path

import checkout  # noqa: F401  (the checkout as package 'ovtigre')

from ovtigre.core.settings import SETTINGS
from ovtigre.farm.cli import add_cluster_flags

CLI_SETTINGS = [s for s in SETTINGS if s.cli and s.blender]     # each a flag --name of render and demo


class CliError(Exception):
    def __init__(self, message, code=1):
        super().__init__(message)
        self.code = code


def _import_ovtigre():
    import bpy  # noqa: F401  (fails clearly when bpy is missing)
    import bpy as _bpy

    import ovtigre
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


def render_scene(scene, output, settings=None, bounce_passes=None, layers=None):
    """Render ``scene`` to ``output`` with ``settings`` ({name: value}, None keeping the scene's) set in
    scene.ovtigre; ``layers`` also writes the film's multi-layer EXR there (variance, depth, normal, albedo
    and the bounce passes: Blender's own EXR writer keeps only Combined)."""
    import bpy

    from ovtigre.addon import engine
    if scene.camera is None:
        raise CliError(f"scene '{scene.name}' has no camera: add one and make it the active camera", 3)
    scene.render.engine = "OVTIGRE"
    for name, value in (settings or {}).items():
        if value is not None:
            setattr(scene.ovtigre, name, value)
    if bounce_passes is not None:
        from ovtigre.addon.properties import set_bounce_passes
        set_bounce_passes(scene.ovtigre, bounce_passes)
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    _set_output(scene, output)
    bar = ProgressBar()
    engine.progress_hooks.append(bar)
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        engine.progress_hooks.remove(bar)
        bar.close()
    result = engine.last_result()
    if result.errors:
        raise CliError("; ".join(result.errors), 4)
    if not Path(output).exists():
        raise CliError(f"render produced no file at {output}", 4)
    if layers:
        if result.film is None:
            raise CliError("no film to write as layers: the render was cancelled", 4)
        Path(layers).parent.mkdir(parents=True, exist_ok=True)
        result.film.write_exr(layers)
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
    exr = render_scene(scene, out / "cornell.exr", _settings(args), args.bounce_passes, args.layers)
    png = out / "cornell.png"
    write_png(png, read_exr_rgb(exr))
    print(f"wrote {exr} and {png}")


def cmd_render(args):
    if args.cluster:
        return _render_on_cluster(args)
    if args.frames:
        raise CliError("--frames renders over a cluster: add --cluster local:1 to render them here", 2)
    scene = _open_blend(args.file)
    scene.frame_set(args.frame if args.frame is not None else scene.frame_current)
    output = args.output or str(Path(args.file).with_suffix("")) + f"_{scene.frame_current:04d}.exr"
    path = render_scene(scene, output, _settings(args), args.bounce_passes, args.layers)
    print(f"wrote {path}")


def _render_on_cluster(args):
    from ovtigre.farm.cli import FarmError, render
    if not Path(args.file).is_file():
        raise CliError(f"no such .blend file: {args.file}", 2)
    try:
        for path in render(args, _settings(args)):
            print(f"wrote {path}")
    except (FarmError, ValueError) as e:
        raise CliError(str(e), 4) from e


def _open_blend(path):
    blend = Path(path)
    if not blend.is_file():
        raise CliError(f"no such .blend file: {blend}", 2)
    _import_ovtigre()
    import bpy
    try:
        bpy.ops.wm.open_mainfile(filepath=str(blend.resolve()))
    except RuntimeError as e:
        raise CliError(f"could not open {blend}: {e}", 2) from e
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
        raise CliError(str(e), 4) from e
    finally:
        bar.close()
    print(files["report"].read_text())
    print("wrote " + ", ".join(str(p) for p in files.values()))


def _settings(args):
    return {s.name: getattr(args, s.name) for s in CLI_SETTINGS}


def add_setting_flags(parser, settings=CLI_SETTINGS):
    """A flag --name per setting, typed and checked as the setting declares; unset, the scene's value stays."""
    for s in settings:
        if isinstance(s.default, bool):         # --use-denoising / --no-use-denoising
            extra = {"action": argparse.BooleanOptionalAction}
        else:
            extra = {"choices": s.choices} if s.items else {"type": type(s.default), "metavar": "N"}
        parser.add_argument("--" + s.name.replace("_", "-"), dest=s.name,
                            help=f"{s.label}: {s.description} (default: the scene's)", **extra)
    parser.add_argument("--bounce-passes", type=int, metavar="K",
                        help="write passes Bounce 0..K and Bounce >K (-1: off; default: the scene's)")
    parser.add_argument("--layers", metavar="EXR", help="also write a multi-layer EXR with every pass")


def build_parser():
    p = argparse.ArgumentParser(prog="ovtigre", description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="render the built-in Cornell box")
    d.add_argument("--out", default="out/demo")
    d.add_argument("--resolution", type=int, nargs=2, default=(256, 256), metavar=("W", "H"))
    add_setting_flags(d)
    d.set_defaults(fn=cmd_demo)
    r = sub.add_parser("render", help="render a .blend file with Ovtigre")
    r.add_argument("file")
    r.add_argument("--output", "-o", help="output .exr or .png (default: next to the .blend)")
    r.add_argument("--frame", "-f", type=int)
    add_setting_flags(r)
    add_cluster_flags(r)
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
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        args.fn(args)
    except CliError as e:
        print(f"ovtigre: error: {e}", file=sys.stderr)
        return e.code
    return 0


if __name__ == "__main__":
    sys.exit(main())
