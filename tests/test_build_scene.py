"""build_scene against the core model: positions, directions, spin, classic rates, rebuild safety."""
import math

import numpy as np
import pytest
from support.scenes import shared_scene

pytestmark = pytest.mark.bpy


def evaluated(scene, ob, frame):
    """World matrix after Blender evaluates the animation at `frame` (what renders see)."""
    whole = math.floor(frame)
    scene.frame_set(whole, subframe=frame - whole)
    return ob.evaluated_get(scene.view_layers[0].depsgraph).matrix_world


def world(scene, ob, frame):
    return np.array(evaluated(scene, ob, frame).translation, dtype=np.float64)


@pytest.fixture
def bpy_mod():
    import bpy
    return bpy


@pytest.mark.quick
def test_classic_heliocentric_rates_and_distances(bpy_mod):
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.scene import body_objects
    from gluniverse_addon.core import classic
    scene = build_scene("heliocentric", textures=False, fps=24)
    objs = body_objects(scene)
    assert set(objs) == {"Sun", "Venus", "Earth", "Moon", "Mars", "Jupiter", "Neptune", "Stars"}
    c = classic.scene("heliocentric")
    for name in ("Venus", "Earth", "Mars", "Jupiter", "Neptune"):
        for frame in (1, 37, 500):
            p = world(scene, objs[name], frame)
            t = (frame - 1) / 24.0
            ang = math.radians(c[name].orbit_rate * t)
            expect = c[name].orbit_radius * np.array([math.cos(ang), math.sin(ang), 0.0])
            np.testing.assert_allclose(p, expect, atol=1e-3 * c[name].orbit_radius)
        assert max(objs[name].dimensions) == pytest.approx(2 * c[name].radius, rel=1e-3)
    # The Moon circles the Earth at 8 units, backwards (about -Y in 2016 terms).
    for frame in (1, 13, 101):
        d = world(scene, objs["Moon"], frame) - world(scene, objs["Earth"], frame)
        assert np.linalg.norm(d) == pytest.approx(8.0, rel=1e-4)


def test_classic_spin_rates(bpy_mod):
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.scene import body_objects
    scene = build_scene("geocentric", textures=False, fps=24)
    earth = body_objects(scene)["Earth"]
    for frame in (1, 7, 100, 1000):
        expect = math.radians(5.0 * (frame - 1) / 24.0) % (2 * math.pi)
        got = evaluated(scene, earth, frame).to_euler().z % (2 * math.pi)
        assert abs((got - expect + math.pi) % (2 * math.pi) - math.pi) < 1e-4


# Half a pixel at the default camera (40 degree field, 720 px), worked out here from the framing and
# not read from the scene: compressed, the camera frames 20 sqrt(49) units -> 2 * 140 / 720 * 0.5 units.
# True scale: the angle half a pixel subtends, 0.5 * 2 tan(20 deg) / 720 rad, at a body's distance from the
# camera, which sits 8 radii of the focus from it (at least |p| - 8 R away from a body |p| from the focus).
HALF_PIXEL_UNITS = 0.1945
HALF_PIXEL_RAD = 0.5 * 2 * math.tan(math.radians(20.0)) / 720


def fcurve_values(ob, frames):
    """ob's location as its F-curves evaluate at `frames` (fcurve.evaluate: Blender's own evaluation)."""
    from gluniverse_addon.scene import fcurves
    curves = [fcurves.fcurve(ob, "location", i) for i in range(3)]
    return np.array([[fc.evaluate(float(f)) for fc in curves] for f in frames], dtype=np.float64)


