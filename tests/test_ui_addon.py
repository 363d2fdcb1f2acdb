"""Operators through bpy.ops, registration cycles, preferences, property limits, viewport handler."""
import tempfile
from pathlib import Path

import pytest

pytestmark = pytest.mark.bpy


@pytest.fixture
def addon():
    import bpy
    from gluniverse_addon import registration
    registration.register()
    yield bpy
    registration.unregister()


def _view3d_override(bpy):
    window = bpy.context.window
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return bpy.context.temp_override(window=window, area=area, region=region)


@pytest.mark.quick
def test_build_operator_builds_and_switches_the_window(addon):
    bpy = addon
    bpy.context.scene.gl_universe_build.preset = "solar_system"
    bpy.context.scene.gl_universe_build.frame_end = 50
    assert bpy.ops.glu.build_scene() == {"FINISHED"}
    assert bpy.context.window.scene.gl_universe.preset == "solar_system"
    assert bpy.context.window.scene.gl_universe_build.frame_end == 50
    assert "Neptune" in bpy.data.objects


def test_build_operator_reports_bad_settings(addon):
    bpy = addon
    s = bpy.context.scene.gl_universe_build
    s.preset, s.date = "solar_system", "not a date"
    before = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="date"):
        bpy.ops.glu.build_scene()          # Blender turns the ERROR report into RuntimeError here
    assert len(bpy.data.objects) == before


def test_toggle_switches_between_the_2016_scenes(addon):
    bpy = addon
    bpy.ops.glu.build_scene(preset="heliocentric")
    assert bpy.context.window.scene.gl_universe.preset == "heliocentric"
    bpy.ops.glu.toggle_scene()
    assert bpy.context.window.scene.gl_universe.preset == "geocentric"
    bpy.ops.glu.toggle_scene()
    assert bpy.context.window.scene.gl_universe.preset == "heliocentric"


def test_focus_follows_the_body(addon):
    bpy = addon
    bpy.ops.glu.build_scene(preset="heliocentric")
    scene = bpy.context.window.scene
    assert bpy.ops.glu.focus_body(body="Jupiter") == {"FINISHED"}
    assert scene.camera.parent.name == "Jupiter System"
    scene.frame_set(100)
    cam = scene.camera.matrix_world.translation
    jup = bpy.data.objects["Jupiter"].matrix_world.translation
    assert (cam - jup).length == pytest.approx(6 * 5.0, rel=1e-4)   # six radii away, at any frame


def test_jump_to_date(addon):
    bpy = addon
    s = bpy.context.scene.gl_universe_build
    s.preset, s.date, s.days_per_frame, s.frame_end = "solar_system", "2024-01-01T00:00:00Z", 1.0, 400
    bpy.ops.glu.build_scene()
    scene = bpy.context.window.scene
    bpy.ops.glu.jump_to_date(date="2024-02-01T00:00:00Z")
    assert scene.frame_current == 32
    with pytest.raises(RuntimeError, match="outside"):
        bpy.ops.glu.jump_to_date(date="2030-01-01T00:00:00Z")


def test_reset_material(addon):
    bpy = addon
    bpy.ops.glu.build_scene(preset="heliocentric")
    earth = bpy.data.objects["Earth"]
    earth.gl_universe.shininess = 3.0
    with bpy.context.temp_override(object=earth, active_object=earth):
        assert bpy.ops.glu.reset_material() == {"FINISHED"}
    assert earth.gl_universe.shininess == 50.0


def test_undo_of_a_build(addon):
    """Background mode starts without an undo stack (ed.undo_push initialises it) and does not push
    the step an UNDO operator gets in the interface, so the test pushes it as the window manager would."""
    bpy = addon
    with _view3d_override(bpy):
        bpy.ops.ed.undo_push(message="initialise")
        bpy.ops.ed.undo_push(message="before the build")
        objects, scenes = len(bpy.data.objects), len(bpy.data.scenes)
        assert bpy.ops.glu.build_scene(preset="geocentric") == {"FINISHED"}
        assert len(bpy.data.scenes) == scenes + 1 and len(bpy.data.objects) > objects
        bpy.ops.ed.undo_push(message="GL-Universe build")
        bpy.ops.ed.undo()
        assert (len(bpy.data.objects), len(bpy.data.scenes)) == (objects, scenes)
        assert "GL-Universe geocentric" not in bpy.data.scenes
        bpy.ops.ed.redo()
        assert "GL-Universe geocentric" in bpy.data.scenes


