"""Catalogue stars drawn by draw/sky.py, checked against independent J2000 coordinates and V
magnitudes (SIMBAD, ICRS J2000; V from the Yale Bright Star Catalogue), projected here with
our own look-at and perspective matrices.
"""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu

EPS = np.radians(23.0 + 26.0 / 60 + 21.448 / 3600)        # J2000 obliquity, IAU 1976

# name: (RA h, m, s), (Dec sign, d, m, s), V
BRIGHT = {
    "Sirius": ((6, 45, 8.917), (-1, 16, 42, 58.02), -1.46),
    "Canopus": ((6, 23, 57.110), (-1, 52, 41, 44.38), -0.72),
    "Arcturus": ((14, 15, 39.672), (1, 19, 10, 56.67), -0.04),
    "Vega": ((18, 36, 56.336), (1, 38, 47, 1.28), 0.03),
    "Capella": ((5, 16, 41.359), (1, 45, 59, 52.77), 0.08),
    "Rigel": ((5, 14, 32.272), (-1, 8, 12, 5.90), 0.12),
    "Procyon": ((7, 39, 18.119), (1, 5, 13, 29.96), 0.38),
    "Betelgeuse": ((5, 55, 10.305), (1, 7, 24, 25.43), 0.50),
    "Altair": ((19, 50, 46.999), (1, 8, 52, 5.96), 0.77),
    "Aldebaran": ((4, 35, 55.239), (1, 16, 30, 33.49), 0.85),
    "Spica": ((13, 25, 11.579), (-1, 11, 9, 40.75), 0.98),
    "Deneb": ((20, 41, 25.915), (1, 45, 16, 49.22), 1.25),
    "Polaris": ((2, 31, 49.09), (1, 89, 15, 50.8), 1.98),
}
W, H, FOV = 320, 180, 10.0          # 0.031 deg per pixel, the pixel scale of 1280 px at 40 degrees


def ecliptic_vector(ra, dec):
    a = np.radians(15 * (ra[0] + ra[1] / 60 + ra[2] / 3600))
    d = np.radians(dec[0] * (dec[1] + dec[2] / 60 + dec[3] / 3600))
    x, y, z = np.cos(d) * np.cos(a), np.cos(d) * np.sin(a), np.sin(d)
    return np.array([x, np.cos(EPS) * y + np.sin(EPS) * z, -np.sin(EPS) * y + np.cos(EPS) * z])


def look(direction, up=(0.0, 0.0, 1.0)):
    f = np.asarray(direction, float) / np.linalg.norm(direction)
    r = np.cross(f, up)
    if np.linalg.norm(r) < 1e-6:
        r = np.cross(f, (1.0, 0.0, 0.0))
    r /= np.linalg.norm(r)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = r, np.cross(r, f), -f
    return view


def perspective(fov_deg, w, h, near=0.1, far=1000.0):
    t = 1.0 / np.tan(np.radians(fov_deg) / 2)
    p = np.zeros((4, 4))
    p[0, 0], p[1, 1] = t, t * w / h
    p[2, 2], p[2, 3], p[3, 2] = (far + near) / (near - far), 2 * far * near / (near - far), -1.0
    return p


def pixel_of(direction, view, proj, w, h):
    """(x, y) pixel-centre coordinates, y down from the top row, of a direction at infinity."""
    c = proj @ np.append(view[:3, :3] @ direction, 0.0)
    ndc = c[:2] / c[3]
    return (ndc[0] + 1) / 2 * w - 0.5, (1 - ndc[1]) / 2 * h - 0.5


def sky_frame(scene, view, proj, w, h, encode_srgb=False):
    """Linear RGBA (h, w, 4), row 0 at the top, of draw_sky into an RGBA32F offscreen."""
    import gpu
    from gluniverse_addon.draw import sky
    off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
    try:
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            sky.draw_sky(scene, view, proj, (w, h), encode_srgb=encode_srgb)
            buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
    finally:
        off.free()
    buf.dimensions = w * h * 4
    return np.asarray(buf, dtype=np.float32).reshape(h, w, 4)[::-1].astype(np.float64)


