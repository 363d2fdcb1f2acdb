"""build_scene(): the 2016 scenes and the real solar system as Blender data.

No bpy.ops and no UI context: the same call works from an operator, a script,
`blender --background` and pytest.  Everything the builder makes carries the custom
property gl_universe_owned and lives in the collection "GL-Universe <preset>"; a rebuild
removes exactly that and nothing the user made.
"""
from __future__ import annotations

import ast
import math

import bpy
import numpy as np
from mathutils import Matrix

from ..core import bodies, classic, ephemeris, keyframes, rotation, scale, sphere
from . import fcurves, materials, mesh, props
from .options import PRESETS, validate

OWNED = "gl_universe_owned"
EPOCH_KEY = "gl_universe_epoch_jd_tdb"
DAYS_KEY = "gl_universe_days_per_frame"
REFERENCE_HEIGHT_PX = 720        # the 2016 window: 1280 x 720


def collection_name(preset):
    return f"GL-Universe {preset}"


def frame_to_jd(scene, frame) -> float:
    """TDB Julian date shown at `frame` (float64; frames may be fractional)."""
    if EPOCH_KEY not in scene:
        raise ValueError(f"scene: {scene.name!r} was not built by GL-Universe")
    return float(scene[EPOCH_KEY]) + (float(frame) - scene.frame_start) * float(scene[DAYS_KEY])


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


def reset_material(ob):
    """Put the object's lighting material back to the values it was built with."""
    saved = ob.get("gl_universe_default_material")
    if not saved:
        raise ValueError(f"object: {ob.name!r} was not built by GL-Universe")
    material = ast.literal_eval(saved)
    for key in ("emissive", "ambient", "diffuse", "specular", "shininess"):
        setattr(ob.gl_universe, key, material[key])


def find_scene(preset):
    for s in bpy.data.scenes:
        if s.get(OWNED) and s.get("gl_universe_preset") == preset:
            return s
    return None


def body_objects(scene):
    """{body name: object} for the bodies (and 'Stars') GL-Universe built in `scene`."""
    coll = bpy.data.collections.get(scene.get("gl_universe_collection", ""))
    if coll is None:
        return {}
    return {o.gl_universe.body: o for o in coll.objects if o.get(OWNED) and o.gl_universe.role != "NONE"}


# ----------------------------------------------------------------------------- cleanup

def _remove_owned(scene, coll_name):
    coll = bpy.data.collections.get(coll_name)
    if coll is None:
        return
    doomed = [o for o in coll.all_objects if o.get(OWNED)]
    datas = {o.data for o in doomed if o.data is not None}
    actions = {o.animation_data.action for o in doomed if o.animation_data and o.animation_data.action}
    mats = {s.material for o in doomed for s in o.material_slots if s.material is not None}
    for o in doomed:
        bpy.data.objects.remove(o)
    for a in actions:
        if a.get(OWNED) and a.users == 0:
            bpy.data.actions.remove(a)
    for d in datas:
        if d.get(OWNED) and d.users == 0:
            collection = {bpy.types.Mesh: bpy.data.meshes, bpy.types.Light: bpy.data.lights,
                          bpy.types.Camera: bpy.data.cameras}.get(type(d))
            if collection is not None:
                collection.remove(d)
    for m in mats:
        if m.get(OWNED) and m.users == 0:
            bpy.data.materials.remove(m)


def _scene_and_collection(preset):
    scene = find_scene(preset)
    if scene is None:
        scene = bpy.data.scenes.new(collection_name(preset))
        scene[OWNED] = True
        scene["gl_universe_preset"] = preset
    name = scene.get("gl_universe_collection") or collection_name(preset)
    _remove_owned(scene, name)
    coll = bpy.data.collections.get(name)
    if coll is None or not coll.get(OWNED):
        coll = bpy.data.collections.new(name)
        coll[OWNED] = True
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    scene["gl_universe_collection"] = coll.name
    return scene, coll


# ----------------------------------------------------------------------------- objects

