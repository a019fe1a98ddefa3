"""The kernels' functions over ray kinds (ray_flags.py: the flags, the ray tuple's layout)."""
from .jit import njit
from .ray_flags import CAMERA, DIFFUSE, FLAGS, GLOSSY, IS_CAMERA, REFLECT, SHADOW, SINGULAR, TRANSMIT


@njit(inline="always")
def camera_ray():
    return (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(inline="always")
def light_ray(depth):
    """A light sample's ray after ``depth`` bounces."""
    return (0.0, float(depth), 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(inline="always")
def shadow_ray(depth, transparent_depth):
    """A shadow ray from the vertex after ``depth`` bounces, where it meets its ``transparent_depth``-th
    transparent surface counting the path's."""
    return (0.0, float(depth), float(SHADOW), 0.0, 0.0, 0.0, float(transparent_depth))


@njit(inline="always")
def scattered_flags(diffuse_lobe, delta, transmitted):
    """The flags of a ray a BSDF sample sent: from a diffuse lobe or not, delta or not, through the
    surface or back."""
    kind = TRANSMIT if transmitted else REFLECT
    if diffuse_lobe:
        return kind | DIFFUSE
    return kind | (GLOSSY | SINGULAR if delta else GLOSSY)


@njit(inline="always")
def visible(ray, mask):
    """Whether something with ray visibility ``mask`` (CAMERA, DIFFUSE, GLOSSY and TRANSMIT bits, as
    Blender's checkboxes) shows to ``ray``, by Cycles' rule: any kind of the ray that is turned off
    hides it; glossy visibility concerns glossy reflections (a rough refraction is a transmission).
    Light samples do not ask: the closures a light is invisible to are left out of its evaluation
    instead (bsdf_eval's ``lobes``)."""
    if ray[IS_CAMERA] != 0.0:
        return (mask & CAMERA) != 0
    flags = int(ray[FLAGS])
    if flags & DIFFUSE and not mask & DIFFUSE:
        return False
    if flags & GLOSSY and flags & REFLECT and not mask & GLOSSY:
        return False
    return not (flags & TRANSMIT and not mask & TRANSMIT)
