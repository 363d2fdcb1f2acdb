"""Writes key plans into F-curves in bulk (keyframe_points.add + foreach_set).

Blender 4.4+ keeps F-curves in the channelbag of an action slot (5.0 removed Action.fcurves);
Action.fcurve_ensure_for_datablock reaches it.  Blender 4.2-4.3 use Action.fcurves.
Hermite plans are written as BEZIER keys with FREE handles (fcurve.update() recomputes only
automatic handle types, so the planned handles are kept bit for bit).
"""
import bpy
import numpy as np

_ENUMS = {}


def _enum(prop, item):
    key = (prop, item)
    if key not in _ENUMS:
        _ENUMS[key] = bpy.types.Keyframe.bl_rna.properties[prop].enum_items[item].value
    return _ENUMS[key]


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


def _pairs(frames, values):
    out = np.empty(2 * len(frames), dtype=np.float32)
    out[0::2] = frames
    out[1::2] = values
    return out


def write(obj, data_path, index, frames, values, cyclic=False, left=None, right=None):
    """Replace the keys of one channel: LINEAR keys at (frames, values), or BEZIER keys with FREE
    handles when left and right ((k, 2) handle time, value) are given."""
    fc = fcurve(obj, data_path, index)
    fc.keyframe_points.clear()
    for mod in list(fc.modifiers):
        fc.modifiers.remove(mod)
    n = len(frames)
    kp = fc.keyframe_points
    kp.add(n)
    kp.foreach_set("co", _pairs(frames, values))
    if left is None:
        kp.foreach_set("interpolation", np.full(n, _enum("interpolation", "LINEAR"), dtype=np.int32))
    else:
        free = np.full(n, _enum("handle_left_type", "FREE"), dtype=np.int32)
        kp.foreach_set("handle_left_type", free)
        kp.foreach_set("handle_right_type", free)
        kp.foreach_set("handle_left", _pairs(left[:, 0], left[:, 1]))
        kp.foreach_set("handle_right", _pairs(right[:, 0], right[:, 1]))
        kp.foreach_set("interpolation", np.full(n, _enum("interpolation", "BEZIER"), dtype=np.int32))
    if cyclic:
        mod = fc.modifiers.new("CYCLES")
        mod.mode_before = mod.mode_after = "REPEAT"
    fc.update()
    return fc


def write_plan(obj, data_path, plan, first_index=0):
    """Write a keyframes.KeyPlan (linear or hermite) or ChannelPlans: column i of the plan goes
    to channel first_index + i.  Returns the F-curves written."""
    if hasattr(plan, "parts"):
        return [fc for col, part in plan.parts for fc in write_plan(obj, data_path, part, first_index + col)]
    out = []
    for i in range(plan.values.shape[1]):
        if plan.kind == "hermite":
            out.append(write(obj, data_path, first_index + i, plan.frames, plan.values[:, i], plan.cyclic,
                             plan.left[:, [0, 1 + i]], plan.right[:, [0, 1 + i]]))
        else:
            out.append(write(obj, data_path, first_index + i, plan.frames, plan.values[:, i], plan.cyclic))
    return out
