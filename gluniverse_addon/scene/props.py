"""The lighting data the draw routine reads and the UI edits: obj.gl_universe, scene.gl_universe."""
import bpy
from bpy.props import EnumProperty, FloatProperty, FloatVectorProperty, StringProperty

SHADING_MODELS = [("blinn", "Blinn-Phong", "Half-vector highlight (2016 default)"),
                  ("phong", "Phong", "Reflection-vector highlight")]
ROLES = [("NONE", "None", "Not made by GL-Universe"), ("BODY", "Body", "A lit body"),
         ("SUN", "Sun", "The light source"), ("STARS", "Stars", "The sky sphere, seen from inside")]


def _redraw_areas(self, context):
    screen = getattr(context, "screen", None)
    for area in (screen.areas if screen else []):
        if area.type == "VIEW_3D":
            area.tag_redraw()


# Blender 4.2's bpy module crashes at interpreter exit when a registered property holds a Python
# update callback; headless there is no viewport to redraw, so the callback is left out.
_redraw = None if (bpy.app.version < (4, 3, 0) and not bpy.app.binary_path) else _redraw_areas


def _colour(name, default, description):
    return FloatVectorProperty(name=name, description=description, subtype="COLOR",
                               size=3, default=default, min=0.0, soft_max=1.0, max=100.0, update=_redraw)


class GLU_PG_body(bpy.types.PropertyGroup):
    body: StringProperty(name="Body", description="The body this object shows")
    role: EnumProperty(name="Role", items=ROLES, default="NONE")
    emissive: _colour("Emissive", (0.0, 0.0, 0.0), "Me: light the surface gives off, times the texture")
    ambient: _colour("Ambient", (1.0, 1.0, 1.0), "Ma: response to global and light ambient, times the texture")
    diffuse: _colour("Diffuse", (1.0, 1.0, 1.0), "Md: Lambert response, times the texture")
    specular: _colour("Specular", (0.0, 0.0, 0.0), "Ms: highlight colour (not textured)")
    shininess: FloatProperty(name="Shininess", description="Specular exponent alpha",
                             default=50.0, min=0.0, max=4096.0, soft_max=256.0, update=_redraw)


class GLU_PG_scene(bpy.types.PropertyGroup):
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
    preset: StringProperty(name="Preset", description="The preset this scene was built from")


CLASSES = (GLU_PG_body, GLU_PG_scene)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Object.gl_universe = bpy.props.PointerProperty(type=GLU_PG_body)
    bpy.types.Scene.gl_universe = bpy.props.PointerProperty(type=GLU_PG_scene)


def unregister():
    del bpy.types.Scene.gl_universe
    del bpy.types.Object.gl_universe
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)


def ensure_registered():
    """Register the PropertyGroups if the add-on is not enabled (scripts, pytest)."""
    if not hasattr(bpy.types.Object, "gl_universe"):
        register()
