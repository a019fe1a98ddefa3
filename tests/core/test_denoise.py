"""The OIDN binding (core/denoise.py) on the library the bpy wheel ships: it denoises, reports progress,
honours a cancel and keeps working after one, and says clearly where it looked when there is none."""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from ovtigre.core.denoise import DenoiseCancelled, Denoiser, DenoiserUnavailable

BLENDER_LIB = Path(importlib.util.find_spec("bpy").origin).parent / "lib"


@pytest.fixture(scope="module")
def denoiser():
    return Denoiser([BLENDER_LIB])


def _noisy_flat(rng, shape=(96, 128)):
    """A flat grey wall, albedo 0.5 and normal +z, with independent noise of sigma 0.1 per pixel."""
    clean = np.full((*shape, 3), 0.5, np.float32)
    return clean, clean + rng.normal(0.0, 0.1, clean.shape).astype(np.float32)


def test_denoising_a_flat_wall_removes_most_of_its_noise(denoiser):
    clean, noisy = _noisy_flat(np.random.default_rng(1))
    normal = np.zeros_like(clean)
    normal[..., 2] = 1.0
    progress = []
    out = denoiser.denoise(noisy, np.full_like(clean, 0.5), normal, progress=progress.append)
    assert out.shape == clean.shape and out.dtype == np.float32
    assert np.mean((out - clean) ** 2) < 0.1 * np.mean((noisy - clean) ** 2)
    assert abs(out.mean() - noisy.mean()) < 0.01 * noisy.mean()
    assert progress and progress[-1] == pytest.approx(1.0) and progress == sorted(progress)


def test_a_cancel_stops_it_and_the_device_still_works(denoiser):
    clean, noisy = _noisy_flat(np.random.default_rng(2))
    with pytest.raises(DenoiseCancelled):
        denoiser.denoise(noisy, should_stop=lambda: True)
    out = denoiser.denoise(noisy, should_stop=lambda: False)
    assert np.mean((out - clean) ** 2) < 0.2 * np.mean((noisy - clean) ** 2)


def test_a_normal_needs_an_albedo(denoiser):
    img = np.zeros((8, 8, 3), np.float32)
    with pytest.raises(ValueError, match="albedo"):
        denoiser.denoise(img, normal=img)


def test_no_library_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.delenv("OVTIGRE_OIDN", raising=False)
    with pytest.raises(DenoiserUnavailable, match=f"not found .*{tmp_path}"):
        Denoiser([tmp_path])
    broken = tmp_path / "libOpenImageDenoise.so.2"
    broken.write_bytes(b"not a library")
    monkeypatch.setenv("OVTIGRE_OIDN", str(broken))
    with pytest.raises(DenoiserUnavailable, match="not a library|invalid ELF|file too short|cannot"):
        Denoiser([])
