"""GL_UNIVERSE frames against an exact ray-traced reference, and what a viewer must see."""

import numpy as np
import pytest
from support.frames import gl_frame, interior, levels, reference_frame
from support.scenes import shared_scene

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
    """One heliocentric build shared by its readers: each sets the camera and frame it draws; the
    shading model, which some change, starts at its default."""
    scene = shared_scene("heliocentric", textures=False, segments=128, rings=64)
    scene.gl_universe.shading_model = "blinn"
    return scene


@pytest.mark.shared_scene
@pytest.mark.parametrize("view, model", [pytest.param("overview", "blinn", marks=pytest.mark.quick)] + [
    (view, model) for view in ("overview", "earth close-up", "jupiter close-up") for model in ("blinn", "phong")
    if (view, model) != ("overview", "blinn")])
def test_gl_frame_matches_ray_traced_reference(helio, view, model):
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


@pytest.mark.shared_scene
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


@pytest.mark.shared_scene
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
        scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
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
    from gluniverse_addon.draw.cache import CACHE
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
        batches.on_undo(scene)                                          # an undo step re-reads meshes in place
        undone = batches.body_batch(lit_shader(), me)
        assert undone is not edited and batches.body_batch(lit_shader(), me) is undone
        edited = undone
        bpy.data.objects.remove(ob)
        bpy.data.meshes.remove(me)
        again = uv_sphere_mesh("probe", 32, 32, 2.0, 2.0)               # same name, maybe same address
        assert batches.body_batch(lit_shader(), again) not in (first, edited)
        live = {m.session_uid for m in bpy.data.meshes}
        assert all(uid in live for _, uid in CACHE.batches)          # the deleted mesh's batch is gone
    finally:
        bpy.app.handlers.depsgraph_update_post.remove(batches.on_depsgraph_update)


def test_gl_frames_carry_the_overlays_and_the_catalogue_sky(gpu_ready):
    """Through the render engine's own path: orbits and labels change thousands of pixels, and the
    sky is the catalogue's point stars (sharp peaks), not the texture's blobs."""
    from gluniverse_addon.draw import engine
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", textures=True, frame_end=5)
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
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


def test_the_geocentric_suns_unlit_core_draws_only_its_own_disc(gpu_ready):
    """The 2016 Sun's core (the unlit shader, which reads only positions) covers its own projected disc and
    nothing else: every pixel farther than two pixels from that disc and from the other bodies' (which the
    Sun lights) equals the frame drawn without the Sun.  On Blender 4.2 its batch once had a second, unfilled
    position input (attrs_info_get lists the inputs the compiler dropped), and the core came out as white
    triangles over the frame."""
    from gluniverse_addon.scene import body_objects, build_scene
    from support.frames import camera
    scene = build_scene("geocentric")
    scene.camera.data.shift_x = 1.0                  # the Sun in the frame, the Earth at its left edge
    dg = scene.view_layers[0].depsgraph
    dg.update()
    w, h = 160, 90
    view, proj = camera(scene, dg, w, h)
    yy, xx = np.mgrid[0:h, 0:w] + 0.5
    far = np.ones((h, w), dtype=bool)
    objs = body_objects(scene)
    for name in [n for n in objs if n != "Stars"]:
        g = objs[name].gl_universe
        centre = view @ np.append(np.array(objs[name].evaluated_get(dg).matrix_world.translation), 1.0)
        clip = proj @ centre
        x, y = (clip[0] / clip[3] + 1) / 2 * w, (1 - clip[1] / clip[3]) / 2 * h
        radius = g.core_radius if g.unlit_only else g.radius
        reach = np.tan(np.arcsin(min(1.0, radius / np.linalg.norm(centre[:3])))) * proj[1, 1] * h / 2 + 2.0
        far &= np.hypot(xx - x, yy - y) > reach
        if name == "Sun":
            assert 0 <= x < w and 0 <= y < h, (x, y)
            near_sun = np.hypot(xx - x, yy - y) <= reach
    sun = objs["Sun"]
    try:
        with_sun = gl_frame(scene, w, h)
        sun.hide_render = True
        without = gl_frame(scene, w, h)
    finally:
        sun.hide_render = False
        scene.camera.data.shift_x = 0.0
    assert far.sum() > 0.8 * w * h
    assert np.array_equal(with_sun[far], without[far]), np.argwhere(far & (np.abs(with_sun - without).max(-1) > 0))[:5]
    assert with_sun[near_sun].max() > without[near_sun].max() + 0.1          # the core is there
