"""Registers every Blender class and property of the add-on, in order; unregister mirrors it."""
_registered = False


def _modules():
    from .build import props
    from .draw import engine
    return (props, engine)        # PropertyGroups first: the rest refers to them


def register():
    global _registered
    if _registered:
        return
    import bpy
    from .build import props
    for module in _modules():
        if module is props and hasattr(bpy.types.Object, "gl_universe"):
            continue               # already registered by a script (build.props.ensure_registered)
        module.register()
    _registered = True


def unregister():
    global _registered
    if not _registered:
        return
    from .draw import batches
    batches.invalidate()
    for module in reversed(_modules()):
        module.unregister()
    _registered = False
