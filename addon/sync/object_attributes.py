"""The Attribute node's Object, Instancer and View Layer types: a value per object instance (or per
render), looked up as Cycles looks it up and exported in a reserved attribute slot per name
(core/shader/library.ATTRIBUTE_SCOPES).

A name is a custom property or an RNA path; custom properties first. Object: the object, then its
data. Instancer: the instancing particle system's settings, then the instancing object, then as
Object. View Layer: the view layer, the scene, the world. A number gives (v, v, v, 1), an array of
1 to 4 numbers its values over (0, 0, 0, 1); nothing suitable found gives (0, 0, 0, 0)."""
from numbers import Number

from ...core.shader.library import ATTRIBUTE_SCOPES

NOT_FOUND = (0.0, 0.0, 0.0, 0.0)


def _rgba(value):
    if isinstance(value, str):
        return None
    if isinstance(value, bool | Number):
        v = float(value)
        return (v, v, v, 1.0)
    try:
        items = [float(x) for x in value]
    except (TypeError, ValueError):
        return None
    if not 1 <= len(items) <= 4:
        return None
    return tuple(items + [0.0, 0.0, 0.0, 1.0][len(items):])


def _lookup(owner, name):
    if owner is None:
        return None
    escaped = name.replace("\\", "\\\\").replace('"', '\\"')
    for path in (f'["{escaped}"]', name):
        try:
            value = owner.path_resolve(path)
        except (ValueError, TypeError, AttributeError):
            continue
        rgba = _rgba(value)
        if rgba is not None:
            return rgba
    return None


def _first(owners, name):
    for owner in owners:
        rgba = _lookup(owner, name)
        if rgba is not None:
            return rgba
    return NOT_FOUND


def view_layer_value(view_layer, scene, name):
    """The View Layer type's RGBA for ``name``: the view layer's, the scene's, then the world's."""
    return _first([view_layer, scene, getattr(scene, "world", None)], name)


def instance_values(inst, names, view_layer, scene, per_render):
    """{reserved name: RGBA} of the scoped attribute names among ``names`` for one depsgraph
    instance (read now: the instance is gone once the depsgraph iterator moves on). View Layer
    values are the same for every instance: looked up once into ``per_render`` (a dict)."""
    out = {}
    obj = inst.object
    for name in names:
        for scope, prefix in ATTRIBUTE_SCOPES.items():
            if not name.startswith(prefix):
                continue
            attribute = name[len(prefix):]
            owners = [obj, getattr(obj, "data", None)]
            if scope == "INSTANCER" and inst.is_instance:
                psys = inst.particle_system
                owners = [psys.settings if psys else None, inst.parent] + owners
            elif scope == "VIEW_LAYER":
                if name not in per_render:
                    per_render[name] = view_layer_value(view_layer, scene, attribute)
                out[name] = per_render[name]
                continue
            out[name] = _first(owners, attribute)
    return out
