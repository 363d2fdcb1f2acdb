"""Registers every Blender class, property, handler and keymap of the add-on, in order.

PropertyGroups first (the rest refers to them); unregister runs the list backwards.  A process that
ends with the add-on registered unregisters it at interpreter exit (atexit, before Blender's own exit:
docs/drawing.md, "Teardown").
"""
import atexit

_registered = False
_exit_hook = False


def _modules():
    from .scene import state as props
    from .draw import engine, viewport
    from .ui import keymaps, operators, panels, preferences, properties
    return (props, properties, preferences, engine, viewport, operators, panels, keymaps)


def register():
    global _registered, _exit_hook
    if _registered:
        return
    import bpy
    from .scene import state as props
    done = []
    try:
        for module in _modules():
            if module is props and hasattr(bpy.types.Object, "gl_universe"):
                continue          # a script registered them already (scene.state.ensure_registered)
            module.register()
            done.append(module)
    except Exception:
        for module in reversed(done):   # all or nothing: never leave half an add-on behind
            module.unregister()
        raise
    _registered = True
    if not _exit_hook:
        atexit.register(unregister)
        _exit_hook = True


def unregister():
    global _registered
    if not _registered:
        return
    import bpy
    from .scene import state as props
    from .draw.cache import CACHE
    CACHE.clear()
    for module in reversed(_modules()):
        if module is props and not hasattr(bpy.types.Object, "gl_universe"):
            continue
        module.unregister()
    _registered = False


def is_registered():
    return _registered