@pytest.mark.parametrize("scale_mode", ["compressed", "true"])
def test_solar_system_matches_the_core_within_budget(bpy_mod, scale_mode):
    from gluniverse_addon.scene import build_scene, frame_to_jd
    from gluniverse_addon.scene import body_objects
    from gluniverse_addon.core import bodies, ephemeris, scale
    scene = build_scene("solar_system", scale=scale_mode, frame_end=400, days_per_frame=2.0, textures=False)
    objs = body_objects(scene)
    assert set(objs) == set(bodies.BODY_NAMES) | {"Stars"}
    cam = 8 * bodies.get("Sun").radius_equatorial_km / 1000.0          # true scale, focus Sun
    for frame in (1, 77.5, 250, 400):
        jd = frame_to_jd(scene, frame)
        sun = world(scene, objs["Sun"], frame)
        for name in ("Mercury", "Earth", "Mars", "Jupiter", "Neptune"):
            p = world(scene, objs[name], frame) - sun
            helio = ephemeris.position(name, jd)
            if scale_mode == "compressed":
                cos = p @ helio / np.linalg.norm(p) / np.linalg.norm(helio)
                # the keys may be off by the budget (in scene units) in any direction
                assert math.acos(min(1.0, cos)) <= HALF_PIXEL_UNITS / np.linalg.norm(p) + 1e-6, (name, frame)
                assert np.linalg.norm(p - scale.heliocentric(helio, "compressed")) <= HALF_PIXEL_UNITS
            else:
                exact = helio / 1000.0
                err = np.linalg.norm(p - exact)
                assert err <= HALF_PIXEL_RAD * (np.linalg.norm(exact) - cam), (name, frame, err)
        moon = world(scene, objs["Moon"], frame) - world(scene, objs["Earth"], frame)
        geo = ephemeris.position("Moon", jd, center="earth")
        if scale_mode == "compressed":
            cos = moon @ geo / np.linalg.norm(moon) / np.linalg.norm(geo)
            assert math.acos(min(1.0, cos)) <= HALF_PIXEL_UNITS / np.linalg.norm(moon) + 1e-6
        else:
            # the Moon beside the Earth, seen from the camera at least |Earth| - cam - R_earth away
            earth = ephemeris.position("Earth", jd) / 1000.0
            far = np.linalg.norm(earth) - cam - bodies.get("Earth").radius_equatorial_km / 1000.0
            assert np.linalg.norm(moon - geo / 1000.0) <= HALF_PIXEL_RAD * far


def test_true_scale_focus_earth_keys_within_each_bodys_angular_budget(bpy_mod):
    """Every System empty's F-curves, as Blender evaluates them (fcurve.evaluate) at every frame and 300
    random subframes of a 500-frame true-scale build about the Earth, against the exact float64 offsets.

    Budgets from first principles, per sampled frame: the camera sits 8 Earth radii from the Earth, so a
    body |p| from the Earth is at least |p| - 8 R from it, and half a pixel there is HALF_PIXEL_RAD x that.
    The Moon's shadow on the Earth moves by the Moon's error plus the Sun's x |Moon| / |Sun - Moon|, and
    must stay within half a pixel at the Earth's near side (8 R - R from the camera)."""
    from gluniverse_addon.core import bodies, ephemeris
    from gluniverse_addon.scene import build_scene, frame_to_jd
    from gluniverse_addon.scene.ownership import anchor
    scene = build_scene("solar_system", scale="true", focus="Earth", frame_end=500, textures=False)
    r_earth = bodies.get("Earth").radius_equatorial_km / 1000.0
    cam = 8 * r_earth
    rng = np.random.default_rng(14)
    frames = np.concatenate([np.arange(1, 501), rng.uniform(1, 500, 300)])
    frames = np.float32(frames).astype(np.float64)                   # what Blender's F-curves are asked
    jd = np.array([frame_to_jd(scene, f) for f in frames])
    errors, exact = {}, {}
    for name in bodies.BODY_NAMES:
        if name == "Moon":
            exact[name] = ephemeris.position("Moon", jd, center="earth") / 1000.0
        else:
            exact[name] = ephemeris.relative_to(name, "Earth", jd) / 1000.0
        errors[name] = np.linalg.norm(fcurve_values(anchor(scene, name), frames) - exact[name], axis=1)
    assert errors["Earth"].max() <= HALF_PIXEL_RAD * (cam - r_earth)          # the focus, at rest
    for name in bodies.BODY_NAMES:
        if name not in ("Earth", "Moon"):
            budget = HALF_PIXEL_RAD * (np.linalg.norm(exact[name], axis=1) - cam)
            assert np.all(errors[name] <= budget), (name, (errors[name] / budget).max())
    moon_to_sun = np.linalg.norm(exact["Sun"] - exact["Moon"], axis=1)
    shadow = errors["Moon"] + errors["Sun"] * np.linalg.norm(exact["Moon"], axis=1) / moon_to_sun
    assert np.all(shadow <= HALF_PIXEL_RAD * (cam - r_earth)), (shadow / (HALF_PIXEL_RAD * (cam - r_earth))).max()


