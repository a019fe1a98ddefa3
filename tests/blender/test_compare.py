"""Compare with Cycles: the command and the operator."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.blender
ROOT = Path(__file__).resolve().parents[2]
CLI = [sys.executable, str(ROOT / "tools" / "ovtigre_cli.py")]


def _figures_are_sane(report):
    for needle in ("Verdict:", "sync time", "render time", "samples/s", "within 4 sigma", "mean ratio"):
        assert needle in report, needle


def test_operator_on_the_cornell_box_is_indistinguishable(bpy_module, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    bs.cornell()
    out = tmp_path / "cmp"
    assert bpy_module.ops.ovtigre.compare_with_cycles(samples=64, reference_samples=256,
                                                       output_dir=str(out)) == {"FINISHED"}
    report = (out / "report.md").read_text()
    assert "Verdict: statistically indistinguishable" in report
    _figures_are_sane(report)
    assert "relMSE vs reference" in report and "efficiency ratio 1/(relMSE x time), Ovtigre/Cycles:" in report
    for name in ("ovtigre.exr", "cycles.exr", "reference.exr", "strip.png", "difference.png"):
        assert (out / name).stat().st_size > 0
    assert any(i.filepath.endswith("strip.png") for i in bpy_module.data.images)


def test_settings_are_restored(bpy_module, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.render.engine = "CYCLES"
    scene.cycles.samples, scene.ovtigre.samples = 17, 23
    bpy_module.ops.ovtigre.compare_with_cycles(samples=8, output_dir=str(tmp_path))
    assert (scene.render.engine, scene.cycles.samples, scene.ovtigre.samples) == ("CYCLES", 17, 23)


def test_a_dimmer_lamp_in_ovtigre_differs(bpy_module, tmp_path, monkeypatch):
    """Ovtigre's sync is patched to see the lamp at 0.9x power; Cycles renders it as is."""
    from ovtigre.addon.compare import compare_scene
    from ovtigre.addon.sync import export
    from ovtigre.testkit import blender_scenes as bs
    original = export.sync_light

    def dimmer(*args, **kwargs):
        light = original(*args, **kwargs)
        light.power = tuple(0.9 * np.asarray(light.power))
        return light
    monkeypatch.setattr(export, "sync_light", dimmer)
    result, files = compare_scene(bs.cornell(), tmp_path, samples=64)
    assert not result.indistinguishable
    assert result.verdict.startswith("Verdict: differs") and "region x" in result.verdict
    assert np.all(result.test.mean_ratio < 0.95)


def test_command_reports_unsupported_features_first(bpy_module, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.objects["TallBlock"].is_holdout = True
    blend = tmp_path / "holdout.blend"
    bpy_module.ops.wm.save_as_mainfile(filepath=str(blend))
    r = subprocess.run(CLI + ["compare", str(blend), "--samples", "8", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    report = (tmp_path / "o" / "report.md").read_text()
    assert report.index("Unsupported features") < report.index("Verdict:")
    assert "TallBlock: the object's Holdout is not supported yet" in report


def test_command_without_camera(bpy_module, tmp_path):
    from ovtigre.testkit import blender_scenes as bs
    blend = bs.save_without_camera(tmp_path / "nocam.blend")
    r = subprocess.run(CLI + ["compare", str(blend)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 3 and "no camera" in r.stderr


def test_direct_compares_with_cycles_at_no_bounces_and_other_methods_are_flagged(bpy_module, tmp_path):
    from ovtigre.addon.compare import compare_scene
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.ovtigre.method = "DIRECT"
    result, _ = compare_scene(scene, tmp_path / "direct", samples=64)
    assert result.indistinguishable, result.verdict
    scene.ovtigre.method = "WHITTED"
    result, files = compare_scene(scene, tmp_path / "whitted", samples=16)
    assert not result.indistinguishable
    assert any("no Cycles counterpart" in w for w in result.warnings)
