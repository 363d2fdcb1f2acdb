"""Run in a fresh interpreter with BLENDER_USER_RESOURCES set: install the zip, cycle it, render."""
import sys

import bpy
import addon_utils

zip_path = sys.argv[1]
res = bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
assert res == {"FINISHED"}, res
module = "bl_ext.user_default.gl_universe"
assert module in bpy.context.preferences.addons, list(bpy.context.preferences.addons.keys())


def engine_registered():
    return any(getattr(c, "bl_idname", "") == "GL_UNIVERSE" and c.is_registered for c in bpy.types.RenderEngine.__subclasses__())


assert hasattr(bpy.types.Object, "gl_universe") and engine_registered()
for _ in range(3):
    addon_utils.disable(module, default_set=True)
    assert not hasattr(bpy.types.Object, "gl_universe"), "properties left behind"
    assert not engine_registered(), "engine left behind"
    addon_utils.enable(module, default_set=True)
    assert hasattr(bpy.types.Object, "gl_universe")
mod = sys.modules[module]
build = sys.modules[module + ".build"]
scene = build.build_scene("geocentric", textures=True)
scene.render.engine = "GL_UNIVERSE"
scene.render.resolution_x, scene.render.resolution_y = 64, 36
bpy.context.window.scene = scene
bpy.ops.render.render(scene=scene.name)
img = bpy.data.images["Render Result"]
assert img is not None
print("EXTENSION-OK", mod.__name__)
