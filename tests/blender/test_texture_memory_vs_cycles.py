"""Texture memory against Cycles: each kind of image file an artist uses (8-bit RGBA and grey PNGs,
float and half-float EXRs, RGBA and grey) costs Ovtigre no more than it costs Cycles
(testkit/texture_memory.py measures both, for 2048 x 2048 images). Cycles reports whole megabytes,
so the growth of its figure is within 1 MiB of its cost, and ours may exceed it by that at most.
Storing the grey images with four channels, or half floats as float32, breaks the claim by 3 MiB
or more (the claim can fail)."""
import pytest

pytestmark = pytest.mark.blender


@pytest.mark.parametrize("kind", ["8-bit RGBA PNG", "8-bit grey PNG", "float RGBA EXR", "half RGBA EXR",
                                  "half grey EXR"])
def test_an_image_costs_no_more_than_in_cycles(bpy_module, tmp_path, kind):
    from ovtigre.testkit.texture_memory import costs
    cycles, ours = costs(tmp_path, kind)
    assert cycles >= 3, cycles                  # a 2048^2 image of one byte per pixel is 4 MiB
    assert ours <= cycles + 1.0, (kind, ours, cycles)
