"""A scene's textures and baked tables (ramps, curves), shared by its shader programs.

Images keep their bit depth: 8-bit images stay bytes (sRGB ones decoded on lookup, after filtering,
as Cycles does), float images are float32, or half floats where that loses nothing (a half EXR's
pixels); grey opaque images keep one channel. Pixels are rows from the bottom row up."""
import numpy as np

from ..kernel.shader.ops import (
    MAX_ATTRIBUTES,
    N_TEX,
    POOL_BYTES,
    POOL_FLOATS,
    POOL_HALVES,
    TABLE_SIZE,
    TEX_CHANNELS,
    TEX_HEIGHT,
    TEX_OFFSET,
    TEX_POOL,
    TEX_SRGB,
    TEX_WIDTH,
)

# Object Info's values, and the object's transform, travel as mesh attributes of reserved names (no
# mesh can have them), RGBA each, filled per object instance at export: (location, random), (colour,
# alpha), (pass index, 0, 0, 0), and the rows of [M | t] (object to world).
OBJECT_LOCATION_RANDOM = "\x00object location, random"
OBJECT_COLOR = "\x00object color"
OBJECT_INDEX = "\x00object index"
OBJECT_MATRIX = ("\x00object matrix row 0", "\x00object matrix row 1", "\x00object matrix row 2")
OBJECT_INFO = (OBJECT_LOCATION_RANDOM, OBJECT_COLOR, OBJECT_INDEX, *OBJECT_MATRIX)
# The Attribute node's other types, per name: the prefix of its reserved name.
ATTRIBUTE_SCOPES = {"OBJECT": "\x00object attribute ", "INSTANCER": "\x00instancer attribute ",
                    "VIEW_LAYER": "\x00view layer attribute "}


def per_instance(name):
    """Whether attribute ``name`` is filled per object instance (Object Info, the transform, the
    Attribute node's Object, Instancer and View Layer types) rather than read from the mesh."""
    return name in OBJECT_INFO or name.startswith(tuple(ATTRIBUTE_SCOPES.values()))


class ShaderLibrary:
    def __init__(self):
        self._bytes, self._floats, self._tables = [], [], []
        self._byte_size = self._float_size = self._table_size = 0
        self._tex_rows = []
        self._keys = {}
        self.names = []
        self.attributes = []        # mesh attribute names the programs read, in CTX_ATTRIBUTES order

    def attribute(self, name):
        """The index of mesh attribute ``name`` ("" the render colour attribute), or None past
        MAX_ATTRIBUTES."""
        if name not in self.attributes:
            if len(self.attributes) >= MAX_ATTRIBUTES:
                return None
            self.attributes.append(name)
        return self.attributes.index(name)

    def find(self, key):
        """The texture id of the image stored under ``key``, or None."""
        return self._keys.get(key)

    def image(self, key, pixels, srgb=False, name=None):
        """The texture id of ``pixels`` (H, W, 4) uint8 or float; ``key`` identifies the image (one
        image used by many nodes is stored once). Stored no larger than Cycles stores it, and
        losslessly: one channel where the image is grey and opaque, float images whose every value
        a half float holds (a half EXR's) as halves."""
        if key in self._keys:
            return self._keys[key]
        pixels = np.asarray(pixels)
        h, w = pixels.shape[:2]
        channels = 1 if _grey_opaque(pixels) else 4
        pixels = pixels[..., :channels]
        if pixels.dtype == np.uint8:
            row = self._store_bytes(np.ascontiguousarray(pixels, np.uint8), POOL_BYTES)
        else:
            floats = np.ascontiguousarray(pixels, np.float32)
            if _halves_hold(floats):
                row = self._store_bytes(floats.astype("<f2"), POOL_HALVES)
            else:
                row = (POOL_FLOATS, self._float_size)
                self._floats.append(floats.reshape(-1))
                self._float_size += floats.size
        self._tex_rows.append(row + (w, h, 1 if srgb and pixels.dtype == np.uint8 else 0, channels))
        self.names.append(name or str(key))
        self._keys[key] = len(self._tex_rows) - 1
        return self._keys[key]

    def _store_bytes(self, values, pool):
        """(pool, byte offset) of ``values`` appended to the byte pool as their raw bytes."""
        flat = values.reshape(-1).view(np.uint8)
        self._bytes.append(flat)
        self._byte_size += flat.size
        return pool, self._byte_size - flat.size

    def table(self, values):
        """The offset of a baked table (floats) in the table pool."""
        values = np.ascontiguousarray(values, np.float64).reshape(-1)
        offset = self._table_size
        self._tables.append(values)
        self._table_size += values.size
        return offset

    def ramp(self, rgba):
        """A colour ramp baked at TABLE_SIZE positions over [0, 1]: (TABLE_SIZE, 4)."""
        rgba = np.asarray(rgba, np.float64)
        if rgba.shape != (TABLE_SIZE, 4):
            raise ValueError(f"a ramp table is ({TABLE_SIZE}, 4), not {rgba.shape}")
        return self.table(rgba)

    @property
    def texture_bytes(self):
        """Memory held by textures."""
        return self._byte_size + 4 * self._float_size

    def arrays(self):
        """(tex_info, tex_bytes, tex_floats, tables) for the kernels."""
        info = np.array(self._tex_rows, np.int64).reshape(-1, N_TEX)
        assert (TEX_POOL, TEX_OFFSET, TEX_WIDTH, TEX_HEIGHT, TEX_SRGB, TEX_CHANNELS) == (0, 1, 2, 3, 4, 5)
        tex_bytes = np.concatenate(self._bytes) if self._bytes else np.zeros(1, np.uint8)
        tex_floats = np.concatenate(self._floats) if self._floats else np.zeros(1, np.float32)
        tables = np.concatenate(self._tables) if self._tables else np.zeros(1)
        return info, tex_bytes, tex_floats, tables


def _grey_opaque(pixels):
    """Whether every pixel of (H, W, 4) ``pixels`` has R = G = B and full alpha."""
    opaque = 255 if pixels.dtype == np.uint8 else 1.0
    return bool(np.all(pixels[..., 3] == opaque) and np.array_equal(pixels[..., 0], pixels[..., 1])
                and np.array_equal(pixels[..., 0], pixels[..., 2]))


def _halves_hold(floats, chunk=1 << 20):
    """Whether every value of ``floats`` is a half float's (NaN included); by chunks, so that a large
    HDRI's check costs no more memory than a chunk."""
    flat = floats.reshape(-1)
    for i in range(0, flat.size, chunk):
        part = flat[i:i + chunk]
        if not np.array_equal(part.astype(np.float16).astype(np.float32), part, equal_nan=True):
            return False
    return True