def luminance(px):
    return px[..., :3] @ np.array([0.2126, 0.7152, 0.0722])


def measure(img, x, y, r=12):
    """Centroid and summed light of the star near (x, y), the local background subtracted."""
    xi, yi = int(round(x)), int(round(y))
    win = img[yi - r:yi + r + 1, xi - r:xi + r + 1]
    ring = np.concatenate([win[0], win[-1], win[:, 0], win[:, -1]])
    win = win - np.median(ring)
    core = np.clip(win, 0, None)[r - 3:r + 4, r - 3:r + 4]
    gy, gx = np.mgrid[-3:4, -3:4]
    return (xi + (core * gx).sum() / core.sum(), yi + (core * gy).sum() / core.sum()), win.sum()


@pytest.fixture()
def j2000_scene(gpu_ready):
    import bpy
    try:
        from gluniverse_addon.scene import state
        state.ensure_registered()
    except ImportError:
        pass
    scene = bpy.context.scene                   # not a GL-Universe build: the epoch is J2000
    if hasattr(scene, "gl_universe"):
        scene.gl_universe.limiting_magnitude = 8.0
        scene.gl_universe.star_brightness = 1.0
    return scene


def star_frames(scene):
    out = {}
    for name, (ra, dec, v) in BRIGHT.items():
        d = ecliptic_vector(ra, dec)
        # Aim 3.3 px right and 2.7 px up of the star so it lands between pixel centres.
        view = look(d)
        tilt = np.radians(FOV / H) * np.array([3.3, -2.7])
        right, up = view[0, :3], view[1, :3]
        view = look(d + tilt[0] * right + tilt[1] * up)
        proj = perspective(FOV, W, H)
        img = luminance(sky_frame(scene, view, proj, W, H))
        out[name] = (pixel_of(d, view, proj, W, H), measure(img, *pixel_of(d, view, proj, W, H)), v)
    return out


def test_bright_stars_land_on_their_j2000_pixels_and_rank_by_magnitude(j2000_scene):
    frames = star_frames(j2000_scene)
    for name, (predicted, (found, _), _) in frames.items():
        err = np.hypot(found[0] - predicted[0], found[1] - predicted[1])
        # 0.15 px = 17": Arcturus would be 36" off without its proper motion (J2016 -> J2000).
        assert err < 0.15, f"{name}: {err:.3f} px from its J2000 place"
    names = list(frames)
    light = np.array([frames[n][1][1] for n in names])
    vmag = np.array([frames[n][2] for n in names])
    assert list(np.argsort(-light)) == list(np.argsort(vmag)), "brightness ranking differs from V"
    # Summed light follows 10^(-0.4 V) within 3 % (the footprint's cut-off loses about 1 %).
    ratio = light / light[0] / 10 ** (-0.4 * (vmag - vmag[0]))
    assert np.all(np.abs(ratio - 1) < 0.03), dict(zip(names, np.round(ratio, 4)))


def test_sky_between_stars_is_dark_and_the_milky_way_is_brighter(j2000_scene):
    proj = perspective(40.0, W, H)
    # North galactic pole (RA 12h51.4m, Dec +27.13) against the galactic centre region (Sgr).
    pole = luminance(sky_frame(j2000_scene, look(ecliptic_vector((12, 51, 26), (1, 27, 7, 42)), (0, 0, 1)),
                               proj, W, H))
    centre = luminance(sky_frame(j2000_scene, look(ecliptic_vector((17, 45, 40), (-1, 29, 0, 28))), proj, W, H))
    assert np.median(pole) < 0.001           # under 3 sRGB levels
    assert np.percentile(pole, 90) < 0.002
    assert np.median(centre) > 4 * np.median(pole)
    assert np.median(centre) < 0.01          # a glow, not a grey carpet