class _Builder:
    def __init__(self, scene, coll, opts):
        self.scene, self.coll, self.o = scene, coll, opts
        self.f0, self.f1 = opts["frame_start"], opts["frame_end"]

    def obj(self, name, data=None, parent=None, location=(0, 0, 0)):
        ob = bpy.data.objects.new(name, data)
        ob[OWNED] = True
        self.coll.objects.link(ob)
        ob.parent = parent
        ob.location = location
        if data is None:
            ob.empty_display_type = "PLAIN_AXES"
            ob.empty_display_size = 0.5
        return ob

    def body(self, name, radius_eq, radius_polar, segments, rings, material, *, parent=None,
             location=(0, 0, 0), role="BODY", texture=None, flat=(1, 1, 1), inside=False):
        me = mesh.uv_sphere_mesh(name, segments, rings, radius_eq, radius_polar, inside=inside)
        ob = self.obj(name, me, parent, location)
        image = None
        if self.o["textures"] and texture:
            image = materials.load_image(texture, name, self.o["texture_size"])
        # textures=False: flat white bodies (for comparisons); the sky keeps its dark flat colour.
        colour = tuple(flat) if self.o["textures"] or role == "STARS" else (1.0, 1.0, 1.0)
        emissive = role in ("SUN", "STARS")
        me.materials.append(materials.body_material(f"GL-Universe {name}", image, colour, emissive=emissive))
        ob["gl_universe_image"] = image.name if image else ""
        ob["gl_universe_flat_color"] = colour
        ob["gl_universe_radii"] = (float(radius_eq), float(radius_eq), float(radius_polar))
        ob["gl_universe_default_material"] = repr({k: (tuple(v) if isinstance(v, (list, tuple)) else v)
                                                   for k, v in material.items()})
        g = ob.gl_universe
        g.body, g.role = name, role
        for key in ("emissive", "ambient", "diffuse", "specular"):
            setattr(g, key, material[key])
        g.shininess = material["shininess"]
        return ob

    def spin(self, ob, deg_per_frame, phase_deg=0.0):
        if deg_per_frame == 0:
            return
        period = 360.0 / abs(deg_per_frame)
        turn = math.copysign(2 * math.pi, deg_per_frame)
        p0 = math.radians(phase_deg)
        fcurves.write_plan(ob, "rotation_euler", keyframes.linear_cycle(self.f0, period, p0, p0 + turn), 2)

    def path(self, ob, trajectory, budget, **ellipse):
        plan = keyframes.plan(trajectory, float(self.f0), float(self.f1), budget, **ellipse)
        fcurves.write_plan(ob, "location", plan)
        return plan


def _material_from_classic(m):
    e, d, s = m["emissive"], m["diffuse"], m["specular"]
    return {"emissive": (e,) * 3, "ambient": (1.0,) * 3, "diffuse": (d,) * 3, "specular": (s,) * 3,
            "shininess": m["shininess"]}


def _camera(b, location, rotation, fov_deg, clip):
    cam_data = bpy.data.cameras.new("GL-Universe camera")
    cam_data[OWNED] = True
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(fov_deg)
    cam_data.clip_start, cam_data.clip_end = clip
    cam = b.obj("GL-Universe camera", cam_data)
    cam.location = location
    cam.rotation_euler = rotation
    b.scene.camera = cam
    return cam


