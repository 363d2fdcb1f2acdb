"""Solar limb darkening: the published table, the normalisation, the glare (core and reference)."""
import numpy as np
import pytest

from glsl_reference import limb as ref
from gluniverse_addon.core import limb


def test_rows_are_normalised_at_disc_centre():
    """Neckel & Labs' polynomials give I(1)/I(1) = 1: the coefficients of a row sum to 1."""
    assert np.allclose(limb.COEFFICIENTS.sum(axis=1), 1.0, atol=2e-5)


def test_disc_mean_matches_the_published_column():
    """2 int I(mu) mu dmu against the table's own disc-mean/centre column (0.8360, 0.8002, 0.7596)."""
    mu = np.linspace(0, 1, 200_001)
    numeric = 2 * np.trapz(limb.ratio(mu) * mu[:, None], mu, axis=0)
    assert np.allclose(numeric, limb.PUBLISHED_DISC_MEAN, atol=5e-4)
    assert np.allclose(limb.disc_mean(), numeric, atol=1e-9)


def test_limb_is_redder_than_the_centre():
    """Published limb intensities a0: about 0.35 (R), 0.26 (G), 0.15 (B)."""
    edge = limb.ratio(0.0)[0]
    assert np.allclose(edge, [0.34685, 0.26073, 0.15248])
    assert edge[0] > edge[1] > edge[2]


def test_factor_keeps_the_disc_total():
    """Area mean over the projected disc (mu = sqrt(1 - rho^2)) of the shader's factor is 1."""
    rho = np.linspace(0, 1, 400_001)
    mu = np.sqrt(1 - rho ** 2)
    mean = 2 * np.trapz(limb.factor(mu) * rho[:, None], rho, axis=0)
    assert np.allclose(mean, 1.0, atol=1e-4)


def test_core_matches_reference_and_clamps():
    mu = np.linspace(-0.5, 1.5, 2001)
    assert np.allclose(limb.factor(mu), ref.factor(mu, limb.COEFFICIENTS), rtol=1e-13)
    assert np.allclose(limb.factor(-3.0), limb.factor(0.0)) and np.allclose(limb.factor(7.0), limb.factor(1.0))


def test_glare_sized_in_sun_radii_and_off_by_default():
    R = 4.65e-3
    theta = np.linspace(0, 10 * R, 10_001)
    assert np.all(limb.glare(theta, R, 0.0, 4.0) == 0.0)
    g = limb.glare(theta, R, 0.05, 4.0)
    assert np.all(g[theta <= R] == 0) and np.all(g[theta >= 4 * R] == 0)
    assert g.max() == pytest.approx(0.05, rel=1e-3)
    assert np.all(np.diff(g[(theta > R) & (theta < 4 * R)]) < 0)
    assert np.allclose(g, ref.glare(theta, R, 0.05, 4.0), atol=1e-15)


def test_pack_rejects_bad_inputs():
    """(The block's layout: tests/test_block_layouts.py.)"""
    for kwargs, field in ((dict(sun_radius_rad=0.0), "sun_radius_rad"), (dict(sun_radius_rad=1.6), "sun_radius_rad"),
                          (dict(sun_radius_rad=1e-3, glare_strength=-1), "glare_strength"),
                          (dict(sun_radius_rad=1e-3, glare_strength=0.1, glare_extent=1.0), "glare_extent")):
        with pytest.raises(ValueError, match=field):
            limb.pack(**kwargs)


def test_disc_colour_matches_the_spectral_integral_and_reddens_to_the_limb():
    """The core's 5 nm sum against the reference's 1 nm integral (glsl_reference.limb.sun_colour) within 1e-3
    (measured 4.1e-4); the disc's mean is the 5772 K blackbody (luminance 1, about (1, 0.88, 0.83) scaled to its
    red); white-yellow at the centre, red/orange at the limb."""
    mu = np.linspace(0.0, 1.0, 101)
    want = ref.sun_colour(mu, limb.NECKEL_LABS_1994, limb.SUN_TEMPERATURE_K)
    got = limb.colour(mu)
    assert np.abs(got - want).max() < 1e-3
    mean = limb.colour(0.0, darkening=False)[0]
    assert mean @ np.array([0.2126, 0.7152, 0.0722]) == pytest.approx(1.0, abs=1e-4)   # the 4-digit matrix
    assert np.allclose(mean / mean[0], [1.0, 0.88, 0.83], atol=0.01)
    rho = np.linspace(0, 1, 200_001)
    disc = 2 * np.trapz(limb.colour(np.sqrt(1 - rho ** 2)) * rho[:, None], rho, axis=0)
    assert np.allclose(disc, mean, rtol=1e-4)
    centre, edge = got[-1] / got[-1, 0], got[0] / got[0, 0]
    assert centre[1] > 0.9 and centre[2] > 0.85                    # nearly white, a little yellow
    assert edge[1] < 0.75 and edge[2] < 0.45                       # orange-red at the limb
    assert np.all(np.diff(got[:, 2] / got[:, 0]) > 0)              # bluer toward the centre at every step


