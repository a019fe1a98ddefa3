"""Denoising with Intel Open Image Denoise, through its C API (ctypes) on the library Blender ships.

Blender (and the bpy module) carry OIDN 2.x as a shared library next to their own, on every platform,
for the compositor's Denoise node and Cycles; using it costs no download and no wheel (pyoidn's are
49-88 MB), and is the same denoiser and the same weights a Cycles user gets. The core does not import
bpy: the add-on says where Blender's libraries are (``library_dirs``), and ``OVTIGRE_OIDN`` may name a
library file.

Denoising follows OIDN's recommendation for the best quality: the albedo and normal auxiliaries are
first denoised themselves (prefiltered), then the colour is filtered with ``cleanAux`` set, as an HDR
image. Images are (H, W, 3) float arrays; the result is float32.
"""
import ctypes
import os
import sys
import threading
from pathlib import Path

import numpy as np

ENV_LIBRARY = "OVTIGRE_OIDN"
_FORMAT_FLOAT3 = 3                   # OIDNFormat
_DEVICE_CPU = 1                      # OIDNDeviceType
_QUALITY_HIGH = 6                    # OIDNQuality


# bool (*OIDNProgressMonitorFunction)(void* userPtr, double n): return false to cancel.
_PROGRESS = ctypes.CFUNCTYPE(ctypes.c_bool, ctypes.c_void_p, ctypes.c_double)


class DenoiseCancelled(Exception):
    """``should_stop`` asked OIDN to stop; no image came out."""


class DenoiserUnavailable(RuntimeError):
    """Open Image Denoise could not be loaded or run; the message says where it was looked for."""


def library_names(platform=sys.platform):
    if platform.startswith("win"):
        return ["OpenImageDenoise.dll"]
    if platform == "darwin":
        return ["libOpenImageDenoise.2.dylib", "libOpenImageDenoise.dylib"]
    return ["libOpenImageDenoise.so.2", "libOpenImageDenoise.so"]


def find_library(library_dirs=()):
    """Paths to try, in order: $OVTIGRE_OIDN, then each OIDN name in each of ``library_dirs``."""
    candidates = [os.environ[ENV_LIBRARY]] if os.environ.get(ENV_LIBRARY) else []
    for d in library_dirs:
        candidates += [str(Path(d) / name) for name in library_names()]
    return [c for c in candidates if Path(c).is_file()]


def _bind(lib):
    p, s, i, b = ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_bool
    size = ctypes.c_size_t
    signatures = {
        "oidnNewDevice": (p, [i]), "oidnCommitDevice": (None, [p]), "oidnReleaseDevice": (None, [p]),
        "oidnGetDeviceError": (i, [p, ctypes.POINTER(s)]),
        "oidnNewFilter": (p, [p, s]), "oidnCommitFilter": (None, [p]), "oidnExecuteFilter": (None, [p]),
        "oidnReleaseFilter": (None, [p]), "oidnSetFilterBool": (None, [p, s, b]),
        "oidnSetFilterInt": (None, [p, s, i]),
        "oidnSetSharedFilterImage": (None, [p, s, p, i, size, size, size, size, size]),
        "oidnSetFilterProgressMonitorFunction": (None, [p, _PROGRESS, p]),
    }
    for name, (restype, argtypes) in signatures.items():
        fn = getattr(lib, name)
        fn.restype, fn.argtypes = restype, argtypes
    return lib


