#!/usr/bin/env python3
"""Where the megakernel's time goes, per compiled function, with Linux perf.

numba loads cached kernels as object code that perf cannot name. The child process this script
starts under `perf record` keeps each cached library's object code as numba loads it, and after the
render writes /tmp/perf-<pid>.map (runtime address, size and name of every function, located by
one symbol's address from the JIT) and the object files; the parent then reads `perf script` and
prints each function's share of the samples in compiled code, Embree and libm, and how many of the
compiled code's samples land on stack traffic (pushes of arguments, spills), in all and in each
function, which is what passing the kernels' named tuples to an out-of-line call costs.

  tools/profile_kernels.py                        the Cornell box, 256x256 at 16 spp, one thread
  tools/profile_kernels.py --scene textured --res 96 --spp 64   a bench scene (bench_vs_cycles.SCENES)
  tools/profile_kernels.py --keep DIR             keep the object files (objdump -dr them) and samples.tsv

Needs `perf` and kernels in the cache (a first run compiles them, inside the profile).
"""
import argparse
import bisect
import collections
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

_CHILD = r"""
import json, os, subprocess, sys
sys.path.insert(0, {tools!r}); sys.path.insert(0, {bench!r})
from numba.core import codegen
kept = []
unserialize = codegen.CPUCodeLibrary._unserialize.__func__
def keep(cls, cg, state):
    library = unserialize(cls, cg, state)
    if state[1] == "object":
        kept.append((library, state[2][0]))
    return library
codegen.CPUCodeLibrary._unserialize = classmethod(keep)
scene, res, spp = {scene!r}, {res}, {spp}
if scene == "cornell":
    import checkout
    from ovtigre.core import Renderer, RenderSettings
    from ovtigre.core.demo_scenes import cornell_box
    Renderer(cornell_box(), RenderSettings(samples=1, threads=1), 8, 8).render()
    Renderer(cornell_box(), RenderSettings(samples=spp, seed=0, threads=1), res, res).render()
else:
    import bpy, checkout
    from pathlib import Path
    import bench_vs_cycles as bench
    from ovtigre.testkit import blender_scenes as bs
    for n in (1, spp):
        s = bench.build(scene, res)
        bs.configure_ovtigre(s, n, 0, sampler="sobol")
        s.ovtigre.variance_pass, s.ovtigre.threads = False, 1
        bs.render_exr(s, Path({out!r}) / "render.exr")
symbols, objects = [], []
for i, (library, obj) in enumerate(kept):
    path = os.path.join({out!r}, f"kernel{{i}}.o")
    open(path, "wb").write(obj)
    found = []
    listing = subprocess.run(["nm", "--defined-only", "-S", path], capture_output=True, text=True).stdout
    for line in listing.splitlines():
        p = line.split()
        if len(p) == 4 and p[2] in "tTwW":
            found.append((int(p[0], 16), int(p[1], 16), p[3]))
    for value, _, name in found:
        address = library._codegen._engine.get_function_address(name)
        if address:
            base = address - value
            objects.append({{"path": path, "base": base}})
            symbols += [f"{{base + v:x}} {{size:x}} {{n}}" for v, size, n in found]
            break
open(f"/tmp/perf-{{os.getpid()}}.map", "w").write("\n".join(symbols) + "\n")
json.dump(objects, open(os.path.join({out!r}, "objects.json"), "w"))
"""


def short(name):
    """ovtigre.core.kernel.integrator.megakernel.trace_path from its mangled name."""
    m = re.search(r"kernel\d+(.*?)B\d", name)
    return re.sub(r"\d+", ".", m.group(1)) if m else name[:60]


def kind(mnemonic, operands):
    parts = operands.split(",")
    if mnemonic.startswith("push"):
        return "push"
    if "mov" in mnemonic and "(%rsp)" in parts[-1]:
        return "stack store"
    if "mov" in mnemonic and "(%rsp)" in parts[0]:
        return "stack load"
    return "call" if mnemonic.startswith("call") else "other"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--scene", default="cornell")
    p.add_argument("--res", type=int, default=256)
    p.add_argument("--spp", type=int, default=16)
    p.add_argument("--top", type=int, default=30)
    p.add_argument("--keep", help="a folder to keep the object files and perf data in, with samples.tsv: each "
                                  "compiled sample's function, offset in it and instruction")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        out = args.keep or scratch
        os.makedirs(out, exist_ok=True)
        child = _CHILD.format(tools=str(ROOT / "tools"), bench=str(ROOT / "bench"), scene=args.scene, res=args.res,
                              spp=args.spp, out=out)
        data = os.path.join(out, "perf.data")
        subprocess.run(["perf", "record", "-q", "-F", "2000", "-o", data, sys.executable, "-c", child], check=True)
        objects = json.load(open(os.path.join(out, "objects.json")))
        ranges, code = [], {}
        for o in objects:
            listing = subprocess.run(["nm", "--defined-only", "-S", o["path"]], capture_output=True, text=True).stdout
            for line in listing.splitlines():
                f = line.split()
                if len(f) == 4 and f[2] in "tTwW":
                    ranges.append((o["base"] + int(f[0], 16), int(f[1], 16), f[3]))
            dis = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-j", ".ltext", o["path"]],
                                 capture_output=True, text=True).stdout
            for line in dis.splitlines():
                m = re.match(r"\s*([0-9a-f]+):\s*(\S+)\s*(.*)", line)
                if m:
                    code[o["base"] + int(m.group(1), 16)] = (m.group(2), m.group(3))
        ranges.sort()
        starts, addresses = [r[0] for r in ranges], sorted(code)
        samples = subprocess.run(["perf", "script", "-i", data, "-F", "ip,dso"], capture_output=True,
                                 text=True).stdout.splitlines()
    by_function, by_kind, other = collections.Counter(), collections.Counter(), collections.Counter()
    stack_by_function = collections.Counter()
    dump = open(os.path.join(args.keep, "samples.tsv"), "w") if args.keep else None
    for line in samples:
        f = line.split(None, 1)
        if len(f) < 2:
            continue
        ip = int(f[0], 16)
        i = bisect.bisect_right(starts, ip) - 1
        if i >= 0 and ip < ranges[i][0] + ranges[i][1]:
            at = addresses[bisect.bisect_right(addresses, ip) - 1]
            name, k = short(ranges[i][2]), kind(*code[at])
            by_function[name] += 1
            by_kind[k] += 1
            if dump:
                dump.write(f"{name}\t{at - ranges[i][0]:x}\t{code[at][0]} {code[at][1]}\n")
            if k in ("stack load", "stack store", "push"):
                stack_by_function[name] += 1
        elif "embree" in f[1] or "libm." in f[1]:
            other["Embree" if "embree" in f[1] else "libm"] += 1
    if dump:
        dump.close()
    jit = sum(by_function.values())
    total = jit + sum(other.values())
    print(f"{args.scene} {args.res}x{args.res} @ {args.spp} spp, one thread: {total} samples in compiled code, "
          f"Embree and libm (Python and start-up left out)")
    print("  " + ", ".join(f"{name} {100 * n / total:.1f}%" for name, n in [("compiled", jit), *other.most_common()]))
    print("  compiled code's samples by instruction: " + ", ".join(f"{k} {100 * n / jit:.1f}%"
                                                                   for k, n in by_kind.most_common()))
    print("  share of all samples, then the share of the function's own on stack traffic (loads, stores, pushes):")
    for name, n in by_function.most_common(args.top):
        print(f"  {100 * n / total:5.1f}%  stack {100 * stack_by_function[name] / n:3.0f}%  {name}")


if __name__ == "__main__":
    main()
