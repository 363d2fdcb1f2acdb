"""The pieces every preset is built from: owned objects, UV-sphere bodies, spin and path keys,
the camera and the sky.  Every data-block made is recorded in Builder.made, so a failed build can
be undone and a successful one owned by identity."""
import math

import bpy

from ..core import keyframes, sphere
from . import fcurves, materials, mesh

REFERENCE_HEIGHT_PX = 720        # the 2016 window: 1280 x 720


class Builder:
    """Builds into a staging collection; build.py swaps it in when everything succeeded."""

    def __init__(self, scene, coll, opts):
        self.scene, self.coll, self.o = scene, coll, opts
        self.f0, self.f1 = opts["frame_start"], opts["frame_end"]
        self.anchor = opts["epoch_frame"]
        self.made = []              # every ID this build created, in order
        self.camera = None
        self.lighting = {}          # scene.gl_universe lighting values this preset sets

    def own(self, idblock):
        self.made.append(idblock)
        return idblock

    def obj(self, name, data=None, parent=None, location=(0, 0, 0), *, role="OTHER", body=""):
        ob = self.own(bpy.data.objects.new(name, data))
        self.coll.objects.link(ob)
        ob.parent = parent
        ob.location = location
        ob.gl_universe.role, ob.gl_universe.body = role, body
        if data is None:
            ob.empty_display_type = "PLAIN_AXES"
            ob.empty_display_size = 0.5
        return ob

    def body(self, name, radius_eq, radius_polar, segments, rings, material, *, parent=None,
             role="BODY", texture=None, flat=(1, 1, 1), inside=False, true_radii_km=None):
        me = self.own(mesh.uv_sphere_mesh(name, segments, rings, radius_eq, radius_polar, inside=inside))
        ob = self.obj(name, me, parent, role=role, body=name)
        image = None
        if self.o["textures"] and texture:
            image = materials.load_image(texture, name, self.o["texture_size"])
        # textures=False: flat white bodies (for comparisons); the sky keeps its dark flat colour.
        colour = tuple(flat) if self.o["textures"] or role == "STARS" else (1.0, 1.0, 1.0)
        emissive = role in ("SUN", "STARS")
        me.materials.append(self.own(materials.body_material(f"GL-Universe {name}", image, colour,
                                                             emissive=emissive)))
        g = ob.gl_universe
        g.image = image
        g.flat_color = colour
        g.radii = (float(radius_eq), float(radius_eq), float(radius_polar))
        g.true_radii_km = true_radii_km or g.radii
        g.set_material(material)
        return ob

    def spin(self, ob, deg_per_frame, phase_deg=0.0):
        """Uniform rotation about local z: `phase_deg` at the epoch frame, repeated forever."""
        if deg_per_frame == 0:
            return
        period = 360.0 / abs(deg_per_frame)
        turn = math.copysign(2 * math.pi, deg_per_frame)
        p0 = math.radians(phase_deg)
        fcurves.write_plan(ob, "rotation_euler", keyframes.linear_cycle(self.anchor, period, p0, p0 + turn), 2)
        self._own_action(ob)

    def path(self, ob, plan):
        """Write a key plan (core.paths) to the object's location."""
        fcurves.write_plan(ob, "location", plan)
        self._own_action(ob)
        return plan

    def _own_action(self, ob):
        action = ob.animation_data.action if ob.animation_data else None
        if action is not None and action not in self.made:
            self.own(action)


def material_from_classic(m):
    e, d, s = m["emissive"], m["diffuse"], m["specular"]
    return {"emissive": (e,) * 3, "ambient": (1.0,) * 3, "diffuse": (d,) * 3, "specular": (s,) * 3,
            "shininess": m["shininess"]}


def camera(b, location, rotation, fov_deg, clip):
    cam_data = b.own(bpy.data.cameras.new("GL-Universe camera"))
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(fov_deg)
    cam_data.clip_start, cam_data.clip_end = clip
    cam = b.obj("GL-Universe camera", cam_data, role="CAMERA")
    cam.location = location
    cam.rotation_euler = rotation
    b.camera = cam
    return cam


def stars(b, radius, segments):
    white = {"emissive": (1.0,) * 3, "ambient": (0.0,) * 3, "diffuse": (0.0,) * 3,
             "specular": (0.0,) * 3, "shininess": 1.0}
    return b.body("Stars", radius, radius, segments, max(sphere.MIN_RINGS, segments // 2), white,
                  role="STARS", texture="stars.png", flat=(0.002, 0.002, 0.003), inside=True)
