"""The solar_system preset: real positions and IAU orientations for a date, compressed or true scale."""
import ast
import math

import numpy as np
from mathutils import Matrix

from ..core import bodies, ephemeris, rotation, scale
from ..core.frames import rz
from .builder import REFERENCE_HEIGHT_PX, camera, stars, tessellation
from .ownership import OWNED


def _solar_positions(o, name, frames):
    """Scene-unit positions (n, 3) of a body's system empty relative to its parent."""
    jd = o["jd_tdb"] + (np.asarray(frames, dtype=np.float64) - o["frame_start"]) * o["days_per_frame"]
    if name == "Moon":
        geo = ephemeris.position("Moon", jd, center="earth")
        return scale.satellite(geo, bodies.get("Earth").radius_equatorial_km, o["scale"])
    if o["scale"] == "true":
        return ephemeris.relative_to(name, o["focus"], jd) / scale.TRUE_KM_PER_UNIT
    return scale.heliocentric(ephemeris.position(name, jd), o["scale"])


MOON_SIDEREAL_DAYS = 27.321661


def _segments_guess(name, trajectory, o, budget):
    """Key count that a circle of this radius and period needs for `budget` (the planner refines it)."""
    if name == "Moon":
        period = MOON_SIDEREAL_DAYS
    else:
        orbit = bodies.get(name).orbit
        period = 36525.0 * 360.0 / orbit["t1_rates"][3] if orbit and orbit.get("model") == "kepler" else 365.25
    radius = float(np.linalg.norm(trajectory(np.array([float(o["frame_start"])]))[0]))
    span_days = (o["frame_end"] - o["frame_start"]) * o["days_per_frame"]
    if radius <= budget:
        return 8
    per_orbit = 1.25 * math.pi / math.sqrt(2.0 * budget / radius)   # chord sagitta of a circle, 25 % margin
    return max(8, int(math.ceil(per_orbit * span_days / period)))


def build(b):
    o = b.o
    extent = scale.heliocentric(np.array([49.0 * scale.AU_KM, 0, 0]), o["scale"])[0] if o["scale"] != "true" \
        else 8.0 * bodies.get(o["focus"]).radius_equatorial_km / scale.TRUE_KM_PER_UNIT
    fov = 40.0
    cam_dist = extent / math.tan(math.radians(fov) / 2) if o["scale"] != "true" else extent
    units_per_px = 2 * cam_dist * math.tan(math.radians(fov) / 2) / REFERENCE_HEIGHT_PX
    budget = o["tolerance_px"] * units_per_px
    b.scene["gl_universe_key_budget"] = budget         # scene units; tests and the UI read it
    radii = {n: scale.radius(bodies.get(n).radius_equatorial_km, o["scale"]) for n in bodies.BODY_NAMES}
    # The largest body on screen at the default camera: the Sun (compressed) or the focus (true).
    on_screen = radii[o["focus"]] if o["scale"] == "true" else max(radii.values())
    seg, rings = tessellation(o, on_screen / units_per_px)
    days_per_frame = o["days_per_frame"]
    systems = {}
    for name in bodies.BODY_NAMES:
        body = bodies.get(name)
        parent = systems.get("Earth") if name == "Moon" else None
        system = b.obj(f"{name} System", parent=parent)
        systems[name] = system
        if name != "Sun" or (o["scale"] == "true" and o["focus"] != "Sun"):
            ellipse = {}
            orbit = body.orbit
            # Keys uniform in eccentric anomaly where the path is a heliocentric ellipse (or its
            # compressed image, which keeps the ellipse's crowding near perihelion).
            if orbit and orbit.get("model") == "kepler" and o["focus"] == "Sun":
                T = (o["jd_tdb"] - 2451545.0) / 36525
                el, rt = np.array(orbit["t1"]), np.array(orbit["t1_rates"])
                M0 = math.radians((el[3] - el[4]) + (rt[3] - rt[4]) * T)
                ellipse = dict(eccentricity=float(el[1]), mean_anomaly0=M0,
                               rate=math.radians(rt[3] - rt[4]) / 36525 * days_per_frame)
            trajectory = (lambda f, n=name: _solar_positions(o, n, f))
            ellipse["initial_segments"] = _segments_guess(name, trajectory, o, budget)
            b.path(system, trajectory, budget, **ellipse)
        axis = b.obj(f"{name} Axis", parent=system)
        # Axis empty: the pole and node at the start date; the body spins W about its z from there.
        w = rotation.elements(name, o["jd_tdb"])[2][0]
        tilt = rotation.orientation(name, o["jd_tdb"]) @ rz(-math.radians(w))
        axis.rotation_euler = Matrix(tilt.tolist()).to_euler("XYZ")
        r_eq = radii[name]
        r_pol = r_eq * body.radius_polar_km / body.radius_equatorial_km
        role = "SUN" if name == "Sun" else "BODY"
        ob = b.body(name, r_eq, r_pol, seg, rings, body.material, parent=axis, role=role,
                    texture=body.texture, flat=body.flat_color)
        if role == "SUN":
            ob["gl_universe_core_radius"] = r_eq * 0.98
            ob["gl_universe_unlit_only"] = False
        rate = body.rotation.w_rate * days_per_frame      # degrees per frame
        if rate:
            b.spin(ob, rate, phase_deg=w % 360.0)
    stars_radius = 50.0 * extent
    stars(b, stars_radius, seg)
    elev = math.radians(25.0)
    camera(b, (0.0, -cam_dist * math.cos(elev), cam_dist * math.sin(elev)), (math.pi / 2 - elev, 0, 0),
            fov, (max(1e-3, extent * 1e-4), stars_radius * 3))
    return days_per_frame


def exact_translations(scene, frame):
    """float64 world positions of the bodies (and a camera parented to a body's System empty)
    recomputed from the core model, for true-scale scenes; {} for the others.

    Blender stores transforms and keys in float32 (512 km steps at 30 AU); the draw routine
    uses these instead, so a true-scale view far from the focus body does not jitter.
    """
    options = scene.get("gl_universe_options")
    if not options:
        return {}
    opts = ast.literal_eval(options)
    if opts.get("preset") != "solar_system" or opts.get("scale") != "true":
        return {}
    out = {}
    for name in bodies.BODY_NAMES:
        out[name] = _solar_positions(opts, name, np.array([float(frame)]))[0]
    out["Moon"] = out["Moon"] + out["Earth"]
    cam = scene.camera
    parent = cam.parent if cam is not None else None
    if parent is not None and parent.get(OWNED) and parent.name.endswith(" System"):
        body = parent.name[: -len(" System")]
        if body in out:
            local = np.array([list(r) for r in cam.matrix_parent_inverse @ cam.matrix_basis], dtype=np.float64)
            out["__camera__"] = (out[body], local)
    return out
