"""What kind of ray reaches a point, as Cycles' Light Path node and ray visibility read it.

A ray is described by a tuple (is camera, depth, flags, diffuse depth, glossy depth, transmission
depth): the flags are the last scattering's, as Cycles labels it (a reflection or a transmission;
diffuse, glossy, or singular, which also counts as glossy), and each depth counts the bounces of its
kind before the ray (diffuse and glossy reflections, transmissions of any roughness). Light samples
(next-event estimation) evaluate what they find with no flags, as Cycles' emission rays.
"""
from .jit import njit

DIFFUSE = 1
GLOSSY = 2
SINGULAR = 4
REFLECT = 8
TRANSMIT = 16
CAMERA = 32        # in visibility masks only: camera rays see it

IS_CAMERA = 0
DEPTH = 1
FLAGS = 2
DIFFUSE_DEPTH = 3
GLOSSY_DEPTH = 4
TRANSMISSION_DEPTH = 5


@njit(inline="always")
def camera_ray():
    return (1.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(inline="always")
def light_ray(depth):
    """A light sample's ray after ``depth`` bounces."""
    return (0.0, float(depth), 0.0, 0.0, 0.0, 0.0)


@njit(inline="always")
def scattered_flags(diffuse_lobe, delta, transmitted):
    """The flags of a ray a BSDF sample sent: from a diffuse lobe or not, delta or not, through the
    surface or back."""
    kind = TRANSMIT if transmitted else REFLECT
    if diffuse_lobe:
        return kind | DIFFUSE
    return kind | (GLOSSY | SINGULAR if delta else GLOSSY)


ALL_RAYS = CAMERA | DIFFUSE | GLOSSY | TRANSMIT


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
