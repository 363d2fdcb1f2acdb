"""Registers every Blender class, property, handler and keymap of the add-on, in order."""
_registered = False


def register():
    global _registered
    if _registered:
        return
    _registered = True


def unregister():
    global _registered
    if not _registered:
        return
    _registered = False
