"""Build settings shown in the sidebar (scene.gl_universe_build)."""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from ..core.options import DEFAULT_DATE
from ..core.bodies import BODY_NAMES

PRESET_ITEMS = [("heliocentric", "Heliocentric (2016)", "The 2016 scene: Sun at the centre"),
                ("geocentric", "Geocentric (2016)", "The 2016 scene: Earth at the centre"),
                ("solar_system", "Solar System", "All planets, the Moon and Pluto at a real date")]
SCALE_ITEMS = [("classic", "Classic", "The 2016 numbers (classic presets)"),
               ("compressed", "Compressed", "Every body visible in one frame, directions kept"),
               ("true", "True", "1 unit = 1000 km, a focus body at the origin")]
BODY_ITEMS = [(n, n, f"Put {n} at the origin") for n in BODY_NAMES]


class GLU_PG_build(bpy.types.PropertyGroup):
    preset: EnumProperty(name="Preset", items=PRESET_ITEMS, default="heliocentric")
    date: StringProperty(name="Date (UTC)", description="ISO 8601, e.g. 2024-04-08T18:17:00Z", default=DEFAULT_DATE)
    days_per_frame: FloatProperty(name="Days per Frame", description="Simulated days per frame (solar_system)",
                                  default=1.0, min=1e-6, max=3650.0, soft_max=30.0, precision=4)
    frame_start: IntProperty(name="Start", default=1, min=0, max=1_048_573)
    frame_end: IntProperty(name="End", default=250, min=1, max=1_048_574)
    scale: EnumProperty(name="Scale", items=SCALE_ITEMS, default="compressed")
    focus: EnumProperty(name="Focus", items=BODY_ITEMS, default="Sun")
    segments: IntProperty(name="Segments", description="UV-sphere segments (0: automatic, under 0.5 px)",
                          default=0, min=0, max=1024)
    rings: IntProperty(name="Rings", description="UV-sphere rings (0: automatic)", default=0, min=0, max=512)
    tolerance_px: FloatProperty(name="Keyframe Tolerance", description="Keyframe error budget in pixels",
                                default=0.5, min=0.01, max=100.0, subtype="PIXEL")
    textures: BoolProperty(name="Textures", description="Off: flat white bodies", default=True)
    orbit_curves: BoolProperty(name="Orbit Curves", default=False,
                               description="Orbits as curve objects, for EEVEE and Cycles (solar_system)")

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


def register():
    bpy.utils.register_class(GLU_PG_build)
    bpy.types.Scene.gl_universe_build = bpy.props.PointerProperty(type=GLU_PG_build)


def unregister():
    del bpy.types.Scene.gl_universe_build
    bpy.utils.unregister_class(GLU_PG_build)
