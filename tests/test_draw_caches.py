"""The draw routine's caches never show a stale frame.  Between two draws of the same frame, each edit
below reaches the next draw: the frame changes, and it equals the frame drawn after emptying every cache
(draw.cache.CACHE.clear(): batches, uniform buffers, textures, shaders, light and term blocks, overlay geometry
and marker blocks, label widths, orbit paths, the sky's views, per-frame ephemeris and shadows)."""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu
W, H = 160, 90


def empty_caches():
    from gluniverse_addon.draw.cache import CACHE
    CACHE.clear()


def draw(scene, *, for_render=True):
    """Linear RGBA of draw_scene() through the scene camera into an offscreen."""
    import gpu
    from gluniverse_addon.draw import frame_state
    from gluniverse_addon.draw.scene_draw import draw_scene
    dg = scene.view_layers[0].depsgraph
    cam = scene.camera.evaluated_get(dg)
    proj = np.array(cam.calc_matrix_camera(dg, x=W, y=H), dtype=np.float64)
    frame = scene.frame_current
    view = np.linalg.inv(frame_state.camera_world(scene, dg, frame))
    off = gpu.types.GPUOffScreen(W, H, format="RGBA32F")
    try:
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            draw_scene(scene, dg, view, proj, frame=frame, for_render=for_render)
            buf = fb.read_color(0, 0, W, H, 4, 0, "FLOAT")
    finally:
        off.free()
    buf.dimensions = W * H * 4
    return np.array(buf, dtype=np.float32).reshape(H, W, 4)


def reaches_the_next_frame(scene, edit, *, min_pixels=4, **kw):
    """Draw twice (the caches warm), edit, draw again: the frame changed and equals a cold draw."""
    before = draw(scene, **kw)
    assert np.array_equal(draw(scene, **kw), before)               # a redraw of the same frame is the same
    edit()
    scene.view_layers[0].depsgraph.update()
    warm = draw(scene, **kw)
    empty_caches()
    cold = draw(scene, **kw)
    assert np.array_equal(warm, cold)
    changed = np.abs(warm - before)[..., :3].max(axis=-1) > 1e-4
    assert changed.sum() >= min_pixels, changed.sum()
    return before, warm


@pytest.fixture()
def geo(gpu_ready):
    from gluniverse_addon.scene import build_scene
    return build_scene("geocentric")            # the Earth fills a good part of the frame


@pytest.fixture()
def system(gpu_ready):
    from gluniverse_addon.scene import build_scene
    return build_scene("solar_system", textures=False, frame_end=40)


def test_a_material_edit(geo):
    from gluniverse_addon.scene import body_objects
    earth = body_objects(geo)["Earth"].gl_universe
    reaches_the_next_frame(geo, lambda: setattr(earth, "diffuse", (1.0, 0.2, 0.1)), min_pixels=100)
    reaches_the_next_frame(geo, lambda: setattr(earth, "emissive", (0.2, 0.2, 0.2)), min_pixels=100)
    reaches_the_next_frame(geo, lambda: setattr(earth, "specular", (0.2, 0.5, 1.0)), min_pixels=20)
    reaches_the_next_frame(geo, lambda: setattr(earth, "shininess", 4.0), min_pixels=20)


def test_a_light_edit(geo):
    reaches_the_next_frame(geo, lambda: setattr(geo.gl_universe, "light_color", (0.3, 0.6, 1.0)), min_pixels=100)
    reaches_the_next_frame(geo, lambda: setattr(geo.gl_universe, "kl", 0.5), min_pixels=100)


def test_a_mesh_edit(geo):
    import bpy
    from gluniverse_addon.draw import batches
    from gluniverse_addon.scene import body_objects
    me = body_objects(geo)["Earth"].data
    if batches.on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(batches.on_depsgraph_update)

    def squash():
        co = np.empty(3 * len(me.vertices))
        me.vertices.foreach_get("co", co)
        me.vertices.foreach_set("co", co * np.tile([1.0, 1.0, 0.5], len(me.vertices)))
        me.update()
    try:
        reaches_the_next_frame(geo, squash, min_pixels=100)
    finally:
        bpy.app.handlers.depsgraph_update_post.remove(batches.on_depsgraph_update)


