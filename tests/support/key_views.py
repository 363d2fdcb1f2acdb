"""On-screen error of a solar_system scene's keys in one view: Blender's own evaluation of the System
empties' F-curves (fcurve.evaluate) against the float64 model (core.positions.world_positions_from),
both projected through the scene camera onto a WIDTH x HEIGHT frame.

Three measures, in pixels:
- bodies: each body's keyed position against the model, relative to the camera (a camera riding a
  System empty rides its keys, or the model's position when exact; parents hold no rotation), where the body is on the frame;
- moon: the Moon's on-screen offset from the Earth, where both are on the frame;
- terminator: the shift of the day-night line at the limb of each viewed body, its apparent radius
  times the error of the keyed Sun direction at it.
"""
import numpy as np

from gluniverse_addon.core import bodies, ephemeris, positions

WIDTH, HEIGHT = 1920, 1080


def keyed_world(scene, frames):
    """{body: (n, 3)} world positions of the System empties as Blender evaluates their F-curves
    (the Moon's System is a child of the Earth's)."""
    from gluniverse_addon.scene.ownership import owned_objects
    local = {}
    for ob in owned_objects(scene, ("SYSTEM",)):
        curves = _location_curves(ob)
        loc = np.array(ob.location, dtype=np.float64)
        local[ob.gl_universe.body] = np.column_stack([
            [curves[i].evaluate(float(f)) for f in frames] if i in curves else np.full(len(frames), loc[i])
            for i in range(3)])
    local["Moon"] = local["Moon"] + local["Earth"]
    return local


def _location_curves(ob):
    """{channel: F-curve} of a keyed System empty's location ({} when it is not keyed)."""
    from gluniverse_addon.scene import fcurves
    if ob.animation_data is None or ob.animation_data.action is None:
        return {}
    return {i: fcurves.fcurve(ob, "location", i) for i in range(3)}


def exact_world(scene, frames):
    """{body: (n, 3)} world positions of the float64 model at the frames' float32 times."""
    from gluniverse_addon.scene import frame_to_jd
    g = scene.gl_universe
    jd = np.array([frame_to_jd(scene, float(np.float32(f))) for f in frames])
    helio = {n: ephemeris.position(n, jd) for n in bodies.BODY_NAMES if n not in ("Sun", "Moon")}
    out = positions.world_positions_from(helio, ephemeris.position("Moon", jd, center="earth"), g.scale, g.focus)
    return {n: np.broadcast_to(p, (len(jd), 3)).astype(np.float64) for n, p in out.items()}


def camera_track(scene, keyed, exact):
    """(keyed (n, 3), exact (n, 3)) camera positions: riding its parent System, or fixed."""
    cam = scene.camera
    n = len(next(iter(keyed.values())))
    parent = cam.parent
    if parent is not None and parent.gl_universe.role == "SYSTEM":
        loc = np.array(cam.matrix_parent_inverse @ cam.matrix_basis)[:3, 3]
        body = parent.gl_universe.body
        return keyed[body] + loc, exact[body] + loc
    fixed = np.tile(np.array(cam.matrix_basis.translation, dtype=np.float64), (n, 1))
    return fixed, fixed


def _project(rot, f, points, cam):
    v = (points - cam) @ rot                     # camera axes: x right, y up, looking down -z
    depth = -v[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        return f * v[:, :2] / depth[:, None], depth


def view_errors(scene, frames, viewed=None, height=HEIGHT, width=None):
    """{"bodies": (worst px, body), "moon": px, "terminator": (worst px, body)} for the scene camera.
    viewed: the bodies whose terminator counts (default: every body on the frame)."""
    width = width or round(height * WIDTH / HEIGHT)
    keyed, exact = keyed_world(scene, frames), exact_world(scene, frames)
    cam_k, cam_e = camera_track(scene, keyed, exact)
    cam = scene.camera
    rot = np.array(cam.matrix_basis.to_3x3().normalized(), dtype=np.float64)      # parents do not rotate
    f = height / 2 / np.tan(cam.data.angle_y / 2)
    radii = {n: bodies.get(n).radius_equatorial_km for n in bodies.BODY_NAMES}
    from gluniverse_addon.core import scale
    radii = {n: scale.radius(r, scene.gl_universe.scale) for n, r in radii.items()}
    shown, out = {}, {"bodies": (0.0, None), "moon": 0.0, "terminator": (0.0, None)}
    for name in bodies.BODY_NAMES:
        pe, depth = _project(rot, f, exact[name], cam_e)
        pk, _ = _project(rot, f, keyed[name], cam_k)
        r_px = f * radii[name] / np.maximum(depth, 1e-300)
        on = (depth > radii[name]) & (np.abs(pe[:, 0]) <= width / 2 + r_px) & (np.abs(pe[:, 1]) <= height / 2 + r_px)
        shown[name] = (on, pe, pk)
        if on.any():
            err = float(np.linalg.norm(pk - pe, axis=1)[on].max())
            if err > out["bodies"][0]:
                out["bodies"] = (err, name)
        if name == "Sun" or (viewed is not None and name not in viewed) or not on.any():
            continue
        se, sk = exact["Sun"] - exact[name], keyed["Sun"] - keyed[name]
        cos = np.sum(se * sk, axis=1) / (np.linalg.norm(se, axis=1) * np.linalg.norm(sk, axis=1))
        angle = np.arccos(np.clip(cos, -1.0, 1.0))
        dist = np.linalg.norm(exact[name] - cam_e, axis=1)
        limb = f * radii[name] / np.sqrt(np.maximum(dist ** 2 - radii[name] ** 2, 1e-300))
        shift = float((limb * angle)[on].max())
        if shift > out["terminator"][0]:
            out["terminator"] = (shift, name)
    (on_e, pe_e, pk_e), (on_m, pe_m, pk_m) = shown["Earth"], shown["Moon"]
    both = on_e & on_m
    if both.any():
        out["moon"] = float(np.linalg.norm((pk_m - pk_e) - (pe_m - pe_e), axis=1)[both].max())
    return out


def key_values(scene):
    """Key values (keys x channels) on the System empties' location F-curves."""
    from gluniverse_addon.scene.ownership import owned_objects
    total = 0
    for ob in owned_objects(scene, ("SYSTEM",)):
        total += sum(len(fc.keyframe_points) for fc in _location_curves(ob).values())
    return total
