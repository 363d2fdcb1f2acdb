"""GL-Universe: the solar system with the 2016 report's lighting model, as a Blender add-on.

Only register() and unregister() live here.  They import the Blender side lazily,
so `gluniverse_addon.core` and `glsl_reference` stay importable without bpy.
"""


def register():
    from . import registration
    registration.register()


def unregister():
    from . import registration
    registration.unregister()