def test_limiting_magnitude_and_brightness_settings(j2000_scene):
    g = getattr(j2000_scene, "gl_universe", None)
    if g is None or not hasattr(g, "limiting_magnitude"):
        pytest.skip("scene.gl_universe has no limiting_magnitude yet")
    d = ecliptic_vector((5, 35, 0), (-1, 5, 0, 0))            # Orion
    view, proj = look(d), perspective(40.0, W, H)
    base = sky_frame(j2000_scene, view, proj, W, H)
    g.limiting_magnitude = 4.0
    fewer = sky_frame(j2000_scene, view, proj, W, H)
    g.limiting_magnitude, g.star_brightness = 8.0, 2.0
    brighter = sky_frame(j2000_scene, view, proj, W, H)
    g.star_brightness = 1.0
    peaks = lambda img: int((luminance(img) > 0.01).sum())      # noqa: E731
    assert peaks(fewer) < peaks(base)
    # The diffuse background does not depend on the limit (it holds the stars past the points).
    assert luminance(fewer).min() == pytest.approx(luminance(base).min(), rel=0.01)
    np.testing.assert_allclose(luminance(brighter).sum(), 2 * luminance(base).sum(), rtol=1e-3)


def test_bad_settings_raise(j2000_scene):
    from gluniverse_addon.draw import sky

    class Fake:
        class gl_universe:
            star_brightness = 0.0
            limiting_magnitude = 8.0
    with pytest.raises(ValueError, match="star_brightness"):
        sky.settings(Fake)
    Fake.gl_universe.star_brightness, Fake.gl_universe.limiting_magnitude = 1.0, float("nan")
    with pytest.raises(ValueError, match="limiting_magnitude"):
        sky.settings(Fake)


def test_display_frames_are_the_srgb_encoding_of_the_linear_ones(j2000_scene):
    """encode_srgb=True (the viewport): the background, where no star adds, is sRGB of linear."""
    view, proj = look(ecliptic_vector((18, 0, 0), (-1, 25, 0, 0))), perspective(40.0, W, H)
    linear = sky_frame(j2000_scene, view, proj, W, H)[..., :3]
    display = sky_frame(j2000_scene, view, proj, W, H, encode_srgb=True)[..., :3]
    k = np.unravel_index(np.argmin(luminance(linear)), linear.shape[:2])
    c = linear[k]
    srgb = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    np.testing.assert_allclose(display[k], srgb, atol=2e-3)


def test_missing_star_file_warns_once_and_draws_nothing(j2000_scene, monkeypatch):
    from gluniverse_addon.core import starfield
    from gluniverse_addon.draw.cache import CACHE

    def missing(path=None):
        raise FileNotFoundError("textures/stars.npz is missing")
    monkeypatch.setattr(starfield, "load", missing)
    monkeypatch.setattr(CACHE, "sky", {})
    view, proj = look((1.0, 0.0, 0.0)), perspective(40.0, W, H)
    with pytest.warns(UserWarning, match="no star sky"):
        img = sky_frame(j2000_scene, view, proj, W, H)
    assert np.all(img[..., :3] == 0)


@pytest.mark.parametrize("fov", [20.0, 90.0, 150.0])
def test_drawing_only_the_tiles_in_view_changes_no_pixel(j2000_scene, monkeypatch, fov):
    """Stars are drawn per sky tile (draw/sky.py, 384 cube-map cells) for the tiles whose cone, widened
    by the largest star quad, meets the view: the frame equals the one with every tile drawn, also with
    Sirius just outside the frame's side and corner (its halo reaches in) and just inside a corner."""
    from gluniverse_addon.draw import sky
    sirius = ecliptic_vector(*BRIGHT["Sirius"][:2])
    proj = perspective(fov, W, H)
    tan_x = np.tan(np.radians(fov) / 2)                # the frame's edges in the image plane
    tan_y = tan_x * H / W
    right, up = look(sirius)[0, :3], look(sirius)[1, :3]
    views = [look(sirius), look(ecliptic_vector((12, 0, 0), (1, 60, 0, 0)))]
    for dx, dy in ((1.03 * tan_x, 0.0), (1.03 * tan_x, 1.03 * tan_y), (0.98 * tan_x, -0.98 * tan_y)):
        views.append(look(sirius - dx * right - dy * up))   # Sirius past the right edge, the corner, inside it
    culled = [sky_frame(j2000_scene, v, proj, W, H) for v in views]
    monkeypatch.setattr(sky, "CULL_TILES", False)
    for v, c in zip(views, culled):
        full = sky_frame(j2000_scene, v, proj, W, H)
        assert np.abs(c - full).max() <= 1e-7 * max(1.0, full.max())
    assert max(c[..., :3].max() for c in culled) > 0.05                   # stars are in these frames


