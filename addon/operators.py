"""Operators (the Compare with Cycles operator lands with its own issue)."""

_CLASSES = ()


def register():
    import bpy
    for c in _CLASSES:
        bpy.utils.register_class(c)


def unregister():
    import bpy
    for c in reversed(_CLASSES):
        bpy.utils.unregister_class(c)
