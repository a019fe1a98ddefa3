"""Ovtigre: a physically based render engine for Blender.

The repository root is the extension. ``core`` never imports bpy, so
``import ovtigre.core`` works without Blender; ``register()`` loads the add-on.
"""


def register():
    from .addon import register as _register
    _register()


def unregister():
    from .addon import unregister as _unregister
    _unregister()
