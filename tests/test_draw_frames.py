"""GL_UNIVERSE frames against an exact ray-traced reference, and what a viewer must see."""

import numpy as np
import pytest
from support.frames import gl_frame, interior, levels, reference_frame

pytestmark = pytest.mark.gpu
W, H = 480, 270


def close_up(scene, body, offset, frame):
    from mathutils import Vector
    from gluniverse_addon.scene import body_objects
    scene.frame_set(frame)
    dg = scene.view_layers[0].depsgraph
    target = body_objects(scene)[body].evaluated_get(dg).matrix_world.translation
    scene.camera.location = target + Vector(offset)
    scene.camera.rotation_euler = (-Vector(offset)).to_track_quat("-Z", "Y").to_euler()
    dg.update()


@pytest.fixture
def helio(gpu_ready):
    from gluniverse_addon.scene import build_scene
    return build_scene("heliocentric", textures=False, segments=128, rings=64)


@pytest.mark.parametrize("model", ["blinn", "phong"])
@pytest.mark.parametrize("view", ["overview", "earth close-up", "jupiter close-up"])
def test_gl_frame_matches_ray_traced_reference(helio, model, view):
    helio.gl_universe.shading_model = model
    if view == "overview":
        helio.camera.location, helio.camera.rotation_euler = (0, -120, 90), (0.93, 0, 0)
        helio.frame_set(30)
        helio.view_layers[0].depsgraph.update()
    else:
        name = view.split()[0].capitalize()
        close_up(helio, name, (-6.0, -10.0, 3.0) if name == "Earth" else (-9.0, -15.0, 6.0), 40)
    gl = levels(gl_frame(helio, W, H))
    ref_linear, index = reference_frame(helio, W, H)
    ok = interior(index)
    diff = np.abs(gl - levels(ref_linear)).max(axis=-1)[ok]
    within = np.mean(diff <= 1)
    assert ok.sum() > 0.5 * W * H
    assert within >= 0.999, f"{100 * within:.3f} % of interior pixels within 1 level"


def test_day_side_faces_the_sun_and_sun_is_brightest(helio):
    from gluniverse_addon.scene import body_objects
    close_up(helio, "Earth", (-6.0, -10.0, 3.0), 40)
    gl = gl_frame(helio, W, H)
    normals = np.zeros((H, W, 3))
    _, index = reference_frame(helio, W, H, normals_out=normals)
    dg = helio.view_layers[0].depsgraph
    objs = body_objects(helio)
    earth = np.array(objs["Earth"].evaluated_get(dg).matrix_world.translation)
    sun = np.array(objs["Sun"].evaluated_get(dg).matrix_world.translation)
    to_sun = (sun - earth) / np.linalg.norm(sun - earth)
    lum = gl @ np.array([0.2126, 0.7152, 0.0722])
    body = index >= 0
    facing = (normals @ to_sun) > 0.3
    away = (normals @ to_sun) < -0.3
    assert lum[body & facing].mean() > 3 * lum[body & away].mean()
    # Overview: the Sun's pixels are the brightest in the frame.
    helio.camera.location, helio.camera.rotation_euler = (0, -120, 90), (0.93, 0, 0)
    helio.view_layers[0].depsgraph.update()
    gl = gl_frame(helio, W, H)
    _, index = reference_frame(helio, W, H)
    names = [n for n in body_objects(helio) if n != "Stars"]
    lum = gl @ np.array([0.2126, 0.7152, 0.0722])
    sun_index = names.index("Sun")
    ok = interior(index)
    sun_mean = lum[ok & (index == sun_index)].mean()
    others = [lum[ok & (index == i)].mean() for i in range(len(names)) if i != sun_index and np.any(ok & (index == i))]
    assert others and sun_mean > max(others)


def test_phong_and_blinn_differ_only_in_highlights(helio):
    close_up(helio, "Earth", (-6.0, -10.0, 3.0), 40)
    helio.gl_universe.shading_model = "blinn"
    blinn = gl_frame(helio, W, H)
    helio.gl_universe.shading_model = "phong"
    phong = gl_frame(helio, W, H)
    d = np.abs(blinn - phong).max(axis=-1)
    assert d.max() > 0.05                            # the highlights differ
    assert np.mean(d < 1e-6) > 0.3                   # unlit side and background do not