def test_operators_support_undo(addon):
    """Every data-changing operator registers for undo."""
    bpy = addon
    for name in ("build_scene", "toggle_scene", "focus_body", "jump_to_date", "reset_material", "date_now"):
        cls = next(c for c in bpy.types.Operator.__subclasses__() if getattr(c, "bl_idname", "") == f"glu.{name}")
        assert {"REGISTER", "UNDO"} <= cls.bl_options


def test_property_limits_clamp_out_of_range_values(addon):
    bpy = addon
    bpy.ops.glu.build_scene(preset="geocentric")
    g = bpy.data.objects["Earth"].gl_universe
    g.shininess = 1e6
    assert g.shininess == 4096.0
    g.shininess = -3
    assert g.shininess == 0.0
    sg = bpy.context.window.scene.gl_universe
    sg.kc = -1.0
    assert sg.kc == 0.0
    bpy.context.scene.gl_universe_build.tolerance_px = 0.0
    assert bpy.context.scene.gl_universe_build.tolerance_px == pytest.approx(0.01)


def test_preferences_defaults_without_installation(addon):
    from gluniverse_addon.ui import preferences
    p = preferences.get()
    assert (p.default_preset, p.texture_resolution, p.viewport_on_start) == ("heliocentric", "2048", False)


def test_toggle_key_does_not_clash_with_blender_defaults(addon):
    bpy = addon
    from gluniverse_addon.ui import ids
    default = bpy.context.window_manager.keyconfigs.default
    clashes = [(km.name, kmi.idname) for km in default.keymaps for kmi in km.keymap_items
               if kmi.type == ids.TOGGLE_SCENE_KEY and not (kmi.ctrl or kmi.shift or kmi.alt or kmi.oskey)]
    assert clashes == []
    addon_kc = bpy.context.window_manager.keyconfigs.addon
    ours = [kmi for km in addon_kc.keymaps for kmi in km.keymap_items if kmi.idname == ids.TOGGLE_SCENE]
    assert len(ours) == 1 and ours[0].type == ids.TOGGLE_SCENE_KEY


def test_enable_disable_100_times_leaves_nothing_behind():
    import bpy
    from gluniverse_addon import registration
    from gluniverse_addon.draw import viewport
    from gluniverse_addon.draw import batches
    for _ in range(100):
        registration.register()
        viewport.add()
        assert batches.on_undo in bpy.app.handlers.undo_post and batches.on_undo in bpy.app.handlers.redo_post
        registration.unregister()
    assert not registration.is_registered()
    assert not viewport.is_enabled()
    assert not hasattr(bpy.types.Scene, "gl_universe_build")
    for handlers in (bpy.app.handlers.load_post, bpy.app.handlers.depsgraph_update_post, bpy.app.handlers.undo_post,
                     bpy.app.handlers.redo_post):
        assert not any(getattr(h, "__module__", "").startswith("gluniverse_addon") for h in handlers)
    kc = bpy.context.window_manager.keyconfigs.addon
    assert not [kmi for km in kc.keymaps for kmi in km.keymap_items if kmi.idname.startswith("glu.")]
    assert not any(getattr(c, "bl_idname", "") == "GL_UNIVERSE" and c.is_registered
                   for c in bpy.types.RenderEngine.__subclasses__())


