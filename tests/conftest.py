"""Test setup: makes the checkout importable as ``ovtigre``; Blender fixtures."""
import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import checkout_path  # noqa: E402,F401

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
