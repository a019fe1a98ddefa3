"""Test setup: makes the checkout importable as ``ovtigre``; Blender fixtures.

tests/core/ needs no bpy (``make test-core``); tests/blender/ drives Blender. The statistics the tests
share live in tests/stats_util.py; the scene builders in the package (``ovtigre.testkit``).
"""
import os
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
sys.path[:0] = [str(TESTS.parent / "tools"), str(TESTS)]
import checkout  # noqa: E402,F401  (the checkout as package 'ovtigre')

FULL = os.environ.get("OVTIGRE_FULL_TESTS") == "1"


def pytest_configure(config):
    config.addinivalue_line("markers", "blender: needs the bpy module")
    config.addinivalue_line("markers", "full: long test, run with OVTIGRE_FULL_TESTS=1 (make test-full)")


def pytest_collection_modifyitems(config, items):
    if FULL:
        return
    skip = pytest.mark.skip(reason="long test; run with OVTIGRE_FULL_TESTS=1 (make test-full)")
    for item in items:
        if "full" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def bpy_module():
    import bpy  # a hard requirement: the test environment always has it

    import ovtigre
    if not hasattr(bpy.types.Scene, "ovtigre"):
        ovtigre.register()
    return bpy


@pytest.fixture(autouse=True)
def every_sample_is_finite_and_non_negative(monkeypatch):
    """Sanity on every render in the suite: no NaN, Inf or negative sample reaches a film (the
    megakernel's film stage counts both, per call of PathTracer.trace)."""
    from ovtigre.core.integrators import path
    seen = {"nonfinite": 0, "negative": 0}
    original = path.PathTracer.trace

    def checked(self, window, width, height, first_sample, count, film, *args, **kwargs):
        before = film.nonfinite_samples, film.negative_samples
        finished = original(self, window, width, height, first_sample, count, film, *args, **kwargs)
        seen["nonfinite"] += film.nonfinite_samples - before[0]
        seen["negative"] += film.negative_samples - before[1]
        return finished
    monkeypatch.setattr(path.PathTracer, "trace", checked)
    yield
    assert seen == {"nonfinite": 0, "negative": 0}, f"bad samples reached the film: {seen}"