def test_the_overlay_toggles_and_back(system):
    g = system.gl_universe
    before, _ = reaches_the_next_frame(system, lambda: setattr(g, "show_labels", True), min_pixels=20)
    reaches_the_next_frame(system, lambda: setattr(g, "show_orbits", True), min_pixels=50)
    g.show_labels = g.show_orbits = False
    assert np.array_equal(draw(system), before)
    reaches_the_next_frame(system, lambda: setattr(g, "show_markers", False))


def test_hiding_a_body(system):
    from gluniverse_addon.scene import body_objects
    jupiter = body_objects(system)["Jupiter"]
    system.gl_universe.show_labels = True
    reaches_the_next_frame(system, lambda: setattr(jupiter, "hide_render", True))
    reaches_the_next_frame(system, lambda: setattr(jupiter, "hide_viewport", True), for_render=False)


def test_deleting_a_body(system):
    """A body removed from the file between two draws is not drawn and raises nothing (draw_scene reads its
    bodies without checking each first, and asks again when one is gone)."""
    import bpy
    from gluniverse_addon.scene import body_objects
    jupiter = body_objects(system)["Jupiter"]
    reaches_the_next_frame(system, lambda: bpy.data.objects.remove(jupiter))
    assert "Jupiter" not in body_objects(system)


def test_fewer_bindings_draw_the_same_frames(system, geo, monkeypatch):
    """draw_all leaves out the bindings the draw before it made; each frame equals the one drawn with every
    shader, block and sampler bound for every body."""
    from gluniverse_addon.draw import batches

    def every_binding(plans):
        for plan in plans:
            batches.draw_with(*plan)
    for scene in (system, geo):
        fewer = draw(scene)
        with monkeypatch.context() as m:
            m.setattr(batches, "draw_all", every_binding)
            every = draw(scene)
        assert np.array_equal(fewer, every)
        assert (fewer[..., :3].max(axis=-1) > 0.05).sum() > 100          # bodies are there


def test_moving_the_camera_and_the_frame(system):
    g = system.gl_universe
    g.show_orbits = g.show_labels = True
    cam = system.camera
    reaches_the_next_frame(system, lambda: setattr(cam, "location", cam.location * 0.8), min_pixels=50)
    reaches_the_next_frame(system, lambda: system.frame_set(30), min_pixels=20)


def test_the_glare_and_the_atmosphere_settings(system):
    g = system.gl_universe
    reaches_the_next_frame(system, lambda: setattr(g, "sun_glare", 0.5))
    from gluniverse_addon.scene import body_objects
    # The viewport draws the atmosphere with fewer samples than a render: its block is not reused.
    earth = body_objects(system)["Earth"]
    cam = system.camera
    cam.parent = None
    cam.location = earth.matrix_world.translation + earth.matrix_world.to_3x3() @ type(cam.location)((0, -3 * earth.gl_universe.radius, 0))
    cam.rotation_euler = (1.5708, 0.0, 0.0)
    system.view_layers[0].depsgraph.update()
    render = draw(system)
    viewport = draw(system, for_render=False)
    empty_caches()
    assert np.array_equal(draw(system, for_render=False), viewport)
    assert np.array_equal(draw(system), render)


def test_a_rebuild_with_a_new_date(system):
    from gluniverse_addon.scene import build_scene
    g = system.gl_universe
    g.show_labels = True
    old_id = g.build_id

    def rebuild():
        build_scene("solar_system", textures=False, frame_end=40, date="2031-06-01T00:00:00Z")
        system.gl_universe.show_labels = True
    reaches_the_next_frame(system, rebuild, min_pixels=20)
    assert system.gl_universe.build_id != old_id


def count_culled(monkeypatch):
    """Wrap scene_draw.outside to count the bodies it skips; returns the list of its answers."""
    from gluniverse_addon.draw import scene_draw
    real, answers = scene_draw.outside, []

    def counting(*args):
        answers.append(real(*args))
        return answers[-1]
    monkeypatch.setattr(scene_draw, "outside", counting)
    return answers


def without_culling(monkeypatch, scene):
    from gluniverse_addon.draw import scene_draw
    with monkeypatch.context() as m:
        m.setattr(scene_draw, "outside", lambda *args: False)
        return draw(scene)


