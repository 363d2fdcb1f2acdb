"""Add-on preferences: default preset, texture resolution, viewport drawing at start."""
import bpy
from bpy.props import BoolProperty, EnumProperty

from .ids import addon_package
from .properties import PRESET_ITEMS

DEFAULTS = {"default_preset": "heliocentric", "texture_resolution": "2048", "viewport_on_start": False}


class GLU_AP_preferences(bpy.types.AddonPreferences):
    bl_idname = addon_package()
    default_preset: EnumProperty(name="Default Preset", items=PRESET_ITEMS, default=DEFAULTS["default_preset"])
    texture_resolution: EnumProperty(
        name="Texture Resolution", default=DEFAULTS["texture_resolution"],
        items=[("2048", "2048 x 1024", "The shipped textures"),
               ("8192", "8192 x 4096", "Made by scripts/make_textures.py --size 8192 --out textures/8192; "
                "falls back to 2048 with a warning when missing")])
    viewport_on_start: BoolProperty(name="Draw in Viewport After Building", default=DEFAULTS["viewport_on_start"],
                                    description="Turn the GL-Universe viewport drawing on after each build")

    def draw(self, context):
        col = self.layout.column()
        col.prop(self, "default_preset")
        col.prop(self, "texture_resolution")
        col.prop(self, "viewport_on_start")


def get(context=None):
    """The preferences, or an object with the defaults when the add-on was registered by a script."""
    context = context or bpy.context
    addon = context.preferences.addons.get(addon_package())
    if addon is not None and addon.preferences is not None:
        return addon.preferences
    return type("Defaults", (), dict(DEFAULTS))()


def register():
    bpy.utils.register_class(GLU_AP_preferences)


def unregister():
    bpy.utils.unregister_class(GLU_AP_preferences)
