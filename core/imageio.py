"""Image files: read RGB from EXR (ours or Blender's), write 8-bit sRGB PNG previews."""
import struct
import zlib

import numpy as np


def read_exr_pass(path, name):
    """Pass ``name`` (RGB) of a multi-layer EXR written by Film or by Blender, bottom row first, (H, W, 3)."""
    import OpenEXR
    keys = (f"ViewLayer.{name}", f"ViewLayer.{name}.RGB", f"ViewLayer.{name}.RGBA", f"{name}.RGB", f"{name}.RGBA")
    with OpenEXR.File(str(path)) as f:
        for part in f.parts:
            for key, c in part.channels.items():
                if key in keys:
                    return np.asarray(c.pixels, np.float64)[::-1, :, :3].copy()
    raise KeyError(f"{path}: no pass {name!r}")


def read_exr_rgb(path):
    """The RGB image of an EXR written by Film or by Blender, bottom row first, (H, W, 3)."""
    import OpenEXR
    with OpenEXR.File(str(path)) as f:
        ch = f.channels()
        for key in ("RGB", "RGBA", "ViewLayer.Combined.RGBA", "Combined.RGBA", "ViewLayer.Combined"):
            if key in ch:
                return np.asarray(ch[key].pixels, np.float64)[::-1, :, :3].copy()
        singles = [ch[k].pixels for k in ("R", "G", "B") if k in ch]
        if len(singles) == 3:
            return np.stack(singles, -1).astype(np.float64)[::-1].copy()
        raise KeyError(f"{path}: no RGB channels among {sorted(ch)}")


def srgb_encode(linear):
    x = np.clip(np.nan_to_num(linear, nan=0.0), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def write_png(path, linear_rgb, exposure=0.0):
    """Write a linear (H, W, 3) image, bottom row first, as an sRGB PNG."""
    img = srgb_encode(np.asarray(linear_rgb, np.float64)[..., :3] * 2.0 ** exposure)[::-1]
    a = (img * 255 + 0.5).astype(np.uint8)
    h, w, _ = a.shape
    raw = b"".join(b"\x00" + a[y].tobytes() for y in range(h))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def write_rgb_exr(path, linear_rgb):
    """A float32 RGB EXR of a (H, W, 3) image, bottom row first."""
    import OpenEXR
    img = np.ascontiguousarray(np.asarray(linear_rgb, np.float32)[::-1, :, :3])
    with OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                      {"RGB": img}) as f:
        f.write(str(path))


def diverging_colors(x, limit):
    """Signed values -> blue (negative), white (zero), red (positive); linear RGB, (H, W, 3)."""
    t = np.clip(np.nan_to_num(x) / limit, -1.0, 1.0)[..., None]
    white, red, blue = np.ones(3), np.array([0.8, 0.02, 0.02]), np.array([0.02, 0.05, 0.8])
    return np.where(t >= 0, white + t * (red - white), white - t * (blue - white))