@pytest.mark.gpu
def test_viewport_handler_lifecycle(addon, gpu_ready):
    bpy = addon
    import numpy as np
    from gluniverse_addon.draw import viewport
    bpy.ops.glu.build_scene(preset="heliocentric")
    scene = bpy.context.window.scene
    earth = bpy.data.objects["Earth"]
    earth.display_type = "WIRE"                             # a user choice to be restored
    viewport.enable(scene)
    first = viewport._handle
    viewport.add()
    assert viewport._handle is first and earth.display_type == "BOUNDS"
    # What the handler draws (display sRGB, viewport visibility) against the render path's drawing of
    # the same view (linear light, encoded here with the independent sRGB reference).
    import gpu
    from glsl_reference import colour
    from gluniverse_addon.draw.scene_draw import draw_scene
    w, h = 96, 54

    def offscreen_draw(draw):
        off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
        try:
            with off.bind():
                fb = gpu.state.active_framebuffer_get()
                fb.clear(color=(0, 0, 0, 0), depth=1.0)
                draw()
                buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
        finally:
            off.free()
        buf.dimensions = w * h * 4
        return np.asarray(buf, dtype=np.float32).reshape(h, w, 4)[..., :3]
    with _view3d_override(bpy):
        rv3d = bpy.context.region_data
        assert rv3d is not None
        rv3d.view_location = (0.0, 0.0, 0.0)
        rv3d.view_distance = 60.0                             # the Sun (r = 13) and inner planets in view
        rv3d.update()
        shown = offscreen_draw(viewport.draw_callback)
        rendered = offscreen_draw(lambda: draw_scene(scene, scene.view_layers[0].depsgraph, rv3d.view_matrix,
                                                     rv3d.window_matrix, encode_srgb=False))
    assert viewport.last_error() is None
    shown_8bit = np.floor(np.clip(shown, 0, 1) * 255 + 0.5).astype(int)
    diff = np.abs(shown_8bit - colour.to_8bit(rendered).astype(int))
    assert diff.max() <= 1
    assert np.mean(shown_8bit.max(axis=-1) > 40) > 0.05     # bodies, not just the dark sky
    # A file saved with the handler on gets it back on load; one without does not.
    with tempfile.TemporaryDirectory() as tmp:
        path = str(Path(tmp) / "on.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path)
        viewport.remove()
        bpy.ops.wm.open_mainfile(filepath=path)
        assert viewport.is_enabled()
        viewport.disable(bpy.context.scene)
        assert not viewport.is_enabled()
        assert bpy.data.objects["Earth"].display_type == "WIRE"
        bpy.ops.wm.read_factory_settings(use_empty=True)
        assert not viewport.is_enabled()


@pytest.mark.gpu
def test_callback_error_is_reported_once_and_turns_the_handler_off(addon, gpu_ready, monkeypatch):
    bpy = addon
    from gluniverse_addon.draw import scene_draw, viewport
    bpy.ops.glu.build_scene(preset="geocentric")
    viewport.enable(bpy.context.window.scene)

    def broken(*args, **kwargs):
        raise RuntimeError("shader compile error (simulated)")
    monkeypatch.setattr(scene_draw, "draw_scene", broken)
    with _view3d_override(bpy):
        viewport.draw_callback()                          # must not raise
    assert "simulated" in viewport.last_error()
    viewport.remove()


@pytest.mark.gpu
def test_render_animation_operator_writes_frames(addon, gpu_ready, tmp_path):
    bpy = addon
    bpy.ops.glu.build_scene(preset="geocentric")
    scene = bpy.context.window.scene
    scene.frame_start, scene.frame_end = 1, 2
    scene.render.resolution_x, scene.render.resolution_y = 64, 36
    assert bpy.ops.glu.render_animation(directory=str(tmp_path) + "/") == {"FINISHED"}
    assert sorted(p.name for p in tmp_path.glob("frame_*.png")) == ["frame_0001.png", "frame_0002.png"]
    assert scene.render.engine == "GL_UNIVERSE"


def test_build_uses_the_preferences_default_preset(addon, monkeypatch):
    bpy = addon
    from gluniverse_addon.ui import preferences
    monkeypatch.setattr(preferences, "get", lambda context=None: type(
        "P", (), {"default_preset": "geocentric", "texture_resolution": "2048", "viewport_on_start": False})())
    assert not bpy.context.scene.gl_universe_build.is_property_set("preset")
    bpy.ops.glu.build_scene()
    assert bpy.context.window.scene.gl_universe.preset == "geocentric"


@pytest.mark.gpu
def test_find_eclipse_frames_the_umbra(addon, gpu_ready):
    """glu.find_eclipse builds the scene at NASA's greatest eclipse (2024-04-08 18:18:29 TD, JD
    2460409.262835) and aims the camera so the frame's centre is in the umbra."""
    bpy = addon
    from gluniverse_addon.draw import engine
    from gluniverse_addon.scene import frame_to_jd
    assert bpy.ops.glu.find_eclipse(date="2024-03-25T00:00:00Z", kind="solar") == {"FINISHED"}
    scene = bpy.context.window.scene
    assert abs(frame_to_jd(scene, 120) - 2460409.262835) * 86400 < 30
    assert scene.frame_current == 120
    from gluniverse_addon.draw import shadow_state
    dg = scene.view_layers[0].depsgraph
    lum = engine.render_pixels(scene, dg, 160, 90)[..., :3] @ [0.2126, 0.7152, 0.0722]
    saved, shadow_state.blocks = shadow_state.blocks, (lambda *a, **k: {})
    try:
        bare = engine.render_pixels(scene, dg, 160, 90)[..., :3] @ [0.2126, 0.7152, 0.0722]
    finally:
        shadow_state.blocks = saved
    assert bare[45, 80] > 0.3 and lum[45, 80] < 0.25 * bare[45, 80]    # the sunlit centre is in the umbra
