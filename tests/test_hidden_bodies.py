"""A hidden body is left out of every GL_UNIVERSE drawing, as Cycles and EEVEE leave out a hidden object:
it is not drawn and casts no shadow (a hidden Moon leaves the eclipsed Earth unshadowed), in GL frames,
the viewport's path and the engine, whichever way it is hidden (hide_render, hide_viewport, the eye in the
view layer, a collection hidden for render or excluded)."""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu
W, H = 96, 54
ECLIPSE_2024 = "2024-04-08T18:17:20Z"


def _solar(**options):
    from gluniverse_addon.scene import build_scene
    return build_scene("solar_system", date=ECLIPSE_2024, textures=False, frame_end=3, **options)


def _draw(scene, for_render):
    """draw_scene() through the scene camera (the render's or the viewport's visibility), linear RGBA."""
    import gpu
    from gluniverse_addon.draw import frame_state
    from gluniverse_addon.draw.scene_draw import draw_scene
    dg = scene.view_layers[0].depsgraph
    dg.update()
    proj = np.array(scene.camera.evaluated_get(dg).calc_matrix_camera(dg, x=W, y=H), dtype=np.float64)
    view = np.linalg.inv(frame_state.camera_world(scene, dg, scene.frame_current))
    off = gpu.types.GPUOffScreen(W, H, format="RGBA32F")
    try:
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            draw_scene(scene, dg, view, proj, for_render=for_render)
            buf = fb.read_color(0, 0, W, H, 4, 0, "FLOAT")
    finally:
        off.free()
    buf.dimensions = W * H * 4
    return np.array(buf, dtype=np.float32).reshape(H, W, 4)


def _own_collection(scene, ob):
    import bpy
    coll = bpy.data.collections.new("hidden " + ob.name)
    scene.collection.children.link(coll)
    for c in list(ob.users_collection):
        c.objects.unlink(ob)
    coll.objects.link(ob)
    return coll


def _hide(scene, ob, how):
    """Hide `ob` one way; returns the drawings that hide it (True: a render, False: the viewport)."""
    if how == "hide_render":
        ob.hide_render = True
        return {True}
    if how == "hide_viewport":
        ob.hide_viewport = True
        return {False}
    if how == "eye":
        ob.hide_set(True, view_layer=scene.view_layers[0])
        return {False}
    coll = _own_collection(scene, ob)
    if how == "collection_hide_render":
        coll.hide_render = True
        return {True}
    assert how == "collection_excluded"
    scene.view_layers[0].layer_collection.children[coll.name].exclude = True
    return {True, False}


@pytest.mark.parametrize("body", ["Earth", "Sun", "Moon", "Saturn"])
@pytest.mark.parametrize("how", ["hide_render", "hide_viewport", "eye", "collection_hide_render",
                                 "collection_excluded"])
def test_a_hidden_body_is_skipped_in_gl_frames_and_the_viewport(gpu_ready, body, how):
    from gluniverse_addon.draw import engine
    from gluniverse_addon.scene import aims, body_objects
    scene = _solar(scale="true", focus="Earth")
    aims.focus(scene, body)
    shown = {r: _draw(scene, r) for r in (True, False)}
    hiding = _hide(scene, body_objects(scene)[body], how)
    for for_render in (True, False):
        frame = _draw(scene, for_render)
        assert np.isfinite(frame).all()
        change = np.abs(frame - shown[for_render])[..., :3].max()
        if for_render in hiding:
            assert change > 1e-3, for_render                          # the focused body is gone
        else:
            assert change < 1e-6, for_render                          # drawn where only the other drawing hides it
    if True in hiding:                                                # the engine's routine
        assert np.isfinite(engine.render_pixels(scene, scene.view_layers[0].depsgraph, W, H)).all()


def test_a_hidden_moon_casts_no_shadow_and_a_hidden_earth_none_on_the_moon(gpu_ready):
    from gluniverse_addon.draw import shadow_state
    from gluniverse_addon.scene import body_objects
    scene = _solar()
    every = set(body_objects(scene))
    assert set(shadow_state.blocks(scene, 1, lambda body: np.eye(3), every)) == {"Earth"}   # the Moon's umbra
    assert shadow_state.blocks(scene, 1, lambda body: np.eye(3), every - {"Moon"}) == {}
    assert shadow_state.blocks(scene, 1, lambda body: np.eye(3), every - {"Earth"}) == {}
    from gluniverse_addon.scene import build_scene
    lunar = build_scene("solar_system", date="2025-03-14T06:58:43Z", textures=False, frame_end=3)
    every = set(body_objects(lunar))
    assert "Moon" in shadow_state.blocks(lunar, 1, lambda body: np.eye(3), every)
    assert "Moon" not in shadow_state.blocks(lunar, 1, lambda body: np.eye(3), every - {"Earth"})


def test_the_engine_renders_the_eclipse_with_the_moon_hidden_unshadowed(gpu_ready):
    """The engine (bpy.ops.render.render) with the Moon hidden: the Earth's day side as drawn with no shadows."""
    import bpy
    from gluniverse_addon import registration
    from gluniverse_addon.draw import shadow_state
    from gluniverse_addon.scene import aims, body_objects
    from support.engine_frames import blender_frame
    registration.register()
    try:
        scene = _solar(scale="true", focus="Earth")
        scene.gl_universe.photometry = "report"
        bpy.context.window.scene = scene
        aims.focus(scene, "Earth")
        shadowed = blender_frame(scene, "GL_UNIVERSE", W, H, samples=1)
        body_objects(scene)["Moon"].hide_render = True
        hidden = blender_frame(scene, "GL_UNIVERSE", W, H, samples=1)
        saved = shadow_state.blocks
        shadow_state.blocks = lambda *a, **k: {}
        try:
            unshadowed = blender_frame(scene, "GL_UNIVERSE", W, H, samples=1)
        finally:
            shadow_state.blocks = saved
        assert np.abs(hidden - unshadowed).max() <= 1.5 / 255
        assert (hidden - shadowed).max() > 0.02                    # the penumbra is gone
    finally:
        registration.unregister()
