"""The final render's denoiser: Open Image Denoise from Blender's own libraries (core/denoise.py)."""
from pathlib import Path

import bpy

from ..core.denoise import DenoiseCancelled, Denoiser, DenoiserUnavailable

_cache = {}


def library_dirs():
    """Where Blender keeps its shared libraries: <version>/../lib (Linux, macOS and the bpy module),
    blender.shared (Windows), and the directory of the executable."""
    local = Path(bpy.utils.resource_path("LOCAL")).parent
    dirs = [local / "lib", local / "blender.shared", local]
    if bpy.app.binary_path:
        exe = Path(bpy.app.binary_path).parent
        dirs += [exe / "lib", exe]
    return dirs


def denoiser():
    """The process's Denoiser, made once; raises DenoiserUnavailable (with where it looked) each time
    it is asked for when OIDN cannot be loaded."""
    dirs = tuple(library_dirs())
    if dirs not in _cache:
        try:
            _cache[dirs] = Denoiser(dirs)
        except DenoiserUnavailable as e:
            _cache[dirs] = e
    if isinstance(_cache[dirs], Exception):
        raise _cache[dirs]
    return _cache[dirs]


__all__ = ["DenoiseCancelled", "DenoiserUnavailable", "denoiser", "library_dirs"]
