"""The built-in Cornell box, described once as data.

``cornell_box_description()`` is plain data (meshes, materials, light,
camera) that both ``cornell_box()`` (a core Scene) and the add-on's Blender
scene builder read, so the two never drift apart. Units: metres, watts.
"""
import numpy as np

from .camera import Camera
from .materials import Material
from .scene import AreaLight, Scene

WHITE, RED, GREEN = (0.73, 0.73, 0.73), (0.65, 0.05, 0.05), (0.12, 0.45, 0.15)


def _box(center, size, angle_z=0.0):
    """Eight corners and twelve outward-facing triangles of a box rotated about Z."""
    sx, sy, sz = (0.5 * s for s in size)
    corners = np.array([[x, y, z] for z in (-sz, sz) for y in (-sy, sy) for x in (-sx, sx)])
    c, s = np.cos(angle_z), np.sin(angle_z)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    v = corners @ rot.T + np.asarray(center, float)
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return v, faces


def cornell_box_description(light_power=40.0):
    """Box [-1,1] x [-1,1] x [0,2], open towards -Y where the camera stands."""
    quads = {
        "Floor": ([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], "White"),
        "Ceiling": ([(-1, -1, 2), (-1, 1, 2), (1, 1, 2), (1, -1, 2)], "White"),
        "Back": ([(-1, 1, 0), (1, 1, 0), (1, 1, 2), (-1, 1, 2)], "White"),
        "Left": ([(-1, -1, 0), (-1, 1, 0), (-1, 1, 2), (-1, -1, 2)], "Red"),
        "Right": ([(1, -1, 0), (1, -1, 2), (1, 1, 2), (1, 1, 0)], "Green"),
    }
    meshes = [(name, np.array(v, float), [(0, 1, 2, 3)], mat) for name, (v, mat) in quads.items()]
    for name, center, size, angle in (("ShortBlock", (0.33, -0.3, 0.3), (0.6, 0.6, 0.6), -0.3),
                                      ("TallBlock", (-0.35, 0.3, 0.6), (0.6, 0.6, 1.2), 0.3)):
        v, faces = _box(center, size, angle)
        meshes.append((name, v, faces, "White"))
    light = np.eye(4)
    light[:3, 3] = (0.0, 0.0, 1.98)          # emits along local -Z: downwards
    cam = np.array([[1, 0, 0, 0], [0, 0, -1, -3.9], [0, 1, 0, 1.0], [0, 0, 0, 1]], float)  # rotation X = 90 deg
    return {
        "materials": {"White": WHITE, "Red": RED, "Green": GREEN},
        "meshes": meshes,                    # (name, vertices, polygons, material)
        "light": {"name": "Light", "matrix": light, "size": 0.5, "power": light_power},
        "camera": {"matrix": cam, "lens": 35.0, "sensor": 36.0, "clip_start": 0.1, "clip_end": 100.0},
        "world": (0.0, 0.0, 0.0),
    }


def _triangulate(polygons):
    return [(p[0], p[i], p[i + 1]) for p in polygons for i in range(1, len(p) - 1)]


def cornell_box(light_power=40.0, offset=(0.0, 0.0, 0.0), scale=1.0):
    """The Cornell box as a core Scene, optionally moved and scaled (hard cases)."""
    desc = cornell_box_description(light_power * scale ** 2)
    names = list(desc["materials"])
    mats = [Material(n, diffuse=desc["materials"][n]) for n in names]
    verts, tris, mids, base = [], [], [], 0
    off = np.asarray(offset, float)
    for _, v, polys, mat in desc["meshes"]:
        t = _triangulate(polys)
        verts.append(v * scale + off)
        tris.append(np.array(t) + base)
        mids += [names.index(mat)] * len(t)
        base += len(v)
    lm = desc["light"]["matrix"].copy()
    lm[:3, 3] = lm[:3, 3] * scale + off
    light = AreaLight(lm, desc["light"]["size"] * scale, desc["light"]["size"] * scale,
                      (desc["light"]["power"],) * 3, name="Light")
    c = desc["camera"]
    cm = c["matrix"].copy()
    cm[:3, 3] = cm[:3, 3] * scale + off
    cam = Camera(cm, fov=2 * np.arctan(0.5 * c["sensor"] / c["lens"]),
                 clip_start=c["clip_start"] * scale, clip_end=c["clip_end"] * scale)
    return Scene(np.concatenate(verts), np.concatenate(tris), np.array(mids), mats,
                 lights=[light], world=desc["world"], camera=cam)
