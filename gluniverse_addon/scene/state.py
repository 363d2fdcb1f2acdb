"""The typed GL-Universe state every room reads: scene.gl_universe and obj.gl_universe.

scene.gl_universe holds what a build was made from (preset, one epoch, days per frame, scale, focus,
budget), what it owns (the data-blocks it made, by pointer), the lighting of the report's model and
the drawing settings.  obj.gl_universe holds a body's role, radii and material.  Nothing here is a
string-keyed custom property; `version` lets later releases migrate saved files.

Blender stores float properties in float32; the epoch Julian date and the days per frame need
float64, so each is kept as an exact pair of float32 (hi + lo, about 48 bits) behind a property.
The classes' methods and update callbacks come from state_methods, a module without bpy (see there).
"""
import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       FloatVectorProperty, IntProperty, PointerProperty, StringProperty)

from ..core import constants, photometry
from .state_methods import BodyMethods, SceneMethods, join_double, split_double  # noqa: F401
from .state_methods import redraw_areas as _redraw

STATE_VERSION = 2
PHOTOMETRY_MODES = [("report", "Report", "The 2016 report's model (the 2016 presets)"),
                    ("physical", "Physical", "Measured albedos, phase laws and irradiance from the true distance "
                                             "(solar_system)")]
SHADING_MODELS = [("blinn", "Blinn-Phong", "Half-vector highlight (2016 default)"),
                  ("phong", "Phong", "Reflection-vector highlight")]
ROLES = [("NONE", "None", "Not a GL-Universe object"), ("BODY", "Body", "A lit body"),
         ("SUN", "Sun", "The light source"), ("STARS", "Stars", "The sky sphere, seen from inside"),
         ("SYSTEM", "System", "A body's orbit anchor (moves along the path)"),
         ("AXIS", "Axis", "A body's pole and node at the epoch"),
         ("PIVOT", "Pivot", "A 2016 orbit pivot (turns about +Z)"),
         ("CAMERA", "Camera", "The GL-Universe camera"), ("LIGHT", "Light", "A lamp for EEVEE and Cycles"),
         ("OTHER", "Other", "Made by GL-Universe")]
BODY_ROLES = ("BODY", "SUN", "STARS")
PRESET_ITEMS = [("NONE", "None", "Not built by GL-Universe")] + [(p, p, "") for p in constants.PRESETS]
SCALE_ITEMS = [(m, m, "") for m in constants.SCALES]


def _colour(name, default, description):
    return FloatVectorProperty(name=name, description=description, subtype="COLOR",
                               size=3, default=default, min=0.0, soft_max=1.0, max=100.0, update=_redraw)


class GLU_PG_owned(bpy.types.PropertyGroup):
    """One data-block a build made (a pointer: a user's copy of it is not it)."""
    id: PointerProperty(type=bpy.types.ID)


class GLU_PG_body(BodyMethods, bpy.types.PropertyGroup):
    version: IntProperty(name="Version", default=STATE_VERSION)
    body: StringProperty(name="Body", description="The body this object shows")
    role: EnumProperty(name="Role", items=ROLES, default="NONE")
    radii: FloatVectorProperty(name="Radii", size=3, default=(1.0, 1.0, 1.0),
                               description="Ellipsoid semi-axes in scene units (x, y, z = pole)")
    true_radii_km: FloatVectorProperty(name="True Radii (km)", size=3, default=(1.0, 1.0, 1.0))
    core_radius: FloatProperty(name="Core Radius", default=0.0, description="The Sun's unlit core (scene units)")
    unlit_only: BoolProperty(name="Unlit Only", default=False, description="Draw only the unlit core (2016 Sun)")
    image: PointerProperty(name="Image", type=bpy.types.Image)
    flat_color: FloatVectorProperty(name="Flat Colour", subtype="COLOR", size=3, default=(1.0, 1.0, 1.0),
                                    min=0.0, max=1.0)
    emissive: _colour("Emissive", (0.0, 0.0, 0.0), "Me: light the surface gives off, times the texture")
    ambient: _colour("Ambient", (1.0, 1.0, 1.0), "Ma: response to global and light ambient, times the texture")
    diffuse: _colour("Diffuse", (1.0, 1.0, 1.0), "Md: Lambert response, times the texture")
    specular: _colour("Specular", (0.0, 0.0, 0.0), "Ms: highlight colour (not textured)")
    shininess: FloatProperty(name="Shininess", description="Specular exponent alpha",
                             default=50.0, min=0.0, max=4096.0, soft_max=256.0, update=_redraw)
    default_emissive: FloatVectorProperty(size=3, default=(0.0, 0.0, 0.0))
    default_ambient: FloatVectorProperty(size=3, default=(1.0, 1.0, 1.0))
    default_diffuse: FloatVectorProperty(size=3, default=(1.0, 1.0, 1.0))
    default_specular: FloatVectorProperty(size=3, default=(0.0, 0.0, 0.0))
    default_shininess: FloatProperty(default=50.0)
    saved_display: StringProperty(name="Saved Display", description="display_type before viewport drawing")


