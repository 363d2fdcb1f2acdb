"""The 2016 heliocentric and geocentric scenes, with their own sizes, distances, rates and directions."""
import math

from ..core import bodies, classic
from .builder import REFERENCE_HEIGHT_PX, camera, material_from_classic, stars, tessellation


def build(b, preset):
    data = classic.load()
    bodies_ = classic.scene(preset)
    fps = b.o["fps"]
    cam_dist = data["scene"]["camera_location_gl"][2]
    fov = data["scene"]["camera_fov_deg"]
    px_per_unit = REFERENCE_HEIGHT_PX / 2 / (cam_dist * math.tan(math.radians(fov) / 2))
    seg, rings = tessellation(b.o, max(c.radius for c in bodies_.values()) * px_per_unit)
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
        ob = b.body(name, c.radius, c.radius, seg, rings, material_from_classic(c.material), parent=parent,
                    role=role, texture=body_data.texture, flat=body_data.flat_color)
        if role == "SUN":
            ob["gl_universe_core_radius"] = float(c.core_radius or c.radius)
            ob["gl_universe_unlit_only"] = bool(c.unlit_only)
        b.spin(ob, c.spin_rate / fps)
    stars(b, data["scene"]["stars_radius"], seg)
    # The 2016 camera: GL (0, 0, 100) looking down -Z is Blender (0, -100, 0) looking along +Y.
    camera(b, (0.0, -cam_dist, 0.0), (math.pi / 2, 0.0, 0.0), fov, data["scene"]["clip"])
    b.scene.gl_universe.global_ambient = (data["scene"]["global_ambient"],) * 3
    return 1.0 / (fps * 86400.0)
