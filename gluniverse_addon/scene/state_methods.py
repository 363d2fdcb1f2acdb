"""The Python side of the add-on's PropertyGroups (methods, properties, update callbacks), in a module
that never binds the `bpy` module.

Blender keeps a registered class, and bpy 4.2 keeps every PropertyGroup class it ever registered, until
the process ends.  A function on such a class holds its module's globals; when those globals hold the
`bpy` module, bpy is never freed, so Blender's own exit (run when bpy is freed) never runs: bpy 4.2 then
segfaults and 4.5 hangs in C++ static destructors (docs/drawing.md, "Teardown").  So the PropertyGroups
take their functions from the mixins here, and this module imports only the bpy-free core and NumPy
(tests/test_exit.py checks it).
"""
import numpy as np

from ..core import constants


def redraw_areas(self, context):
    """Update callback: redraw the 3D viewports (the GL-Universe drawing reads the new value)."""
    screen = getattr(context, "screen", None)
    for area in (screen.areas if screen else []):
        if area.type == "VIEW_3D":
            area.tag_redraw()


def split_double(x):
    """(hi, lo) float32 pair whose sum is x to about 48 bits."""
    hi = float(np.float32(x))
    return hi, float(np.float32(float(x) - hi))


def join_double(pair):
    return float(pair[0]) + float(pair[1])


class BodyMethods:
    """obj.gl_universe (GLU_PG_body)."""

    @property
    def radius(self):
        """Equatorial radius in scene units."""
        return float(self.radii[0])

    def set_material(self, material, *, as_default=True):
        for key in constants.MATERIAL_COLOURS:
            setattr(self, key, material[key])
            if as_default:
                setattr(self, "default_" + key, material[key])
        self.shininess = material["shininess"]
        if as_default:
            self.default_shininess = material["shininess"]

    def reset_material(self):
        for key in constants.MATERIAL_COLOURS:
            setattr(self, key, getattr(self, "default_" + key))
        self.shininess = self.default_shininess


class SceneMethods:
    """scene.gl_universe (GLU_PG_scene)."""

    @property
    def built(self):
        return self.preset != "NONE"

    @property
    def epoch_jd(self):
        return join_double(self.epoch_jd_parts)

    @epoch_jd.setter
    def epoch_jd(self, value):
        self.epoch_jd_parts = split_double(value)

    @property
    def days_per_frame(self):
        return join_double(self.days_per_frame_parts)

    @days_per_frame.setter
    def days_per_frame(self, value):
        self.days_per_frame_parts = split_double(value)

    def owned_ids(self):
        return [item.id for item in self.owned if item.id is not None]


class BuildMethods:
    """scene.gl_universe_build (ui.properties.GLU_PG_build)."""

    def options(self):
        """The build_scene keyword arguments these settings stand for."""
        opts = {"frame_start": self.frame_start, "frame_end": self.frame_end, "textures": self.textures,
                "tolerance_px": self.tolerance_px}
        if self.segments:
            opts["segments"] = self.segments
        if self.rings:
            opts["rings"] = self.rings
        if self.preset == "solar_system":
            opts.update(date=self.date, days_per_frame=self.days_per_frame, scale=self.scale,
                        orbit_curves=self.orbit_curves)
            if self.scale == "true":
                opts["focus"] = self.focus
        return opts
