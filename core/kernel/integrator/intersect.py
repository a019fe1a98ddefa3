"""The intersect stage, r(x, w): the closest triangle hit of the path's ray, and the hit point's
geometry for shading. Geometry is camera-relative float32, as the Embree scene holds it."""
import numpy as np

from ..jit import njit
from ..math import dot3, normalize3, round_f32, scale3
from ..offset import offset_origin
from ..ray_kind import visible
from ..raycast import intersect1

_MAX_SKIPS = 64


@njit(inline="always")
def _corner(corners, prim, k):
    return (np.float64(corners[prim, k, 0]), np.float64(corners[prim, k, 1]), np.float64(corners[prim, k, 2]))


@njit(inline="always")
def _facing(ng_table, prim, d):
    """The unit geometric normal of prim turned against d, and whether d arrived from its back."""
    ng = (ng_table[prim, 0], ng_table[prim, 1], ng_table[prim, 2])
    back = dot3(ng, d) > 0.0
    return (scale3(ng, -1.0) if back else ng), back


@njit
def hit_point(corners, prim, u, v):
    """The float32 point at barycentrics (u, v) of prim, as float64 values."""
    w = 1.0 - u - v
    c0, c1, c2 = _corner(corners, prim, 0), _corner(corners, prim, 1), _corner(corners, prim, 2)
    return round_f32((w * c0[0] + u * c1[0] + v * c2[0], w * c0[1] + u * c1[1] + v * c2[1],
                      w * c0[2] + u * c1[2] + v * c2[2]))


@njit(inline="always")
def intersect(geo, o, d, tmin, tmax, ray):
    """(prim or -1, t, u, v) of the closest hit along (o, d) between tmin and tmax that ``ray``
    (kernel/ray_flags.py) sees: it passes through triangles whose object's ray visibility hides
    them from its kind (Blender's Object > Visibility, by Cycles' rule), up to 64 of them.

    Inlined where it is called, and the walk past hidden triangles is not: out of line, each ray
    passed the geometry table (90 words) through the stack."""
    prim, t32, u32, v32, _ = intersect1(geo.scene, o, d, tmin, tmax)
    t, u, v = np.float64(t32), np.float64(u32), np.float64(v32)
    if geo.visibility.shape[0] == 0 or prim < 0 or visible(ray, int(geo.visibility[prim])):
        return prim, t, u, v
    return _past_hidden(geo.scene, geo.visibility, geo.ng, geo.corners, d, tmax, ray, prim, t, u, v)


@njit
def _past_hidden(scene, visibility, ng_table, corners, d, tmax, ray, prim, t, u, v):
    """intersect's walk on from the hidden triangle prim, hit at t."""
    travelled = 0.0
    for _ in range(_MAX_SKIPS):
        if prim < 0 or visible(ray, int(visibility[prim])):
            break
        ng, back = _facing(ng_table, prim, d)
        start = offset_origin(hit_point(corners, prim, u, v), scale3(ng, -1.0))   # the far side
        travelled += t
        prim, t32, u32, v32, _ = intersect1(scene, start, d, 0.0, max(tmax - travelled, 0.0))
        t, u, v = np.float64(t32), np.float64(u32), np.float64(v32)
    return prim, t + travelled, u, v


@njit(inline="always")
def surface(geo, prim, u, v, d):
    """The hit's float32 point, unit geometric and shading normals facing the incoming ray d, the
    lifted origin for shadow rays, and whether the ray arrived on the front (entering) side.

    Shadow terminator (Hanika 2021): the lifted point lies on the smooth surface that the vertex
    normals describe, so that shadow rays of low-poly smooth meshes clear their own facets."""
    p = hit_point(geo.corners, prim, u, v)
    ng, back = _facing(geo.ng, prim, d)
    if geo.normals.shape[0] == 0:
        return p, ng, ng, p, not back
    flip = -1.0 if back else 1.0
    bary = (1.0 - u - v, u, v)
    ns = (0.0, 0.0, 0.0)
    lift = (0.0, 0.0, 0.0)
    for k in range(3):
        nk = (geo.normals[prim, k, 0] * flip, geo.normals[prim, k, 1] * flip, geo.normals[prim, k, 2] * flip)
        ns = (ns[0] + bary[k] * nk[0], ns[1] + bary[k] * nk[1], ns[2] + bary[k] * nk[2])
        c = _corner(geo.corners, prim, k)
        below = min(dot3((p[0] - c[0], p[1] - c[1], p[2] - c[2]), nk), 0.0) * bary[k]
        lift = (lift[0] + below * nk[0], lift[1] + below * nk[1], lift[2] + below * nk[2])
    ns = normalize3(ns)
    if dot3(ns, d) >= 0.0:                  # a shading normal that hides the viewer: the face normal
        ns = ng
    return p, ng, ns, round_f32((p[0] - lift[0], p[1] - lift[1], p[2] - lift[2])), not back