def test_bodies_outside_the_view_are_skipped_and_nothing_else(geo, monkeypatch):
    """The Earth slides off the frame's left edge as the lens shifts: at every shift (the Earth whole,
    half, a sliver, gone) the frame with culling equals the frame drawn with every body, and once the
    Earth is out of the frame one more body is skipped."""
    skipped = {}
    for shift in (0.0, 0.5, 1.0, 1.08, 1.11, 1.12, 1.125, 1.13, 1.135, 1.14, 1.2, 3.0):   # the limb leaves near 1.13
        geo.camera.data.shift_x = shift
        geo.view_layers[0].depsgraph.update()
        answers = count_culled(monkeypatch)
        culled = draw(geo)
        assert np.array_equal(culled, without_culling(monkeypatch, geo)), shift
        skipped[shift] = sum(answers)
        monkeypatch.undo()
    assert skipped[3.0] == skipped[0.0] + 1, skipped


def test_a_true_scale_frame_skips_what_it_cannot_see(gpu_ready, monkeypatch):
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", textures=False, scale="true", frame_end=5)
    answers = count_culled(monkeypatch)
    culled = draw(scene)
    assert sum(answers) >= 5                       # most planets are far outside a view of the Sun
    assert np.array_equal(culled, without_culling(monkeypatch, scene))


# What draw/ may keep at module level besides constants: the one draw cache, and the shader files' text
# (read once per process, no GPU object).
MODULE_STATE = {"cache.CACHE", "shader_source.source"}


def module_state():
    """{module.name} of the module-level mutable containers in gluniverse_addon/draw: dicts, lists, sets, byte
    arrays, writable arrays, functools caches and instances of the package's classes (a cache object), each
    counted once, in the module that defines it (its class's or function's module, else the first by name)."""
    import functools
    import importlib
    import pkgutil
    import types
    import gluniverse_addon.draw as draw
    places = {}                               # id -> (value, [(module name, attribute)])
    for info in pkgutil.iter_modules(draw.__path__):
        module = importlib.import_module(f"gluniverse_addon.draw.{info.name}")
        for name, value in vars(module).items():
            if name.startswith("__"):
                continue
            own_instance = not isinstance(value, (types.ModuleType, type, types.FunctionType, types.BuiltinFunctionType)) \
                and hasattr(value, "__dict__") and type(value).__module__.startswith("gluniverse_addon")
            if isinstance(value, (dict, list, set, bytearray, functools._lru_cache_wrapper)) or own_instance or \
                    (isinstance(value, np.ndarray) and value.flags.writeable):
                places.setdefault(id(value), (value, []))[1].append((module.__name__, name))
    found = set()
    for value, where in places.values():
        home = getattr(value, "__module__", None) if isinstance(value, functools._lru_cache_wrapper) \
            else type(value).__module__
        mine = [w for w in where if w[0] == home] or sorted(where)
        found.add(f"{mine[0][0].rsplit('.', 1)[1]}.{mine[0][1]}")
    return found


def test_the_draw_modules_keep_no_state_but_the_draw_cache():
    """Every GPU object and memo of draw/ is in CACHE, which clear() empties in one call: a new module-level
    table would escape it (and unregister, file loads, undo and Blender's exit would not drop it)."""
    found = module_state()
    assert found == MODULE_STATE, sorted(found ^ MODULE_STATE)
    assert len(found) <= 4


def test_clear_empties_every_table(system):
    """After drawing a solar_system frame with the sky, the terms and every overlay, most tables of CACHE hold
    something, and clear() leaves every one empty."""
    from gluniverse_addon.draw.cache import CACHE
    g = system.gl_universe
    g.show_orbits = g.show_labels = True
    draw(system)
    tables = {k: v for k, v in vars(CACHE).items() if isinstance(v, (dict, list, set))}
    assert sum(bool(v) for v in tables.values()) >= 20, sorted(k for k, v in tables.items() if not v)
    assert CACHE.ubos is not None and CACHE.orbit_paths._grids
    CACHE.clear()
    assert not [k for k, v in vars(CACHE).items() if isinstance(v, (dict, list, set)) and v]
    assert CACHE.ubos is None and CACHE.last_bound is None and not CACHE.orbit_paths._grids