class GLU_PG_scene(SceneMethods, bpy.types.PropertyGroup):
    version: IntProperty(name="Version", default=STATE_VERSION)
    # What the scene was built from (written once per build, read by every room).
    preset: EnumProperty(name="Preset", items=PRESET_ITEMS, default="NONE")
    build_id: StringProperty(name="Build", description="Identity of the last build")
    date: StringProperty(name="Date (UTC)", description="The date at the epoch frame, as given")
    epoch_jd_parts: FloatVectorProperty(size=2, default=(0.0, 0.0), description="TDB JD at the epoch frame")
    days_per_frame_parts: FloatVectorProperty(size=2, default=(1.0, 0.0))
    epoch_frame: IntProperty(name="Epoch Frame", default=1, description="The frame that shows the date")
    scale: EnumProperty(name="Scale", items=SCALE_ITEMS, default="compressed")
    focus: StringProperty(name="Focus", default="Sun")
    tolerance_px: FloatProperty(name="Tolerance", default=0.5, subtype="PIXEL")
    key_budget: FloatProperty(name="Key Budget", description="Keyframe error budget in scene units")
    build_fps: IntProperty(name="Build FPS", default=24, description="Frames per second the rates were keyed for")
    textures: BoolProperty(default=True)
    texture_size: IntProperty(default=2048)
    collection: PointerProperty(type=bpy.types.Collection, description="The collection the build made")
    owned: CollectionProperty(type=GLU_PG_owned)
    viewport: BoolProperty(name="Viewport Drawing", default=False, description="Draw with GL-Universe here")
    # The report's lighting.
    global_ambient: _colour("Global Ambient", (0.1, 0.1, 0.1), "Ga: ambient light everywhere")
    light_ambient: _colour("Light Ambient", (0.0, 0.0, 0.0), "La: ambient part of the Sun's light, attenuated")
    light_color: _colour("Light Colour", (1.0, 1.0, 1.0), "Lc: diffuse and specular colour of the Sun's light")
    kc: FloatProperty(name="Constant", description="kc in att = 1 / (kc + kl d + kq d^2)",
                      default=1.0, min=0.0, max=1e6, update=_redraw)
    kl: FloatProperty(name="Linear", description="kl, per scene unit", default=0.0, min=0.0, max=1e6,
                      precision=6, update=_redraw)
    kq: FloatProperty(name="Quadratic", description="kq, per scene unit squared", default=0.0, min=0.0,
                      max=1e6, precision=8, update=_redraw)
    shading_model: EnumProperty(name="Shading", items=SHADING_MODELS, default="blinn", update=_redraw)
    # The physical photometry (solar_system; docs/lighting.md "Photometry").
    photometry: EnumProperty(name="Photometry", items=PHOTOMETRY_MODES, default="report", update=_redraw,
                             description="How the bodies are lit: the report's model or the physical photometry")
    exposure: FloatProperty(name="Exposure", default=photometry.DEFAULT_EXPOSURE, min=photometry.EXPOSURE_RANGE[0],
                            max=photometry.EXPOSURE_RANGE[1], soft_min=-12.0, soft_max=12.0, precision=2,
                            update=_redraw, description="Stops (EV): a pixel is 2^EV x I/F x (1 AU / r)^2 "
                            "(physical photometry; 0: a lit Earth fills the range)")
    auto_exposure: BoolProperty(name="Auto Exposure", default=False, update=_redraw,
                                description="Meter the brightest lit body in view instead of the fixed exposure "
                                "(it then shifts the metered value)")
    # Drawing settings (sky, system view, antialiasing).
    show_orbits: BoolProperty(name="Orbits", default=False, update=_redraw)
    show_labels: BoolProperty(name="Labels", default=False, update=_redraw)
    show_markers: BoolProperty(name="Markers", default=True, update=_redraw)
    show_rings: BoolProperty(name="Saturn's Rings", default=True, update=_redraw,
                             description="The rings, their shadow on Saturn and Saturn's on them (solar_system)")
    show_atmosphere: BoolProperty(name="Atmosphere", default=True, update=_redraw,
                                  description="The Earth's scattering shell (solar_system)")
    limb_darkening: BoolProperty(name="Limb Darkening", default=True, update=_redraw,
                                 description="The Sun's disc darker toward its edge (solar_system)")
    sun_glare: FloatProperty(name="Sun Glare", default=0.1, min=0.0, max=1.0, update=_redraw,
                             description="Glare around the Sun's disc, relative to the disc at its limb "
                             "(0: none; the reference checks use none)")
    aa_samples: IntProperty(name="Samples", description="Antialiasing samples per pixel (GL_UNIVERSE frames)",
                            default=4, min=1, max=64)
    star_brightness: FloatProperty(name="Star Brightness", default=1.0, min=1e-3, max=1e3, update=_redraw)
    limiting_magnitude: FloatProperty(name="Limiting Magnitude", description="Faintest stars drawn (V); the "
                                      "catalogue holds stars to V 9", default=8.0, min=-2.0, max=9.0, update=_redraw)
    show_hud: BoolProperty(name="Date Overlay", default=False, update=_redraw,
                           description="The frame's UTC date and time bottom left, as render.py --hud draws it")


CLASSES = (GLU_PG_owned, GLU_PG_body, GLU_PG_scene)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Object.gl_universe = PointerProperty(type=GLU_PG_body)
    bpy.types.Scene.gl_universe = PointerProperty(type=GLU_PG_scene)


def unregister():
    del bpy.types.Scene.gl_universe
    del bpy.types.Object.gl_universe
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)


def ensure_registered():
    """Register the PropertyGroups if the add-on is not enabled (scripts, pytest)."""
    if not hasattr(bpy.types.Object, "gl_universe"):
        register()
