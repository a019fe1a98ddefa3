"""Compatibility smoke test: the oldest supported Blender (bpy 4.2, Python 3.11) renders the
Cornell box with Ovtigre, and it agrees with the Cycles reference (same block z-test as
test_vs_cycles). The environment is bootstrapped like the main one (.venv-bpy42)."""
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
VENV = ROOT / ".venv-bpy42"


@pytest.fixture(scope="module")
def bpy42_python():
    r = subprocess.run(["bash", str(ROOT / "tools" / "bootstrap.sh"), ".venv-bpy42", "3.11",
                        "requirements-bpy42.txt"], capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, f"could not bootstrap bpy 4.2: {r.stderr[-2000:]}"
    return VENV / "bin" / "python"


def test_bpy42_renders_cornell_like_cycles(bpy42_python, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.core.metrics import block_ztest, two_seed_variance
    out = tmp_path / "cornell.npz"
    script = ROOT / "tests" / "blender" / "compat_render.py"
    # The first render in .venv-bpy42 compiles the kernels cold (about 7 minutes of one core): the
    # timeout only guards against a hang.
    r = subprocess.run([str(bpy42_python), str(script), "cornell", str(out), "128"],
                       capture_output=True, text=True, timeout=1500)
    assert r.returncode == 0, r.stderr[-3000:]
    d = np.load(out)
    assert str(d["version"]).startswith("4.2")
    refs = ROOT / "references"
    ra, rb = read_exr_rgb(refs / "cornell_a.exr"), read_exr_rgb(refs / "cornell_b.exr")
    t = block_ztest(0.5 * (d["img1"] + d["img2"]), 0.25 * (d["var1"] + d["var2"]),
                    0.5 * (ra + rb), two_seed_variance(ra, rb))
    assert t.passed(min_fraction=0.98, mean_tolerance=0.015), str(t)


def test_bpy42_nishita_sky_is_cycles_sky(bpy42_python, tmp_path):
    """Blender 4's default sky, Nishita (core/shader/sky.py), against Cycles 4.2 value for value in
    every view of tests/blender/compat_sky.py (four wide views and the sun disc, four settings), with
    test_sky_vs_cycles' claim: 99% of the pixels within 0.3% plus 2% of the change to the next pixel.
    Another setting's sky breaks it (the claim can fail)."""
    from ovtigre.testkit.probe import agreement
    out = tmp_path / "sky.npz"
    r = subprocess.run([str(bpy42_python), str(ROOT / "tests" / "blender" / "compat_sky.py"), str(out)],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    d = np.load(out)
    assert str(d["version"]).startswith("4.2")
    views = sorted({key.rsplit("/", 1)[0] for key in d.files if key.count("/") == 2})
    assert len(views) == 20
    for view in views:
        cycles = d[f"{view}/CYCLES"]
        assert cycles.max() > 0.0 or view.endswith(("/up", "/down")), f"{view}: Cycles renders it black"
        within = agreement(d[f"{view}/OVTIGRE"], cycles, 3e-3)
        assert within >= 0.99, f"{view}: {within:.3f} of the pixels agree"
    assert agreement(d["default/towards/OVTIGRE"], d["every-parameter/towards/CYCLES"], 3e-3) < 0.5
