"""The typed scene state: one epoch that timeline edits cannot move, names in any case, no string keys."""
import math

import numpy as np
import pytest

pytestmark = pytest.mark.bpy
DATE = "2024-04-08T18:17:00Z"


def world(scene, ob, frame):
    whole = math.floor(frame)
    scene.frame_set(whole, subframe=frame - whole)
    return np.array(ob.evaluated_get(scene.view_layers[0].depsgraph).matrix_world.translation, dtype=np.float64)


@pytest.mark.parametrize("edit", [dict(frame_start=50), dict(frame_end=400), dict(fps=60)])
def test_timeline_edits_change_nothing_a_frame_shows(edit):
    from gluniverse_addon.core import ephemeris, scale, timescale
    from gluniverse_addon.scene import body_objects, build_scene, frame_to_jd
    scene = build_scene("solar_system", date=DATE, frame_start=1, frame_end=200, textures=False)
    mars, sun = body_objects(scene)["Mars"], body_objects(scene)["Sun"]
    jd_before = frame_to_jd(scene, 100)
    pos_before = world(scene, mars, 100) - world(scene, sun, 100)
    if "fps" in edit:
        scene.render.fps = edit["fps"]
    else:
        for key, value in edit.items():
            setattr(scene, key, value)
    assert frame_to_jd(scene, 100) == jd_before
    assert frame_to_jd(scene, 1) == timescale.iso_to_jd_tdb(DATE)        # the date is at frame 1
    pos_after = world(scene, mars, 100) - world(scene, sun, 100)
    assert np.array_equal(pos_before, pos_after)
    expect = scale.heliocentric(ephemeris.position("Mars", jd_before), "compressed")
    assert np.linalg.norm(pos_after - expect) < 0.1945                     # half a pixel (test_build_scene)


@pytest.mark.quick
def test_epoch_frame_and_round_trip():
    from gluniverse_addon.core import timescale
    from gluniverse_addon.scene import build_scene, frame_to_jd, jd_to_frame
    scene = build_scene("solar_system", date=DATE, epoch_frame=10, frame_start=1, frame_end=40,
                        days_per_frame=0.25, textures=False)
    jd0 = timescale.iso_to_jd_tdb(DATE)
    assert frame_to_jd(scene, 10) == jd0
    assert frame_to_jd(scene, 14) == pytest.approx(jd0 + 1.0, abs=1e-9)
    for f in (1, 7.25, 10, 33, -5.5, 1e5):
        assert jd_to_frame(scene, frame_to_jd(scene, f)) == pytest.approx(f, abs=1e-6)
    # The epoch survives in float64: a 0.1 s step at JD 2.46e6 is kept (float32 would round 0.25 day).
    later = build_scene("solar_system", date="2024-04-08T18:17:00.1Z", epoch_frame=10, textures=False)
    assert (frame_to_jd(later, 10) - jd0) * 86400 == pytest.approx(0.1, abs=1e-3)


def test_state_lives_in_typed_properties():
    import bpy
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.scene.ownership import owned_objects
    scene = build_scene("solar_system", textures=True)
    string_keys = [(ob.name, k) for ob in owned_objects(scene) for k in ob.keys() if k != "gl_universe"]
    assert string_keys == []
    assert [k for k in scene.keys() if k != "gl_universe"] == []
    g = scene.gl_universe
    assert (g.preset, g.scale, g.focus, g.epoch_frame, g.version) == ("solar_system", "compressed", "Sun", 1, 2)
    earth = bpy.data.objects["Earth"].gl_universe
    assert earth.role == "BODY" and earth.image is not None and earth.radius == pytest.approx(1.0)
    assert tuple(earth.true_radii_km) == pytest.approx((6378.1366, 6378.1366, 6356.7519))


def test_body_names_in_any_case():
    from gluniverse_addon.core import bodies, ephemeris
    from gluniverse_addon.scene import build_scene
    assert bodies.canonical("mArS") == "Mars"
    with pytest.raises(ValueError, match="^focus: unknown body 'Vulcan'"):
        bodies.canonical("Vulcan", field="focus")
    np.testing.assert_array_equal(ephemeris.position("mars", 2451545.0, center="Sun"),
                                  ephemeris.position("Mars", 2451545.0))
    scene = build_scene("solar_system", scale="true", focus="neptune", textures=False, frame_end=5)
    assert scene.gl_universe.focus == "Neptune"


@pytest.mark.parametrize("options", [{}, {"scale": "true", "focus": "Earth"}])
def test_a_frame_shows_the_same_bits_whatever_range_was_built(options):
    """Keys on a grid anchored at the epoch frame with a spacing from one period, never from the range:
    frame 3 of a 3-4 build equals frame 3 of a 1-400 build exactly (chunks of a render join up)."""
    from gluniverse_addon.scene import body_objects, build_scene
    seen = []
    for start, end in ((1, 400), (3, 4), (2, 60)):
        scene = build_scene("solar_system", date=DATE, epoch_frame=1, frame_start=start, frame_end=end,
                            textures=False, **options)
        seen.append({n: world(scene, ob, 3) for n, ob in body_objects(scene).items()})
    for other in seen[1:]:
        for name, p in seen[0].items():
            assert np.array_equal(p, other[name]), name


@pytest.mark.parametrize("options", [{}, {"scale": "true", "focus": "Earth"}])
@pytest.mark.parametrize("date", [DATE, "1780-01-01T00:00:00Z"])
def test_keys_through_the_ephemeris_fade_have_the_spacing_of_a_short_build(date, options):
    """A long build crossing the compact ephemeris' fade from JPL Table 1 into Tables 2a/2b (2050-2060 from
    2024, 1790-1800 from 1780; 2 days per frame, 20,000 frames) keys every body on the grid of a 250-frame
    build, or on the next rung of the ladder (h / 3 one 1/16 finer), within the budget: the fade is smooth
    enough that the check on the requested range never asks for much finer keys (a step between the tables
    did: Saturn and Uranus from 1780, many rungs down).  One rung: a period about the epoch shows up to
    ~1.3x less error than 110 years do at the per-view budgets (the Moon's z, the Sun about the Earth with
    the Earth's monthly wobble about the barycentre), beyond the planner's 10 % margin."""
    from gluniverse_addon.core import bodies, keyframes, paths
    from gluniverse_addon.core.options import validate
    short, long = (validate("solar_system", dict(date=date, days_per_frame=2.0, frame_end=end, textures=False,
                                                 **options)) for end in (250, 20_000))
    budgets = paths.budgets(short)
    assert paths.budgets(long) == budgets                     # the budgets do not depend on the range either
    for name in bodies.BODY_NAMES:
        if paths.moving(short, name):
            a, b = paths.plan(short, name), paths.plan(long, name)
            for (_, pa), (_, pb) in zip(a.parts, b.parts):
                rungs = keyframes._index_at_most(pa.step / 3) - keyframes._index_at_most(pb.step / 3)
                assert rungs in (0, 1), (name, pa.step, pb.step)
            assert b.max_error <= budgets[name], name
