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
prefs = bpy.context.preferences.addons[module].preferences
assert (prefs.default_preset, prefs.texture_resolution, prefs.viewport_on_start) == ("heliocentric", "2048", False)
for _ in range(100):
    addon_utils.disable(module, default_set=True)
    assert not hasattr(bpy.types.Object, "gl_universe"), "properties left behind"
    assert not engine_registered(), "engine left behind"
    addon_utils.enable(module, default_set=True)
    assert hasattr(bpy.types.Object, "gl_universe")
mod = sys.modules[module]
build = sys.modules[module + ".scene"]
scene = build.build_scene("geocentric", textures=True)
scene.render.engine = "GL_UNIVERSE"
scene.render.resolution_x, scene.render.resolution_y = 64, 36
bpy.context.window.scene = scene
bpy.ops.render.render(scene=scene.name)
import os, tempfile  # noqa: E401
frame = os.path.join(tempfile.mkdtemp(), "frame.png")
bpy.data.images["Render Result"].save_render(frame, scene=scene)
img = bpy.data.images.load(frame)
px = [img.pixels[i] for i in range(0, len(img.pixels), 4)]
assert img.size[:] == (64, 36) and max(px) > 0.5, (img.size[:], max(px))     # the lit Earth is in the frame
addon_utils.disable(module, default_set=True)
repo_index = next(i for i, r in enumerate(bpy.context.preferences.extensions.repos) if r.module == "user_default")
res = bpy.ops.extensions.package_uninstall(repo_index=repo_index, pkg_id="gl_universe")
assert res == {"FINISHED"}, res
assert module not in bpy.context.preferences.addons
assert not hasattr(bpy.types.Object, "gl_universe")
print("EXTENSION-OK", mod.__name__)
