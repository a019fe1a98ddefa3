"""core/kernel/inliner.py: numba's inline="always" with each kernel translated once.

The claims: a kept translation is handed out again, never changed by the splices that copy it,
and dropped once the outermost compile ends; kernels compiled through it are numba's own (the same
machine code and the same results as with OVTIGRE_PLAIN_INLINER=1, each compiled cold in a fresh
process, up to the translation counters in symbol names); and it stays out of the way of a numba it
was not checked against."""
import json
import os
import subprocess
import sys
import types
from pathlib import Path

from ovtigre.core.kernel import inliner, jit

ROOT = Path(__file__).resolve().parents[2]


def _dump(func_ir):
    import io
    out = io.StringIO()
    func_ir.dump(file=out)
    return out.getvalue()


def _worker():
    from numba.core import compiler
    from numba.core.inline_closurecall import InlineWorker
    from numba.core.registry import cpu_target
    flags = compiler.Flags()
    flags.nrt = False
    return InlineWorker(cpu_target.typing_context, cpu_target.target_context, {}, object(), flags, None)


def test_a_kept_translation_is_handed_out_again_and_left_unchanged():
    jit.numba_module()
    assert inliner._state["installed"]
    from ovtigre.core.kernel.sample import warp
    worker = _worker()
    disk = worker.run_untyped_passes(warp.concentric_disk.py_func)
    def variables(func_ir):
        return {name for b in func_ir.blocks.values() for name in b.scope.localvars._con}
    before = _dump(disk), variables(disk)
    reused = inliner.counts["reused"]
    # the batch kernel splices concentric_disk, regular_polygon (which calls it too) and the others
    batch = worker.run_untyped_passes(warp.warp_batch.py_func)
    assert worker.run_untyped_passes(warp.concentric_disk.py_func) is disk
    assert worker.run_untyped_passes(warp.warp_batch.py_func) is batch
    assert inliner.counts["reused"] >= reused + 2
    assert (_dump(disk), variables(disk)) == before
    from numba.core import ir
    called = [batch.get_definition(e.func) for b in batch.blocks.values() for e in b.find_exprs("call")]
    names = {d.name for d in called if isinstance(d, (ir.Global, ir.FreeVar))}
    assert not names & {"concentric_disk", "regular_polygon", "uniform_cone"}, names   # all spliced in


_PROBE = """
import hashlib, json, re, sys
sys.path.insert(0, sys.argv[2])
import checkout
from ovtigre.core.kernel import jit, inliner
jit.configure(sys.argv[1])
import numpy as np
from ovtigre.core.kernel.sample import warp
rng = np.random.default_rng(3)
u = rng.random((512, 2))
digest = hashlib.sha1()
asm = []
for kind in range(6):
    out = np.zeros((512, 3))
    warp.warp_batch(kind, u, rng.random(512), 5, 0.3, out)
    digest.update(out.tobytes())
n = rng.normal(size=(256, 3))
n /= np.linalg.norm(n, axis=1, keepdims=True)
local = rng.normal(size=(256, 3))
t, b, w = np.zeros((256, 3)), np.zeros((256, 3)), np.zeros((256, 3))
warp.frame_batch(n, local, t, b, w)
digest.update(t.tobytes() + b.tobytes() + w.tobytes())
for kernel in (warp.warp_batch, warp.frame_batch):
    asm += [kernel.inspect_asm(sig) for sig in kernel.signatures]
# numba numbers each translation in the mangled names of what it compiles (B2v9): the count differs
asm = [re.sub(r"B[0-9]+v[0-9]+(?=B)", "Bv", a) for a in asm]
print(json.dumps(dict(installed=inliner._state["installed"], counts=dict(inliner.counts), kept=len(inliner._kept),
                      results=digest.hexdigest(), asm=hashlib.sha1("".join(asm).encode()).hexdigest())))
"""


def test_kernels_compiled_through_kept_translations_are_numbas_own(tmp_path):
    def run(plain):
        env = {**os.environ, "OVTIGRE_PLAIN_INLINER": "1" if plain else "0"}
        out = subprocess.run([sys.executable, "-c", _PROBE, str(tmp_path / ("plain" if plain else "kept")),
                              str(ROOT / "tools")], capture_output=True, text=True, check=True, env=env)
        return json.loads(out.stdout.strip().splitlines()[-1])

    plain, kept = run(True), run(False)
    assert not plain["installed"] and plain["counts"] == {}
    assert kept["installed"] and kept["counts"]["reused"] > 0 and kept["counts"]["translated"] > 0
    assert kept["kept"] == 0                    # dropped once the compiles ended
    assert kept["results"] == plain["results"]
    assert kept["asm"] == plain["asm"]


def test_an_unchecked_numba_compiles_as_before(monkeypatch):
    monkeypatch.setattr(inliner, "_state", {"installed": False})
    inliner.install(types.SimpleNamespace(__version__="0.69.0"))
    assert not inliner._state["installed"]
    monkeypatch.setenv("OVTIGRE_PLAIN_INLINER", "1")
    inliner.install(types.SimpleNamespace(__version__="0.68.1"))
    assert not inliner._state["installed"]
