"""Nothing lost, nothing leaked: hostile options, failed builds, user copies and children, rebuild cycles."""
import time

import pytest
from support.scenes import shared_scene

pytestmark = pytest.mark.bpy


def counts():
    import bpy
    return {k: len(getattr(bpy.data, k)) for k in ("objects", "meshes", "materials", "actions", "lights",
                                                   "cameras", "collections", "scenes", "images")}


@pytest.mark.parametrize("options, field", [
    (dict(tolerance_px=1e-12), "tolerance_px"), (dict(tolerance_px=1e-5), "tolerance_px"),
    (dict(days_per_frame=1e-300), "days_per_frame"), (dict(frame_end=99_999_999_999), "frame_end"),
    (dict(segments=1024, rings=512), "segments"), (dict(epoch_frame=10**9), "epoch_frame"),
])
@pytest.mark.shared_scene
def test_hostile_options_are_refused_fast_and_change_nothing(options, field):
    from gluniverse_addon.scene import body_objects, build_scene
    scene = shared_scene("solar_system", textures=False)     # refused builds change nothing: one for all
    before, bodies_before = counts(), body_objects(scene)
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match=f"^{field}"):
        build_scene("solar_system", **options)
    assert time.perf_counter() - t0 < 5.0          # refused by arithmetic, not by running out of memory
    assert counts() == before and body_objects(scene) == bodies_before


@pytest.mark.quick
def test_a_failed_build_leaves_the_previous_scene(monkeypatch):
    from gluniverse_addon.scene import body_objects, build_scene, lights
    scene = build_scene("heliocentric", textures=False)
    before, bodies_before = counts(), body_objects(scene)

    def broken(*args, **kwargs):
        raise RuntimeError("simulated failure half-way through a build")
    monkeypatch.setattr(lights, "add_sun_lights", broken)
    with pytest.raises(RuntimeError, match="simulated"):
        build_scene("heliocentric", textures=False)
    assert counts() == before and body_objects(scene) == bodies_before
    assert scene.camera is not None and scene.camera.name in scene.objects


def test_a_failed_first_build_leaves_no_scene(monkeypatch):
    from gluniverse_addon.scene import build_scene, lights
    before = counts()
    monkeypatch.setattr(lights, "add_sun_lights", lambda *a, **k: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        build_scene("geocentric", textures=False)
    assert counts() == before


def test_user_copies_and_children_survive_a_rebuild():
    import bpy
    from gluniverse_addon.scene import body_objects, build_scene
    scene = build_scene("solar_system", textures=False)
    earth = body_objects(scene)["Earth"]
    copy = earth.copy()                               # what Shift+D does: obj.gl_universe comes along
    copy.name = "My Earth"
    scene.collection.objects.link(copy)
    probe = bpy.data.objects.new("Probe", None)
    scene.collection.objects.link(probe)
    probe.parent = earth
    probe.location = (2.0, 0.0, 0.0)
    build_scene("solar_system", textures=False)
    new_earth = body_objects(scene)["Earth"]
    assert "My Earth" in bpy.data.objects and bpy.data.objects["My Earth"] != new_earth
    assert body_objects(scene)["Earth"].name == "Earth"            # no "Earth.001" after a rebuild
    assert probe.parent == new_earth and tuple(probe.location) == (2.0, 0.0, 0.0)


def test_a_renamed_collection_is_still_found():
    import bpy
    from gluniverse_addon.scene import body_objects, build_scene
    scene = build_scene("heliocentric", textures=False)
    scene.gl_universe.collection.name = "My planets"
    n_objects = len(bpy.data.objects)
    build_scene("heliocentric", textures=False)
    assert len(bpy.data.objects) == n_objects
    assert scene.gl_universe.collection.name == "My planets"
    assert all(ob.name in bpy.data.collections["My planets"].objects for ob in body_objects(scene).values())


def test_rebuilds_leak_no_data_blocks():
    """Data-block counts are exact, so a block a build leaves behind shows after one rebuild: two rounds
    of both presets (each rebuilt over the other and over itself) see a leak of every build or of every
    second one; more rounds would only repeat them."""
    from gluniverse_addon.scene import build_scene
    build_scene("solar_system", textures=True)
    build_scene("heliocentric", textures=True)
    first = counts()
    for i in range(4):
        build_scene("solar_system" if i % 2 else "heliocentric", textures=True)
        assert counts() == first, f"rebuild {i + 1}"


def _rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 2**20


@pytest.mark.gpu
def test_rebuild_and_render_cycles_stay_flat(gpu_ready):
    """Counts and the batch cache are exact after one cycle; the resident size is not, so enough cycles
    that a leak of one 2048 x 1024 map (8 MB) a cycle passes the 20 MB margin twice over (6 cycles);
    smaller leaks per cycle are the exact checks' business."""
    from gluniverse_addon.draw import batches, engine
    from gluniverse_addon.scene import build_scene
    sizes = []

    def cycle():
        scene = build_scene("heliocentric", textures=True)
        engine.render_pixels(scene, scene.view_layers[0].depsgraph, 96, 54)
        sizes.append(batches.cache_size())
    for _ in range(3):
        cycle()
    before, rss = counts(), _rss_mb()
    for _ in range(6):
        cycle()
    assert counts() == before
    assert max(sizes[3:]) == sizes[2]                  # one batch per live mesh and shader, no growth
    assert _rss_mb() - rss < 20.0
