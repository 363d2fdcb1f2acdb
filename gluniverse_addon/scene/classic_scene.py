"""The 2016 heliocentric and geocentric scenes, with their own sizes, distances, rates and directions."""
import math

from ..core import bodies, classic
from .builder import camera, material_from_classic, stars


def build(b, preset):
    data = classic.load()
    bodies_ = classic.scene(preset)
    fps = b.o["fps"]
    cam_dist = data["scene"]["camera_location_gl"][2]
    fov = data["scene"]["camera_fov_deg"]
    seg, rings = b.o["segments"], b.o["rings"]
    systems = {}
    for name in ("Sun", "Earth", "Venus", "Mars", "Jupiter", "Neptune", "Moon"):
        c = bodies_.get(name)
        if c is None:
            continue
        parent = systems.get(c.parent)
        if c.orbit_rate:
            pivot = b.obj(f"{name} Orbit", parent=parent, role="PIVOT", body=name)
            b.spin(pivot, c.orbit_rate / fps)
            parent = b.obj(f"{name} System", parent=pivot, location=(c.orbit_radius, 0, 0), role="SYSTEM", body=name)
        systems[name] = parent
        role = "SUN" if name == "Sun" else "BODY"
        body_data = bodies.get(name)
        ob = b.body(name, c.radius, c.radius, seg, rings, material_from_classic(c.material), parent=parent,
                    role=role, texture=body_data.texture, flat=body_data.flat_color,
                    true_radii_km=(body_data.radius_equatorial_km, body_data.radius_equatorial_km,
                                   body_data.radius_polar_km))
        if role == "SUN":
            ob.gl_universe.core_radius = float(c.core_radius or c.radius)
            ob.gl_universe.unlit_only = bool(c.unlit_only)
        b.spin(ob, c.spin_rate / fps)
    stars(b, data["scene"]["stars_radius"], seg)
    # The 2016 camera: GL (0, 0, 100) looking down -Z is Blender (0, -100, 0) looking along +Y.
    camera(b, (0.0, -cam_dist, 0.0), (math.pi / 2, 0.0, 0.0), fov, data["scene"]["clip"])
    b.lighting["global_ambient"] = (data["scene"]["global_ambient"],) * 3
