"""Writes key plans into F-curves in bulk (keyframe_points.add + foreach_set).

Blender 4.4+ keeps F-curves in the channelbag of an action slot (5.0 removed Action.fcurves);
Action.fcurve_ensure_for_datablock reaches it.  Blender 4.2-4.3 use Action.fcurves.
"""
import bpy
import numpy as np

_LINEAR = None


def _linear_value():
    global _LINEAR
    if _LINEAR is None:
        _LINEAR = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items["LINEAR"].value
    return _LINEAR


def _action(obj):
    ad = obj.animation_data or obj.animation_data_create()
    if ad.action is None:
        action = bpy.data.actions.new(f"{obj.name} Motion")
        action["gl_universe_owned"] = True
        ad.action = action
    return ad.action


def fcurve(obj, data_path, index):
    """The F-curve of obj's action for (data_path, index), created when missing."""
    action = _action(obj)
    if hasattr(action, "fcurve_ensure_for_datablock"):              # 4.4 and later
        return action.fcurve_ensure_for_datablock(obj, data_path, index=index)
    return action.fcurves.find(data_path, index=index) or action.fcurves.new(data_path, index=index)


def write(obj, data_path, index, frames, values, cyclic=False):
    """Replace the keys of one channel with LINEAR keys at (frames, values)."""
    fc = fcurve(obj, data_path, index)
    fc.keyframe_points.clear()
    for mod in list(fc.modifiers):
        fc.modifiers.remove(mod)
    n = len(frames)
    co = np.empty(2 * n, dtype=np.float32)
    co[0::2] = frames
    co[1::2] = values
    fc.keyframe_points.add(n)
    fc.keyframe_points.foreach_set("co", co)
    fc.keyframe_points.foreach_set("interpolation", np.full(n, _linear_value(), dtype=np.int32))
    if cyclic:
        mod = fc.modifiers.new("CYCLES")
        mod.mode_before = mod.mode_after = "REPEAT"
    fc.update()
    return fc


def write_plan(obj, data_path, plan, first_index=0):
    """Write every column of a keyframes.KeyPlan as channels first_index, first_index + 1, ..."""
    for i in range(plan.values.shape[1]):
        write(obj, data_path, first_index + i, plan.frames, plan.values[:, i], plan.cyclic)