class Denoiser:
    """An OIDN CPU device on the first library of ``find_library(library_dirs)`` that loads."""

    def __init__(self, library_dirs=()):
        tried = find_library(library_dirs)
        errors = []
        for path in tried:
            try:
                self.lib = _bind(ctypes.CDLL(path))
                self.path = path
                break
            except (OSError, AttributeError) as e:
                errors.append(f"{path}: {e}")
        else:
            where = ", ".join(str(d) for d in library_dirs) or "no directory"
            detail = f" ({'; '.join(errors)})" if errors else ""
            raise DenoiserUnavailable(f"Open Image Denoise was not found (looked for {library_names()[0]} in "
                                      f"{where}, and ${ENV_LIBRARY}){detail}")
        self.device = self.lib.oidnNewDevice(_DEVICE_CPU)
        if not self.device:
            raise DenoiserUnavailable(f"Open Image Denoise ({self.path}) could not create a CPU device")
        self.lib.oidnCommitDevice(self.device)
        self._check("creating the device")
        self._cancelled = False
        self._lock = threading.Lock()     # one image at a time: the final render's and the viewport's

    def _check(self, doing):
        message = ctypes.c_char_p()
        if self.lib.oidnGetDeviceError(self.device, ctypes.byref(message)) != 0:
            text = message.value.decode(errors="replace") if message.value else "unknown error"
            raise DenoiserUnavailable(f"Open Image Denoise failed {doing}: {text}")

    def _filter(self, images, output, monitor=None, **options):
        """Run one "RT" filter: ``images`` {name: (H, W, 3) float32 C-contiguous}, into ``output``;
        ``monitor`` (a _PROGRESS) is OIDN's progress callback, whose False cancels."""
        f = self.lib.oidnNewFilter(self.device, b"RT")
        try:
            if monitor is not None:
                self.lib.oidnSetFilterProgressMonitorFunction(f, monitor, None)
            h, w = output.shape[:2]
            for name, img in {**images, "output": output}.items():
                self.lib.oidnSetSharedFilterImage(f, name.encode(), img.ctypes.data, _FORMAT_FLOAT3, w, h, 0, 0, 0)
            for name, value in options.items():
                self.lib.oidnSetFilterBool(f, name.encode(), bool(value))
            self.lib.oidnSetFilterInt(f, b"quality", _QUALITY_HIGH)
            self.lib.oidnCommitFilter(f)
            self._check("setting up a filter")
            self.lib.oidnExecuteFilter(f)
            if self._cancelled:
                self.lib.oidnGetDeviceError(self.device, ctypes.byref(ctypes.c_char_p()))   # clears "cancelled"
                raise DenoiseCancelled("denoising was cancelled")
            self._check("filtering")
        finally:
            self.lib.oidnReleaseFilter(f)
        return output

    def denoise(self, color, albedo=None, normal=None, should_stop=None, progress=None):
        """The denoised colour, (H, W, 3) float32. ``albedo`` and ``normal`` (same shape) guide it; both
        are prefiltered first, as OIDN recommends for final frames. OIDN asks ``should_stop()`` as it
        goes (raising DenoiseCancelled when it returns True) and reports ``progress(fraction)``."""
        # One image at a time; a caller that is told to stop while it waits stops waiting.
        while not self._lock.acquire(timeout=0.05):
            if should_stop is not None and should_stop():
                raise DenoiseCancelled("denoising was cancelled")
        try:
            return self._denoise(color, albedo, normal, should_stop, progress)
        finally:
            self._lock.release()

    def _denoise(self, color, albedo, normal, should_stop, progress):
        self._cancelled = False
        steps = 1 + (albedo is not None) + (normal is not None)
        done = [0]

        def report(_, fraction):
            if progress is not None:
                progress(min((done[0] + fraction) / steps, 1.0))
            if should_stop is not None and should_stop():
                self._cancelled = True
            return not self._cancelled

        monitor = _PROGRESS(report) if should_stop is not None or progress is not None else None

        def buffer(img):
            return np.ascontiguousarray(np.nan_to_num(np.asarray(img), nan=0.0, posinf=0.0, neginf=0.0),
                                        np.float32)

        images = {"color": buffer(color)}
        if normal is not None and albedo is None:
            raise ValueError("OIDN's RT filter takes a normal only together with an albedo")
        for name, aux in (("albedo", albedo), ("normal", normal)):
            if aux is not None:
                images[name] = self._filter({name: buffer(aux)}, np.empty_like(images["color"]), monitor)
                done[0] += 1
        return self._filter(images, np.empty_like(images["color"]), monitor, hdr=True, cleanAux=len(images) > 1)

    def film(self, film, should_stop=None, progress=None):
        """The denoised mean of a core Film, guided by its albedo and normal AOVs."""
        return self.denoise(film.mean(), film.aov("albedo"), film.aov("normal"), should_stop, progress)

    def close(self):
        if getattr(self, "device", None):
            self.lib.oidnReleaseDevice(self.device)
            self.device = None

    def __del__(self):
        self.close()
