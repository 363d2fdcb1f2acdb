"""Aim a built solar_system scene at an eclipse: its shadow on the Earth (solar) or the Moon (lunar)."""
import numpy as np
from mathutils import Matrix, Vector

from ..core import shadows, timescale
from .build import jd_to_frame
from .ownership import body_objects


def eclipse_date(date, kind="solar"):
    """(Eclipse, its greatest instant as UTC ISO text) nearest `date` (ISO 8601 UTC)."""
    eclipse = shadows.nearest_eclipse(date, kind)
    return eclipse, timescale.jd_tdb_to_iso(eclipse.jd_tdb)


def aim(scene, eclipse, *, distance_radii=1.5):
    """Set the scene's frame to the eclipse and point its camera at the shadow; returns the frame."""
    frame = jd_to_frame(scene, eclipse.jd_tdb)
    whole = int(np.floor(frame))
    scene.frame_set(whole, subframe=frame - whole)
    dg = scene.view_layers[0].depsgraph
    objs = body_objects(scene)
    receiver = objs["Earth" if eclipse.kind == "solar" else "Moon"]
    g = receiver.gl_universe
    world = Matrix(receiver.evaluated_get(dg).matrix_world)
    if eclipse.kind == "solar":
        local_km = shadows.surface_points("Earth", eclipse.lat_deg, eclipse.lon_deg)
        target = world @ Vector(local_km / np.array(g.true_radii_km) * np.array(g.radii))
        outward = (target - world.translation).normalized()
    else:                                              # the Moon's Earth-facing side
        earth = objs["Earth"].evaluated_get(dg).matrix_world.translation
        outward = (earth - world.translation).normalized()
        target = world.translation + outward * g.radius
    cam = scene.camera
    cam.parent = None
    cam.location = target + outward * g.radius * distance_radii
    cam.rotation_euler = (-outward).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start = g.radius * 0.01
    dg.update()
    return frame