def test_spin_period_is_the_sidereal_period(bpy_mod):
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.scene import body_objects
    from gluniverse_addon.core import rotation
    scene = build_scene("solar_system", days_per_frame=0.01, frame_end=300, textures=False)
    mars = body_objects(scene)["Mars"]
    period_frames = rotation.sidereal_period_days("Mars") / 0.01
    a = np.array(evaluated(scene, mars, 1).to_3x3())
    b = np.array(evaluated(scene, mars, 1 + period_frames).to_3x3())
    np.testing.assert_allclose(a, b, atol=2e-4)
    c = np.array(evaluated(scene, mars, 1 + period_frames / 2).to_3x3())
    assert np.abs(a - c).max() > 1.0        # half a turn later it faces the other way


def test_frame_to_jd_is_float64_and_linear(bpy_mod):
    from gluniverse_addon.scene import build_scene, frame_to_jd
    from gluniverse_addon.core import timescale
    scene = build_scene("solar_system", date="2024-04-08T18:17:00Z", days_per_frame=0.5, textures=False)
    jd0 = timescale.iso_to_jd_tdb("2024-04-08T18:17:00Z")
    assert frame_to_jd(scene, 1) == jd0
    assert frame_to_jd(scene, 11) == pytest.approx(jd0 + 5.0, abs=1e-9)


@pytest.mark.quick
def test_rebuild_replaces_only_what_it_made(bpy_mod):
    bpy = bpy_mod
    from gluniverse_addon.scene import build_scene
    scene = build_scene("heliocentric", textures=False)
    coll = scene.gl_universe.collection
    mine = bpy.data.objects.new("My Probe", None)
    coll.objects.link(mine)                      # a user object inside the builder's collection
    other = bpy.data.objects.new("My Cube", bpy.data.meshes.new("My Cube"))
    scene.collection.objects.link(other)
    counts = (len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.materials), len(bpy.data.actions))
    again = build_scene("heliocentric", textures=False)
    assert again == scene
    assert (len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.materials), len(bpy.data.actions)) == counts
    assert "My Probe" in bpy.data.objects and "My Cube" in bpy.data.objects
    assert bpy.data.objects["My Cube"].name in scene.objects


@pytest.mark.parametrize("options, field", [
    (dict(days_per_frame=-1), "days_per_frame"), (dict(frame_end=0), "frame_end"),
    (dict(scale="huge"), "scale"), (dict(scale="classic"), "scale"), (dict(focus="Vulcan"), "focus"),
    (dict(segments=8), "segments"), (dict(tolerance_px=0), "tolerance_px"), (dict(date="soon"), "date"),
    (dict(textures="yes"), "textures"), (dict(colour="red"), "colour"),
    (dict(date="2999-06-01", days_per_frame=3650, frame_end=1000), "date"),
])
@pytest.mark.shared_scene
def test_bad_options_change_nothing(bpy_mod, options, field):
    bpy = bpy_mod
    from gluniverse_addon.scene import build_scene
    shared_scene("solar_system", textures=False)               # refused builds change nothing: one for all
    before = (len(bpy.data.objects), len(bpy.data.scenes), len(bpy.data.meshes))
    with pytest.raises(ValueError, match=f"^{field}"):
        build_scene("solar_system", **options)
    assert (len(bpy.data.objects), len(bpy.data.scenes), len(bpy.data.meshes)) == before