def test_remembered_views_and_star_batches_never_show_a_stale_sky(j2000_scene):
    """draw_sky keeps the tile ranges and the uniform block per view and an index buffer per limiting
    magnitude: each change between two draws (the view turning, the limit, the brightness, the frame size,
    the sRGB target) reaches the next frame, which equals the frame drawn with nothing remembered; going
    back to an earlier view gives that view's frame again, bit for bit."""
    from gluniverse_addon.draw.cache import CACHE
    g = j2000_scene.gl_universe

    def cold(view, proj, w=W, h=H, **kw):
        CACHE.sky_views.clear()
        for key in [k for k in CACHE.sky if k[0] in ("star batch", "ubo")]:
            del CACHE.sky[key]
        return sky_frame(j2000_scene, view, proj, w, h, **kw)

    sirius = ecliptic_vector(*BRIGHT["Sirius"][:2])
    a, b = look(sirius), look(ecliptic_vector(*BRIGHT["Vega"][:2]))
    proj = perspective(40.0, W, H)
    first = sky_frame(j2000_scene, a, proj, W, H)
    assert first[..., :3].max() > 0.05
    steps = [("turned", lambda: None, dict(view=b)),
             ("back", lambda: None, dict(view=a)),
             ("limit", lambda: setattr(g, "limiting_magnitude", 3.0), dict(view=a)),
             ("brightness", lambda: setattr(g, "star_brightness", 2.5), dict(view=a)),
             ("limit back", lambda: setattr(g, "limiting_magnitude", 8.0), dict(view=a)),
             ("srgb", lambda: None, dict(view=a, encode_srgb=True)),
             ("size", lambda: None, dict(view=a, w=2 * W, h=2 * H))]
    try:
        last = first
        for name, edit, kw in steps:
            edit()
            view, w, h = kw.pop("view"), kw.pop("w", W), kw.pop("h", H)
            p = perspective(40.0, w, h)
            warm = sky_frame(j2000_scene, view, p, w, h, **kw)
            assert np.array_equal(warm, cold(view, p, w, h, **kw)), name
            if warm.shape == last.shape:
                assert np.abs(warm - last).max() > 1e-3, name
            last = warm
        g.star_brightness = 1.0
        assert np.array_equal(sky_frame(j2000_scene, a, proj, W, H), first)
        assert np.array_equal(sky_frame(j2000_scene, b, proj, W, H), cold(b, proj))
    finally:
        g.limiting_magnitude, g.star_brightness = 8.0, 1.0


def test_a_limit_brighter_than_every_star_draws_the_background_alone(j2000_scene):
    from gluniverse_addon.draw import sky
    g = j2000_scene.gl_universe
    view, proj = look(ecliptic_vector(*BRIGHT["Sirius"][:2])), perspective(40.0, W, H)
    try:
        g.limiting_magnitude = -2.0                 # Sirius is V = -1.46
        batch, starts, moving = sky._star_batch(2000, -2.0)
        assert batch is None and moving is None and not starts.any()
        img = sky_frame(j2000_scene, view, proj, W, H)
        assert np.isfinite(img).all() and 0.0 < img[..., :3].max() < 0.05       # the Milky Way's faint light
    finally:
        g.limiting_magnitude = 8.0
