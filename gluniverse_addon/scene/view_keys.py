"""Keys that hold a view: replan the System offsets whose build budget is wider than a view needs
(core.paths.view_budgets), only those, over the frames their keys already cover.  bpy data only."""
from ..core import paths
from ..core.options import SOLAR_FOV_DEG, solar_camera
from . import fcurves
from .ownership import owned_objects

BUDGET_KEY = "gl_universe_key_budget"      # on each System empty's action: the budget its keys were planned to


def budget(ob):
    """The budget a System empty's location keys were planned to, or None when it has no keys."""
    action = ob.animation_data.action if ob.animation_data else None
    return None if action is None else action.get(BUDGET_KEY)


def set_budget(ob, value):
    ob.animation_data.action[BUDGET_KEY] = float(value)


def options(scene):
    """The planning options of a built solar_system scene (what core.paths reads), from its state."""
    g = scene.gl_universe
    extent, cam_dist = solar_camera(g.scale, g.focus)
    return {"scale": g.scale, "focus": g.focus, "jd_tdb": g.epoch_jd, "epoch_frame": g.epoch_frame,
            "days_per_frame": g.days_per_frame, "tolerance_px": g.tolerance_px, "fov_deg": SOLAR_FOV_DEG,
            "extent": extent, "cam_dist": cam_dist}


def _span(ob):
    """(first, last) key frame of a System empty's location keys."""
    keys = [fcurves.fcurve(ob, "location", i).keyframe_points for i in range(3)]
    return min(k[0].co.x for k in keys), max(k[-1].co.x for k in keys)


def ensure(scene, view):
    """Replan the System offsets `view` needs tighter than they are keyed; returns their bodies' names
    (empty for the 2016 scenes and where the keys already hold).  An operator's undo step restores them."""
    g = scene.gl_universe
    if g.preset != "solar_system":
        return []
    o = options(scene)
    need = paths.view_budgets(o, view)
    replanned = []
    for ob in owned_objects(scene, ("SYSTEM",)):
        name = ob.gl_universe.body
        have = budget(ob)
        if name not in need or have is None or need[name] >= have:
            continue
        plan = paths.plan(o, name, need[name], _span(ob))
        fcurves.write_plan(ob, "location", plan)
        set_budget(ob, need[name])
        replanned.append(name)
    return replanned