def test_classic_preset_refuses_real_scales(bpy_mod):
    from gluniverse_addon.scene import build_scene
    with pytest.raises(ValueError, match="^scale"):
        build_scene("geocentric", scale="true")
    with pytest.raises(ValueError, match="^preset"):
        build_scene("galaxy")


def test_uv_sphere_mesh(bpy_mod):
    from gluniverse_addon.scene import mesh
    me = mesh.uv_sphere_mesh("probe", 64, 32, 2.0, 1.5)
    co, nor, uv = mesh.mesh_arrays(me)
    assert len(me.uv_layers) == 1 and all(p.use_smooth for p in me.polygons)
    # exact ellipsoid normals: n is parallel to (x/a^2, y/a^2, z/c^2)
    g = co / np.array([4.0, 4.0, 2.25])
    g /= np.linalg.norm(g, axis=1, keepdims=True)
    np.testing.assert_allclose(np.sum(g * nor, axis=1), 1.0, atol=1e-5)
    assert uv.min() >= 0 and uv.max() <= 1


@pytest.mark.shared_scene
@pytest.mark.parametrize("body", ["Earth", "Mars", "Jupiter", "Uranus", "Moon"])
def test_orientation_at_the_date_matches_iau(bpy_mod, body):
    """The mesh's x axis (texture longitude 0) and pole follow the IAU orientation (the Earth: from UT1
    with IAU 2006/2000A precession-nutation, core.earth, which the IAU's TDB formula misses by Delta-T)."""
    from gluniverse_addon.scene import frame_to_jd
    from gluniverse_addon.scene import body_objects
    from gluniverse_addon.core import earth, rotation
    scene = shared_scene("solar_system", days_per_frame=0.05, frame_end=100, textures=False)
    ob = body_objects(scene)[body]
    for frame in (1, 37, 100):
        m = np.array(evaluated(scene, ob, frame).to_3x3())
        m /= np.linalg.norm(m, axis=0, keepdims=True)              # remove the scale
        jd = frame_to_jd(scene, frame)
        want = earth.orientation(jd) if body == "Earth" else rotation.orientation(body, jd)
        # spin keys are linear in W from the start date: the Moon's periodic terms drift slowly
        tol = 2e-3 if body == "Moon" else 2e-4
        np.testing.assert_allclose(m, want, atol=tol)


def test_earth_texture_faces_the_sun_at_the_right_longitude(bpy_mod):
    """At 2024-04-08 18:17 UTC the Sun stands over longitude -93.8 (GHA = 15 (UT - 12) + EoT,
    EoT = -1.7 min that day), so the texture column under the Sun is u = (360 - 93.8) / 360."""
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.scene import body_objects
    scene = build_scene("solar_system", date="2024-04-08T18:17:00Z", textures=False)
    objs = body_objects(scene)
    m = np.array(evaluated(scene, objs["Earth"], 1))
    to_sun = np.array(evaluated(scene, objs["Sun"], 1).translation) - m[:3, 3]
    axes = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0)
    local = axes.T @ to_sun                          # the Sun in the Earth's body frame (u = 0 on +x)
    lon = math.degrees(math.atan2(local[1], local[0]))
    assert abs(lon - (-93.8)) < 0.5, lon


def test_texture_longitude_zero_is_the_body_x_axis(bpy_mod):
    """u = 0 on +x (the prime meridian), u = 0.25 on +y (90 E), v = 1 at the north pole (+z)."""
    from gluniverse_addon.scene import mesh
    co, _, uv = mesh.mesh_arrays(mesh.uv_sphere_mesh("probe", 64, 32))
    lon = np.degrees(np.arctan2(co[:, 1], co[:, 0])) % 360
    lat = np.degrees(np.arcsin(np.clip(co[:, 2], -1, 1)))
    body = np.abs(lat) < 80
    u_expect = lon[body] / 360
    du = np.abs((uv[body, 0] - u_expect + 0.5) % 1.0 - 0.5)
    assert du.max() < 1e-5
    np.testing.assert_allclose(uv[body, 1], (lat[body] + 90) / 180, atol=1e-5)
