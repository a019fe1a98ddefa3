"""Everything that imports bpy: the engine, its settings, panels and scene sync."""
from . import engine, operators, properties, ui

_MODULES = (properties, engine, operators, ui)


def register():
    for m in _MODULES:
        m.register()


def unregister():
    for m in reversed(_MODULES):
        m.unregister()