def _stars(b, radius, segments):
    white = {"emissive": (1.0,) * 3, "ambient": (0.0,) * 3, "diffuse": (0.0,) * 3,
             "specular": (0.0,) * 3, "shininess": 1.0}
    return b.body("Stars", radius, radius, segments, max(sphere.MIN_RINGS, segments // 2), white,
                  role="STARS", texture="stars.png", flat=(0.002, 0.002, 0.003), inside=True)


def _tessellation(opts, max_radius_px):
    seg = opts["segments"] or sphere.segments_for(max_radius_px, opts["tolerance_px"])
    rings = opts["rings"] or max(sphere.MIN_RINGS, seg // 2)
    return seg, rings


def _build_classic(b, preset):
    data = classic.load()
    bodies_ = classic.scene(preset)
    fps = b.o["fps"]
    cam_dist = data["scene"]["camera_location_gl"][2]
    fov = data["scene"]["camera_fov_deg"]
    px_per_unit = REFERENCE_HEIGHT_PX / 2 / (cam_dist * math.tan(math.radians(fov) / 2))
    seg, rings = _tessellation(b.o, max(c.radius for c in bodies_.values()) * px_per_unit)
    systems = {}
    for name in ("Sun", "Earth", "Venus", "Mars", "Jupiter", "Neptune", "Moon"):
        c = bodies_.get(name)
        if c is None:
            continue
        parent = systems.get(c.parent)
        if c.orbit_rate:
            pivot = b.obj(f"{name} Orbit", parent=parent)
            b.spin(pivot, c.orbit_rate / fps)
            parent = b.obj(f"{name} System", parent=pivot, location=(c.orbit_radius, 0, 0))
        systems[name] = parent
        role = "SUN" if name == "Sun" else "BODY"
        body_data = bodies.get(name)
        ob = b.body(name, c.radius, c.radius, seg, rings, _material_from_classic(c.material), parent=parent,
                    role=role, texture=body_data.texture, flat=body_data.flat_color)
        if role == "SUN":
            ob["gl_universe_core_radius"] = float(c.core_radius or c.radius)
            ob["gl_universe_unlit_only"] = bool(c.unlit_only)
        b.spin(ob, c.spin_rate / fps)
    _stars(b, data["scene"]["stars_radius"], seg)
    # The 2016 camera: GL (0, 0, 100) looking down -Z is Blender (0, -100, 0) looking along +Y.
    _camera(b, (0.0, -cam_dist, 0.0), (math.pi / 2, 0.0, 0.0), fov, data["scene"]["clip"])
    b.scene.gl_universe.global_ambient = (data["scene"]["global_ambient"],) * 3
    return 1.0 / (fps * 86400.0)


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


def _build_solar_system(b):
    o = b.o
    extent = scale.heliocentric(np.array([49.0 * scale.AU_KM, 0, 0]), o["scale"])[0] if o["scale"] != "true" \
        else 8.0 * bodies.get(o["focus"]).radius_equatorial_km / scale.TRUE_KM_PER_UNIT
    fov = 40.0
    cam_dist = extent / math.tan(math.radians(fov) / 2) if o["scale"] != "true" else extent
    units_per_px = 2 * cam_dist * math.tan(math.radians(fov) / 2) / REFERENCE_HEIGHT_PX
    budget = o["tolerance_px"] * units_per_px
    b.scene["gl_universe_key_budget"] = budget         # scene units; tests and the UI read it
    radii = {n: scale.radius(bodies.get(n).radius_equatorial_km, o["scale"]) for n in bodies.BODY_NAMES}
    seg, rings = _tessellation(o, max(radii.values()) / units_per_px if o["scale"] != "true" else 400.0)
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
        R = rotation.orientation(name, o["jd_tdb"])
        w = rotation.elements(name, o["jd_tdb"])[2][0]
        tilt = R @ np.array([[math.cos(-math.radians(w)), -math.sin(-math.radians(w)), 0],
                             [math.sin(-math.radians(w)), math.cos(-math.radians(w)), 0], [0, 0, 1]])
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
    _stars(b, stars_radius, seg)
    elev = math.radians(25.0)
    _camera(b, (0.0, -cam_dist * math.cos(elev), cam_dist * math.sin(elev)), (math.pi / 2 - elev, 0, 0),
            fov, (max(1e-3, extent * 1e-4), stars_radius * 3))
    return days_per_frame


def build_scene(preset, **options) -> "bpy.types.Scene":
    """Build (or rebuild) a preset as a Blender scene and return it.

    preset: "geocentric", "heliocentric" (the 2016 scenes) or "solar_system".
    options: date, days_per_frame, frame_start, frame_end, fps, scale ("classic" |
    "compressed" | "true"), focus, segments, rings, tolerance_px, textures.
    Bad options raise ValueError naming the option before anything changes.
    """
    opts = validate(preset, options)
    props.ensure_registered()
    scene, coll = _scene_and_collection(preset)
    scene.frame_start, scene.frame_end = opts["frame_start"], opts["frame_end"]
    scene.render.fps, scene.render.fps_base = opts["fps"], 1.0
    scene.render.resolution_x, scene.render.resolution_y = 1280, 720
    scene.view_settings.view_transform = "Standard"   # GL_UNIVERSE frames: plain sRGB of linear light
    scene.gl_universe.preset = preset
    b = _Builder(scene, coll, opts)
    if preset == "solar_system":
        days = _build_solar_system(b)
    else:
        days = _build_classic(b, preset)
    scene[EPOCH_KEY] = float(opts["jd_tdb"])
    scene[DAYS_KEY] = float(days)
    scene["gl_universe_options"] = repr({k: v for k, v in opts.items()})
    sun = body_objects(scene).get("Sun")
    if sun is not None:
        light_data = bpy.data.lights.new("GL-Universe Sun light", "POINT")
        light_data[OWNED] = True
        light_data.energy = 1e4 if preset != "solar_system" else 1e6
        light_data.shadow_soft_size = 0.0
        b.obj("Sun Light", light_data, parent=sun)
    scene.frame_set(scene.frame_start)
    return scene
