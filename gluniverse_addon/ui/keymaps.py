"""The add-on keymap: F5 in the 3D View toggles the 2016 scenes (the 2016 space bar)."""
import bpy

from . import ids

_items = []


def register():
    kc = bpy.context.window_manager.keyconfigs.addon
    if not kc:                      # no key configurations (some background setups)
        return
    km = kc.keymaps.new(name="3D View", space_type="VIEW_3D")
    kmi = km.keymap_items.new(ids.TOGGLE_SCENE, ids.TOGGLE_SCENE_KEY, "PRESS")
    _items.append((km, kmi))


def unregister():
    for km, kmi in _items:
        try:
            km.keymap_items.remove(kmi)
        except (ReferenceError, RuntimeError):
            pass
    _items.clear()
