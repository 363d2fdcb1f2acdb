"""The GL-Universe draw handler in the 3D viewport (SpaceView3D, POST_VIEW).

Added once, removed on disable and unregister, re-established after a file load when the
scene had it on, harmless in background mode (the callback never runs there).  While it is on,
the bodies' own display is set to bounds so Blender's shading does not z-fight with ours;
turning it off restores each object's display type.  The callback never raises: the first
error is reported once and the handler turns itself off.
"""
from __future__ import annotations

import bpy

from ..scene.ownership import body_objects
from . import batches

_handle = None
_last_error = None


def is_enabled() -> bool:
    return _handle is not None


def last_error():
    return _last_error


def _hide_bodies(scene):
    for ob in body_objects(scene).values():
        if not ob.gl_universe.saved_display:
            ob.gl_universe.saved_display = ob.display_type
            ob.display_type = "BOUNDS"


def _restore_bodies(scene):
    for ob in body_objects(scene).values():
        if ob.gl_universe.saved_display:
            ob.display_type = ob.gl_universe.saved_display
            ob.gl_universe.saved_display = ""


def draw_callback():
    """What the handler runs: draw the active scene with the region's matrices."""
    global _last_error
    try:
        context = bpy.context
        region_data = context.region_data
        scene = context.scene
        if region_data is None or scene is None or not body_objects(scene):
            return
        _draw_composited(scene, context.evaluated_depsgraph_get(), region_data.view_matrix,
                         region_data.window_matrix)
    except Exception as exc:                  # never raise inside Blender's draw loop
        _last_error = f"{type(exc).__name__}: {exc}"
        print(f"GL-Universe: viewport drawing failed and was turned off: {_last_error}")
        bpy.app.timers.register(_remove_later, first_interval=0.0)   # not from inside the callback


_frame = {}


def _draw_composited(scene, depsgraph, view, window):
    """Draw the scene in linear light into an offscreen of the target's size, then encode it to sRGB
    over the viewport: additive sky light then adds in linear light, exactly as in rendered frames."""
    import gpu
    from gpu_extras.batch import batch_for_shader
    from .scene_draw import draw_scene
    from .shaders import blit_shader
    w, h = gpu.state.viewport_get()[2:]
    target = gpu.state.active_framebuffer_get()     # making an offscreen unbinds it: bind it back below
    off = _frame.get("offscreen")
    if off is None or (off.width, off.height) != (w, h):
        if off is not None:
            off.free()
        off = _frame["offscreen"] = gpu.types.GPUOffScreen(w, h, format="RGBA16F")
    with off.bind():
        fb = gpu.state.active_framebuffer_get()
        fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
        draw_scene(scene, depsgraph, view, window, encode_srgb=False, for_render=False)
    shader = blit_shader()
    batch = _frame.get("batch")
    if batch is None:
        batch = _frame["batch"] = batch_for_shader(shader, "TRIS", {"pos": [(-1, -1), (3, -1), (-1, 3)]})
    saved = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
    try:
        with target.bind():
            gpu.state.depth_test_set("NONE")
            gpu.state.depth_mask_set(False)
            gpu.state.blend_set("NONE")
            shader.bind()
            shader.uniform_sampler("linear_frame", off.texture_color)
            batch.draw(shader)
            if scene.gl_universe.show_hud:
                from . import hud
                lines = hud.hud_lines(scene, scene.frame_current, hud.parse_items(hud.DEFAULT_ITEMS))
                gpu.state.blend_set("ALPHA")
                hud.draw_backdrop(lines, h, (w, h))
                hud.draw_text(lines, h, (w, h))
    finally:
        gpu.state.depth_test_set(saved[0])
        gpu.state.depth_mask_set(saved[1])
        gpu.state.blend_set(saved[2])


def free():
    """Release the viewport's offscreen (on unregister)."""
    off = _frame.pop("offscreen", None)
    if off is not None:
        off.free()
    _frame.clear()


def _remove_later():
    remove()
    return None                    # a timer that returns None runs once


def add():
    """Install the handler (once)."""
    global _handle, _last_error
    if _handle is None:
        _last_error = None
        _handle = bpy.types.SpaceView3D.draw_handler_add(draw_callback, (), "WINDOW", "POST_VIEW")
    _redraw()


def remove():
    global _handle
    if _handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_handle, "WINDOW")
        _handle = None
    _redraw()


def enable(scene):
    scene.gl_universe.viewport = True
    _hide_bodies(scene)
    add()


def disable(scene):
    scene.gl_universe.viewport = False
    _restore_bodies(scene)
    remove()


def _redraw():
    wm = getattr(bpy.context, "window_manager", None)
    for window in (wm.windows if wm else []):
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


@bpy.app.handlers.persistent
def _on_load_post(*_args):
    remove()
    scene = bpy.context.scene
    if scene is not None and getattr(scene, "gl_universe", None) is not None and scene.gl_universe.viewport:
        add()


def register():
    if _on_load_post not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(_on_load_post)
    if batches.on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(bpy.app.handlers.persistent(batches.on_depsgraph_update))
    for handlers in (bpy.app.handlers.undo_post, bpy.app.handlers.redo_post):
        if batches.on_undo not in handlers:
            handlers.append(bpy.app.handlers.persistent(batches.on_undo))


def unregister():
    if _on_load_post in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_on_load_post)
    if batches.on_depsgraph_update in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(batches.on_depsgraph_update)
    for handlers in (bpy.app.handlers.undo_post, bpy.app.handlers.redo_post):
        if batches.on_undo in handlers:
            handlers.remove(batches.on_undo)
    remove()
    free()