def test_true_scale_far_from_origin_does_not_jitter(gpu_ready):
    """Neptune at 30 AU with the Sun at the origin renders like the same view re-centred on Neptune."""
    import bpy
    from gluniverse_addon.scene import build_scene
    images = []
    for focus in ("Sun", "Neptune"):
        scene = build_scene("solar_system", scale="true", focus=focus, textures=False, frame_end=10)
        cam = scene.camera
        cam.parent = bpy.data.objects["Neptune System"]
        cam.matrix_parent_inverse.identity()
        from mathutils import Vector
        offset = Vector((-40.0, -90.0, 20.0))
        cam.location = offset
        cam.rotation_euler = (-offset).to_track_quat("-Z", "Y").to_euler()
        cam.data.clip_start, cam.data.clip_end = 1.0, 1e8
        scene.frame_set(5)
        scene.view_layers[0].depsgraph.update()
        images.append(levels(gl_frame(scene, 320, 180)))
    far, near = images
    lit = near.max(axis=-1) > 10
    assert lit.sum() > 2000                           # Neptune fills part of the frame
    assert np.abs(far - near).max() <= 1


def test_stars_are_visible_behind_the_bodies(gpu_ready):
    from gluniverse_addon.scene import build_scene
    scene = build_scene("heliocentric", textures=True)
    scene.frame_set(1)
    gl = levels(gl_frame(scene, W, H))
    _, index = reference_frame(scene, W, H)
    sky = gl[index < 0].max(axis=-1)
    assert np.count_nonzero(sky > 60) > 20          # individual stars stand out of the black
    assert np.median(sky) < 30                      # ... against a dark sky


def test_batches_follow_mesh_edits_and_rebuilds(gpu_ready):
    """A geometry edit reaches the batch through the depsgraph handler (no per-draw hashing), a
    rebuilt mesh gets its own batch, and batches of deleted meshes are dropped."""
    import bpy
    from gluniverse_addon.draw import batches
    from gluniverse_addon.draw.shaders import lit_shader
    from gluniverse_addon.scene.mesh import uv_sphere_mesh
    scene = bpy.context.scene
    if batches.on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(batches.on_depsgraph_update)
    try:
        me = uv_sphere_mesh("probe", 32, 32)
        ob = bpy.data.objects.new("probe", me)
        scene.collection.objects.link(ob)
        bpy.context.view_layer.update()
        first = batches.body_batch(lit_shader(), me)
        assert batches.body_batch(lit_shader(), me) is first            # reused while unchanged
        me.vertices[5].co.x += 0.5
        me.update()
        bpy.context.view_layer.update()                                # what any edit triggers
        edited = batches.body_batch(lit_shader(), me)
        assert edited is not first                                      # an edit rebuilds it
        bpy.data.objects.remove(ob)
        bpy.data.meshes.remove(me)
        again = uv_sphere_mesh("probe", 32, 32, 2.0, 2.0)               # same name, maybe same address
        assert batches.body_batch(lit_shader(), again) not in (first, edited)
        live = {m.session_uid for m in bpy.data.meshes}
        assert all(uid in live for _, uid in batches._batches)          # the deleted mesh's batch is gone
    finally:
        bpy.app.handlers.depsgraph_update_post.remove(batches.on_depsgraph_update)


def test_gl_frames_carry_the_overlays_and_the_catalogue_sky(gpu_ready):
    """Through the render engine's own path: orbits and labels change thousands of pixels, and the
    sky is the catalogue's point stars (sharp peaks), not the texture's blobs."""
    from gluniverse_addon.draw import engine
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", textures=True, frame_end=5)
    dg = scene.view_layers[0].depsgraph
    g = scene.gl_universe
    g.show_orbits = g.show_labels = False
    bare = engine.render_pixels(scene, dg, W, H, samples=1)
    g.show_orbits = g.show_labels = True
    full = engine.render_pixels(scene, dg, W, H, samples=1)
    changed = np.abs(full - bare)[..., :3].max(axis=-1) > 0.05
    assert changed.sum() > 2000
    lum = levels(bare[..., :3].astype(np.float64)).max(axis=-1)
    sky = lum[:, : W // 4]                                    # left of the system: sky only
    assert np.count_nonzero(sky > 100) >= 3 and np.median(sky) < 40     # the Milky Way peaks near 32 levels
