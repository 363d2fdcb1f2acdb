"""The pieces every preset is built from: owned objects, UV-sphere bodies, spin and path keys,
the camera and the sky."""
import math

import bpy

from ..core import keyframes, sphere
from . import fcurves, materials, mesh
from .ownership import OWNED

REFERENCE_HEIGHT_PX = 720        # the 2016 window: 1280 x 720


class Builder:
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
             role="BODY", texture=None, flat=(1, 1, 1), inside=False):
        me = mesh.uv_sphere_mesh(name, segments, rings, radius_eq, radius_polar, inside=inside)
        ob = self.obj(name, me, parent)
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


def material_from_classic(m):
    e, d, s = m["emissive"], m["diffuse"], m["specular"]
    return {"emissive": (e,) * 3, "ambient": (1.0,) * 3, "diffuse": (d,) * 3, "specular": (s,) * 3,
            "shininess": m["shininess"]}


def camera(b, location, rotation, fov_deg, clip):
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


def stars(b, radius, segments):
    white = {"emissive": (1.0,) * 3, "ambient": (0.0,) * 3, "diffuse": (0.0,) * 3,
             "specular": (0.0,) * 3, "shininess": 1.0}
    return b.body("Stars", radius, radius, segments, max(sphere.MIN_RINGS, segments // 2), white,
                  role="STARS", texture="stars.png", flat=(0.002, 0.002, 0.003), inside=True)


def tessellation(opts, max_radius_px):
    seg = opts["segments"] or sphere.segments_for(max_radius_px, opts["tolerance_px"])
    rings = opts["rings"] or max(sphere.MIN_RINGS, seg // 2)
    return seg, rings
