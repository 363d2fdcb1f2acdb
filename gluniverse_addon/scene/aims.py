"""Camera aims on built scenes: Focus Body, the top view and an eclipse (bpy data, no bpy.ops, no context).

The operators and scripts/render.py call these; each returns the bodies whose keys it replanned for
the view (scene.view_keys), so the caller can say so.
"""
import math

import numpy as np
from mathutils import Matrix, Vector

from ..core import classic, ephemeris, photometry, positions, shadows, timescale
from ..core.constants import CLASSIC_PRESETS
from ..core.paths import FOCUS_DIRECTION, FOCUS_RADII, TOP_MARGIN
from . import view_keys
from .build import frame_to_jd, jd_to_frame
from .ownership import anchor, body_objects


def focus_offset(radius):
    """The Focus Body camera's offset from the body's centre (scene units)."""
    return Vector(FOCUS_DIRECTION).normalized() * radius * FOCUS_RADII


def focus_exposure(scene, body):
    """The fixed exposure Focus Body sets for `body`: core.photometry.focus_exposure at its true heliocentric
    position at the scene's epoch frame (not the current frame: every chunk of a farm run sets the same
    value); None where it sets none (the report's photometry, so the 2016 presets; auto exposure; the Sun)."""
    g = scene.gl_universe
    if g.preset != "solar_system" or g.photometry != "physical" or g.auto_exposure or body == "Sun":
        return None
    jd = frame_to_jd(scene, g.epoch_frame)
    return photometry.focus_exposure(body, ephemeris.position(body, jd))


def focus(scene, body, *, exposure=True):
    """Aim the scene camera at `body` and make it follow the body's orbit (not its spin); replan the
    keys the view needs; with `exposure`, set scene.gl_universe.exposure to focus_exposure() where there
    is one, so the body's full disc is as bright as a full Earth's at the default.  ValueError naming
    `body` when it is not in the scene."""
    objs = body_objects(scene)
    if body not in objs or scene.camera is None:
        raise ValueError(f"body: {body} is not in this GL-Universe scene")
    ob = objs[body]
    radius = ob.gl_universe.radius
    cam = scene.camera
    offset = focus_offset(radius)
    system = anchor(scene, body)
    if system is not None and system.name in scene.objects:
        cam.parent = system
        cam.matrix_parent_inverse.identity()
        cam.location = offset
    else:
        cam.parent = None
        cam.location = ob.matrix_world.translation + offset
    cam.rotation_euler = (-offset).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start = max(1e-4, radius * 0.01)
    ev = focus_exposure(scene, body) if exposure else None
    if ev is not None:
        scene.gl_universe.exposure = ev
    return view_keys.ensure(scene, ("focus", body))


def top_extent(scene, frame):
    """Scene units from the origin that hold every body: at `frame` for solar_system (the core's
    float64 positions, not keys, so part of a range frames like the whole), any frame for the 2016
    scenes (circular orbits: the chain of orbit radii)."""
    objs = {n: o for n, o in body_objects(scene).items() if n != "Stars"}
    g = scene.gl_universe
    if g.preset in CLASSIC_PRESETS:
        table = classic.scene(g.preset)

        def reach(name):
            b = table[name]
            return b.orbit_radius + (reach(b.parent) if b.parent else 0.0)
        dist = {n: reach(n) for n in objs if n in table}
    else:
        at = positions.world_positions(frame_to_jd(scene, frame), g.scale, g.focus or "Sun")
        dist = {n: float(np.linalg.norm(p)) for n, p in at.items()}
    return max((dist.get(n, 0.0) + max(o.dimensions) / 2 for n, o in objs.items()), default=1.0)


def top(scene, frame):
    """Look straight down on the ecliptic from above the origin, framing every body at `frame`."""
    extent = top_extent(scene, frame)
    cam = scene.camera
    half_height = cam.data.angle_y / 2 if cam.data.sensor_fit == "VERTICAL" else cam.data.angle / 2
    cam.parent = None
    cam.location = (0.0, 0.0, TOP_MARGIN * extent / math.tan(half_height))
    cam.rotation_euler = (0.0, 0.0, 0.0)
    cam.data.clip_end = max(cam.data.clip_end, 4 * cam.location.z)
    return view_keys.ensure(scene, ("top", None))


def eclipse_date(date, kind="solar"):
    """(Eclipse, its greatest instant as UTC ISO text) nearest `date` (ISO 8601 UTC)."""
    found = shadows.nearest_eclipse(date, kind)
    return found, timescale.jd_tdb_to_iso(found.jd_tdb)


def eclipse(scene, found, *, distance_radii=1.5):
    """Set the scene's frame to the eclipse `found` and point its camera at the shadow from
    `distance_radii` receiver radii above it; replan the keys the view needs.  Returns
    (the frame, the replanned bodies)."""
    replanned = view_keys.ensure(scene, ("eclipse", (found.kind, distance_radii)))
    frame = jd_to_frame(scene, found.jd_tdb)
    whole = int(np.floor(frame))
    scene.frame_set(whole, subframe=frame - whole)
    dg = scene.view_layers[0].depsgraph
    objs = body_objects(scene)
    receiver = objs["Earth" if found.kind == "solar" else "Moon"]
    g = receiver.gl_universe
    world = Matrix(receiver.evaluated_get(dg).matrix_world)
    if found.kind == "solar":
        local_km = shadows.surface_points("Earth", found.lat_deg, found.lon_deg)
        target = world @ Vector(local_km / np.array(g.true_radii_km) * np.array(g.radii))
        outward = (target - world.translation).normalized()
    else:                                              # the Moon's Earth-facing side
        earth = objs["Earth"].evaluated_get(dg).matrix_world.translation
        outward = (earth - world.translation).normalized()
        target = world.translation + outward * g.radius
    look_down_at(scene, target, outward, g.radius, distance_radii)
    dg.update()
    return frame, replanned


def look_down_at(scene, target, outward, radius, distance_radii):
    """Put the scene camera `distance_radii` x `radius` out from the surface point `target` along the
    unit `outward`, looking back at it, unparented."""
    cam = scene.camera
    cam.parent = None
    cam.location = target + outward * radius * distance_radii
    cam.rotation_euler = (-outward).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start = radius * 0.01