def test_table_holds_the_three_rows_and_the_published_disc_means():
    rows = {round(r[0], 3): r for r in limb.NECKEL_LABS_1994}
    for nm, a in zip(limb.WAVELENGTHS_NM, limb.COEFFICIENTS):
        assert np.array_equal(rows[round(nm, 3)][1:7], a)
    sums = limb.NECKEL_LABS_1994[:, 1:7].sum(axis=1)
    uv = limb.NECKEL_LABS_1994[:, 0] == 365.875             # sums to 0.998 as printed; below the colour's 380 nm
    assert np.allclose(sums[~uv], 1.0, atol=5e-5) and abs(sums[uv][0] - 0.998) < 1e-9
    mean = 2 * limb.NECKEL_LABS_1994[:, 1:7] @ (1.0 / (np.arange(6) + 2.0))
    assert np.allclose(mean / sums, limb.NECKEL_LABS_1994[:, 7], atol=6e-4)      # disc mean / centre


def _limb_dips(px, centre, radius_px, band=3.0):
    """Worst dip (8-bit sRGB luminance levels) over 360 radial profiles across the limb: how far a pixel within
    `band` px of the limb falls below both ends of its profile (the disc inside, the glare outside)."""
    from glsl_reference import colour
    lum = colour.to_8bit(px[..., :3]).astype(np.float64) @ np.array([0.2126, 0.7152, 0.0722])
    h, w = lum.shape
    worst, outside = 0.0, []
    for angle in np.linspace(0, 2 * np.pi, 360, endpoint=False):
        r = np.arange(radius_px - band, radius_px + band + 1e-9, 0.1)
        x = np.floor(centre[0] + r * np.cos(angle)).astype(int)
        y = np.floor(centre[1] + r * np.sin(angle)).astype(int)
        if x.min() < 0 or y.min() < 0 or x.max() >= w or y.max() >= h:
            continue
        v = lum[y, x]
        worst = max(worst, min(v[0], v[-1]) - v.min())
        outside.append(v[-1])
    return worst, np.median(outside)


@pytest.mark.gpu
@pytest.mark.parametrize("preset, focus, scale", [("solar_system", "Earth", "true"), ("solar_system", "Sun", "compressed"),
                                                  ("heliocentric", None, None), ("geocentric", None, None)])
def test_no_dark_ring_at_the_limb(gpu_ready, preset, focus, scale):
    """Across every limb crossing, no pixel is darker than both the disc and the glare beside it (within one
    level): solar_system with focus on the Earth and on the Sun, and the two 2016 scenes (no glare there), near
    (6 radii) and far (40), two sizes, 1 and 8 samples.  Seen from the ecliptic's pole with the planets hidden (the Earth and the Moon stay for the eclipse
    state) and the stars dimmed to nothing, so only the disc, the glare and the sky remain."""
    from mathutils import Vector
    from gluniverse_addon.draw import engine
    from gluniverse_addon.scene import body_objects, build_scene
    scene = build_scene(preset, frame_end=3, **({"focus": focus, "scale": scale} if focus else {}))
    scene.gl_universe.star_brightness = 1e-3
    scene.gl_universe.limiting_magnitude = -2.0
    objs = body_objects(scene)
    for name, ob in objs.items():
        ob.hide_render = name not in ("Sun", "Stars", "Earth", "Moon")
    dg = scene.view_layers[0].depsgraph
    sun = objs["Sun"]
    p = sun.evaluated_get(dg).matrix_world.translation.copy()
    r = sun.gl_universe.radius
    edge = sun.gl_universe.core_radius / r if sun.gl_universe.unlit_only else 1.0      # the 2016 unlit core
    cam = scene.camera
    cam.parent = None
    cam.constraints.clear()
    cam.animation_data_clear()
    for eye in (6.0, 40.0):
        cam.location = p + Vector((0.05, -0.1, 1.0)).normalized() * r * eye
        cam.rotation_euler = (p - cam.location).to_track_quat("-Z", "Y").to_euler()
        cam.data.clip_start, cam.data.clip_end = r * 0.01, r * 1e4
        dg.update()
        for (w, h) in ((320, 180), (640, 360)):
            proj = np.array(cam.evaluated_get(dg).calc_matrix_camera(dg, x=w, y=h), dtype=np.float64)
            radius_px = np.tan(np.arcsin(edge / eye)) * proj[1, 1] * h / 2
            for samples in (1, 8):
                px = engine.render_pixels(scene, dg, w, h, samples=samples)
                dip, glare = _limb_dips(px, (w / 2, h / 2), radius_px)
                assert glare > 40 or preset != "solar_system", (eye, w, samples, glare)   # the glare is there
                assert dip <= 1.0, (focus, eye, w, samples, dip)
