"""Orbit paths (core), overlay geometry and layout (NumPy), and frames with orbits, labels and
markers (GPU), checked against positions projected here from the core model."""
import math

import numpy as np
import pytest

from gluniverse_addon.core import ephemeris, orbits, scale
from support.scenes import shared_scene

JD = 2460409.5          # 2024-04-08


# ----------------------------------------------------------------------------- core paths

def test_planet_path_starts_at_the_body_and_closes_after_one_period():
    age, pts = orbits.path("Earth", JD, mode="compressed")
    here = scale.heliocentric(ephemeris.position("Earth", JD), "compressed")
    np.testing.assert_allclose(pts[0], here, atol=1e-12)
    assert age[0] == 0.0 and age[-1] == 1.0 and np.all(np.diff(age) > 0)
    assert orbits.period_days("Earth") == pytest.approx(365.256, abs=0.01)       # sidereal year
    assert orbits.period_days("Jupiter") == pytest.approx(4332.6, rel=2e-3)      # NASA fact sheet
    r = np.linalg.norm(pts[0])
    assert np.linalg.norm(pts[-1] - pts[0]) < 1e-3 * r          # one sidereal period: back (almost)
    assert np.linalg.norm(pts[len(pts) // 2] - pts[0]) > r      # and it went round


def test_true_scale_paths_are_relative_to_the_focus_now():
    _, pts = orbits.path("Mars", JD, mode="true", focus="Earth")
    expect = ephemeris.relative_to("Mars", "Earth", JD) / scale.TRUE_KM_PER_UNIT
    np.testing.assert_allclose(pts[0], expect, atol=1e-6)
    sun_now = -ephemeris.position("Earth", JD) / scale.TRUE_KM_PER_UNIT
    later = np.linalg.norm(pts - sun_now, axis=1)                 # about the Sun's place now
    helio = np.linalg.norm(ephemeris.position("Mars", JD - orbits.ages() * orbits.period_days("Mars")), axis=1)
    np.testing.assert_allclose(later, helio / scale.TRUE_KM_PER_UNIT, rtol=1e-12)
    age, sun = orbits.path("Sun", JD, mode="true", focus="Earth", span_days=100.0)
    np.testing.assert_allclose(sun[0], sun_now, atol=1e-6)
    assert orbits.path("Sun", JD, mode="compressed")[1].shape == (0, 3)


def test_moon_path_circles_the_earth_now():
    _, moon = orbits.path("Moon", JD, mode="compressed")
    _, earth = orbits.path("Earth", JD, mode="compressed", samples=16)
    geo = ephemeris.position("Moon", JD, center="earth")
    expect = earth[0] + scale.satellite(geo, 6378.1366, "compressed")
    np.testing.assert_allclose(moon[0], expect, atol=1e-12)
    d = np.linalg.norm(moon - earth[0], axis=1)
    assert d.max() / d.min() < 1.15                  # a (compressed) ellipse about the Earth


@pytest.mark.parametrize("kwargs, field", [({"mode": "classic"}, "mode"), ({"samples": 3}, "samples"),
                                           ({"span_days": -1.0}, "span_days"), ({"focus": "Vulcan"}, "focus")])
def test_bad_path_arguments_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        orbits.path("Mars", JD, **kwargs)
    with pytest.raises(ValueError, match="jd_tdb"):
        orbits.path("Mars", float("nan"))


# ----------------------------------------------------------------------------- geometry

def look_at(eye, target, up=(0.0, 0.0, 1.0)):
    f = np.asarray(target, float) - eye
    f /= np.linalg.norm(f)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    v = np.eye(4)
    v[0, :3], v[1, :3], v[2, :3] = r, np.cross(r, f), -f
    v[:3, 3] = -v[:3, :3] @ eye
    return v


def perspective(fov_deg, w, h, near=0.01, far=1e4):
    t = 1.0 / math.tan(math.radians(fov_deg) / 2)
    p = np.zeros((4, 4))
    p[0, 0], p[1, 1] = t, t * w / h
    p[2, 2], p[2, 3], p[3, 2] = (far + near) / (near - far), 2 * far * near / (near - far), -1.0
    return p


def test_line_quads_are_centred_on_the_projected_segment_and_clipped_at_the_near_plane():
    from gluniverse_addon.draw import overlays
    w, h = 200, 100
    view, proj = look_at(np.array([0.0, -10.0, 0.0]), (0, 0, 0)), perspective(40, w, h)
    pts = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    pos, color, shape = overlays.line_geometry(pts, [1.0, 0.5], (1, 0, 0), view, proj, (w, h), 0.75)
    assert pos.shape == (6, 3) and color.shape == (6, 4) and shape.shape == (6, 3)
    ypx = pos[:, 1] * h / 2
    np.testing.assert_allclose(np.abs(ypx), 1.75, atol=1e-9)        # half width + 1 px each side
    np.testing.assert_allclose(np.sort(np.unique(np.round(shape[:, 0], 9))), [-1.75, 1.75])
    xs = (pos[:, 0] + 1) / 2 * w
    span = 2 / (10 * math.tan(math.radians(20))) * w / 2            # 2 units at 10 units, 40 deg
    assert xs.max() - xs.min() == pytest.approx(span, rel=1e-9)
    assert set(np.round(color[:, 3], 9)) == {1.0, 0.5}
    # A segment from in front of the eye to behind it keeps only the visible part.
    pts = np.array([[0.0, 0.0, 0.0], [0.0, -20.0, 0.0]])
    pos, _, _ = overlays.line_geometry(pts, [1.0, 1.0], (1, 1, 1), view, proj, (w, h))
    assert np.all(np.abs(pos[:, 2]) <= 1.0 + 1e-9)
    both_behind = np.array([[0.0, -11.0, 0.0], [0.0, -12.0, 0.0]])
    assert overlays.line_geometry(both_behind, [1, 1], (1, 1, 1), view, proj, (w, h))[0].shape == (0, 3)


def test_labels_sit_beside_their_disc_and_hide_behind_nearer_bodies():
    from gluniverse_addon.draw import overlays
    size = (400, 200)
    measure = lambda name: (8 * len(name), 12)          # noqa: E731
    projected = {"Jupiter": (200.0, 100.0, 30.0, 50.0, 0.9), "Io": (215.0, 100.0, 1.0, 60.0, 0.9),
                 "Mars": (50.0, 50.0, 0.5, 40.0, 0.9)}
    placed = {n: box for n, *box in overlays.label_layout(projected, measure, size)}
    assert "Io" not in placed                             # behind Jupiter's disc
    x, y, bw, bh = placed["Jupiter"]
    assert x == pytest.approx(200 + 30 + overlays.LABEL_GAP_PX)         # just right of the disc
    assert y + bh / 2 == pytest.approx(100.0)
    x, y, bw, bh = placed["Mars"]                         # a tiny disc: beside its marker
    assert x == pytest.approx(50 + overlays.MARKER_RADIUS_PX + overlays.LABEL_GAP_PX)
    # No label box touches its own body's disc.
    for name, (x, y, bw, bh) in placed.items():
        cx, cy, r = projected[name][:3]
        nx, ny = min(max(cx, x), x + bw), min(max(cy, y), y + bh)
        assert math.hypot(cx - nx, cy - ny) >= max(r, overlays.MARKER_RADIUS_PX)


# ----------------------------------------------------------------------------- frames

def offscreen_frame(w, h, draw):
    """Linear RGBA (h, w, 4), row 0 at the top, of draw() into an RGBA32F offscreen (0.08 linear is
    about 80 sRGB levels: plainly visible on the black sky)."""
    import gpu
    off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
    try:
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            draw()
            buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
    finally:
        off.free()
    buf.dimensions = w * h * 4
    return np.asarray(buf, dtype=np.float32).reshape(h, w, 4)[::-1].astype(np.float64)


def scene_camera(scene, w, h):
    dg = scene.view_layers[0].depsgraph
    cam = scene.camera.evaluated_get(dg)
    proj = np.array(cam.calc_matrix_camera(dg, x=w, y=h), dtype=np.float64)
    return np.linalg.inv(np.array(cam.matrix_world, dtype=np.float64)), proj


def world_positions(scene):
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    return {n: np.array(o.evaluated_get(dg).matrix_world.translation, dtype=np.float64)
            for n, o in body_objects(scene).items() if n != "Stars"}


def project(points, view, proj, w, h):
    c = np.concatenate([points, np.ones((len(points), 1))], axis=1) @ (proj @ view).T
    ok = c[:, 3] > 0
    ndc = c[:, :2] / c[:, 3:]
    return np.stack([(ndc[:, 0] + 1) / 2 * w - 0.5, (1 - ndc[:, 1]) / 2 * h - 0.5], axis=1), ok


def near_mask(points, w, h, radius):
    """(h, w) mask of the pixel centres within `radius` px of any of the points (n, 2)."""
    mask = np.zeros((h, w), dtype=bool)
    base = np.floor(points).astype(int)
    k = int(math.ceil(radius)) + 1
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            px, py = base[:, 0] + dx, base[:, 1] + dy
            ok = (px >= 0) & (px < w) & (py >= 0) & (py < h)
            close = np.hypot(px - points[:, 0], py - points[:, 1]) <= radius
            mask[py[ok & close], px[ok & close]] = True
    return mask


@pytest.fixture()
def system(gpu_ready):
    """The default solar_system build, shared by its readers (each sets the overlay switches it draws with)."""
    return shared_scene("solar_system", textures=False)


def _set(scene, **values):
    for k, v in values.items():
        setattr(scene.gl_universe, k, v)


@pytest.mark.gpu
@pytest.mark.shared_scene
def test_orbit_line_pixels_follow_the_projected_core_positions(system):
    from gluniverse_addon.draw import overlays
    from gluniverse_addon.scene import frame_to_jd
    w, h = 480, 270
    _set(system, show_orbits=True, show_labels=False, show_markers=False)
    view, proj = scene_camera(system, w, h)
    pos = world_positions(system)
    img = offscreen_frame(w, h, lambda: overlays.draw_overlays(system, pos, view, proj, (w, h),
                                                               encode_srgb=False, for_render=True))
    lit = img[..., :3].max(axis=-1) > 0.05
    # Independent curve: heliocentric positions from the ephemeris over each period, 20000 dates.
    jd = frame_to_jd(system, system.frame_current)
    curve = []
    for name in ("Mercury", "Venus", "Earth", "Mars", "Jupiter", "Saturn", "Uranus", "Neptune", "Pluto"):
        dates = jd - np.linspace(0, orbits.period_days(name), 20000)
        xy, ok = project(scale.heliocentric(ephemeris.position(name, dates), "compressed"), view, proj, w, h)
        curve.append(xy[ok])
    curve = np.concatenate(curve)
    assert lit.sum() > 2000
    on_path = np.mean(near_mask(curve, w, h, 1.5)[lit])
    assert on_path > 0.995, f"{on_path:.4f} of line pixels within 1.5 px of the orbits"
    # And the whole path is drawn: a lit pixel within 1 px of (nearly) every projected point.
    inside = curve[(curve[:, 0] > 2) & (curve[:, 0] < w - 3) & (curve[:, 1] > 2) & (curve[:, 1] < h - 3)]
    reached = np.zeros(len(inside), dtype=bool)
    base = np.floor(inside).astype(int)
    for dy in (-1, 0, 1, 2):
        for dx in (-1, 0, 1, 2):
            px, py = base[:, 0] + dx, base[:, 1] + dy
            reached |= lit[py, px] & (np.hypot(px - inside[:, 0], py - inside[:, 1]) <= 1.0)
    assert np.mean(reached) > 0.99


@pytest.mark.gpu
@pytest.mark.shared_scene
def test_every_planet_shows_as_a_marker_in_the_default_view(system):
    from gluniverse_addon.draw import overlays
    from gluniverse_addon.draw.scene_draw import draw_scene
    from gluniverse_addon.scene import body_objects
    w, h = 1280, 720
    dg = system.view_layers[0].depsgraph
    view, proj = scene_camera(system, w, h)
    pos = world_positions(system)
    stars = body_objects(system)["Stars"]
    stars.hide_render = True
    system.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md)
    try:
        def frame(markers):
            _set(system, show_orbits=False, show_labels=False, show_markers=markers)

            def draw():
                draw_scene(system, dg, view, proj, encode_srgb=False, for_render=True)
                overlays.draw_overlays(system, pos, view, proj, (w, h), encode_srgb=False, for_render=True)
            return offscreen_frame(w, h, draw)
        on, off = frame(True), frame(False)
    finally:
        stars.hide_render = False
        system.gl_universe.photometry = "physical"
    radii = overlays.body_radii(system)
    projected = overlays.project_bodies(pos, radii, view, proj, (w, h))
    small = [n for n, (_, _, r, _, _) in projected.items() if r < overlays.MARKER_RADIUS_PX]
    assert {"Pluto", "Mercury"} <= set(small)
    for name in ("Mercury", "Venus", "Earth", "Mars", "Jupiter", "Saturn", "Uranus", "Neptune", "Pluto"):
        x, y = projected[name][:2]
        xi, yi = int(x), int(y)
        patch = on[yi - 1:yi + 2, xi - 1:xi + 2, :3]
        assert patch.max() > 0.08, f"{name} is not visible at ({x:.1f}, {y:.1f})"
        if name in small:
            grown = (on[yi - 4:yi + 5, xi - 4:xi + 5, :3].max(axis=-1) > 0.1).sum()
            bare = (off[yi - 4:yi + 5, xi - 4:xi + 5, :3].max(axis=-1) > 0.1).sum()
            assert grown >= 12 and grown > bare, f"{name}: marker {grown} px, disc alone {bare} px"
            colour = patch.reshape(-1, 3)[np.argmax(patch.reshape(-1, 3).sum(axis=1))]
            np.testing.assert_allclose(colour / colour.max(), overlays.body_colour(name) /
                                       overlays.body_colour(name).max(), atol=0.12)


def orthographic(half_height, w, h, near=0.01, far=1e4):
    p = np.zeros((4, 4))
    p[0, 0], p[1, 1] = h / w / half_height, 1.0 / half_height
    p[2, 2], p[2, 3], p[3, 3] = -2.0 / (far - near), -(far + near) / (far - near), 1.0
    return p


def expected_markers(positions, radii, view, proj, w, h):
    """Linear RGB (h, w, 3), row 0 at the top, of marker discs drawn over black (alpha blending), and their
    summed coverage (h, w), formed
    here in float64: each body in front of the eye whose disc's radius is under MARKER_RADIUS_PX gets a disc
    of that radius at its projected centre, its coverage falling from 1 to 0 over the pixel across the edge."""
    from gluniverse_addon.draw import overlays
    R = overlays.MARKER_RADIUS_PX
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    rgb, covered = np.zeros((h, w, 3)), np.zeros((h, w))
    for name, p in positions.items():
        e = view[:3, :3] @ p + view[:3, 3]
        d, r = np.linalg.norm(e), radii.get(name, 0.0)
        if e[2] >= 0 or d <= r:
            continue
        disc = (math.tan(math.asin(r / d)) if proj[3, 3] == 0 else r) * proj[1, 1] * h / 2
        if disc >= R:
            continue
        c = proj @ np.append(e, 1.0)
        cx, cy = (c[0] / c[3] + 1) / 2 * w, (1 - c[1] / c[3]) / 2 * h
        cover = np.clip(R + 0.5 - np.hypot(xs - cx, ys - cy), 0.0, 1.0)
        rgb = rgb * (1 - cover[..., None]) + overlays.body_colour(name)[None, None, :] * cover[..., None]
        covered += cover
    return rgb, covered


@pytest.mark.gpu
@pytest.mark.shared_scene
@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
def test_marker_discs_match_their_float64_construction(system, projection):
    """Twenty dots on a grid (more than one marker block holds), bodies whose discs are just under and just
    over the marker's radius, one behind the eye and one with the eye inside it: the markers projected on the
    GPU against the discs formed here, pixel for pixel."""
    from gluniverse_addon.draw import overlays
    w, h = 320, 180
    _set(system, show_orbits=False, show_labels=False, show_markers=True)
    eye = np.array([0.0, -10.0, 0.0])
    view = look_at(eye, (0, 0, 0))
    radii = overlays.body_radii(system)
    if projection == "perspective":
        proj = perspective(50, w, h)
        unit_px = proj[1, 1] * h / 2 / 10                   # px per unit at the grid's distance
        # A disc of D px at distance r * p11 * h / 2 / D (nearly): 1.9 and 2.1 px, then 2.3 px, 40 px above the
        # grid's centre row and 40 px apart
        beside = {}
        for name, disc, x_px in (("Uranus", 1.9, 40.0), ("Neptune", 2.1, -40.0), ("Saturn", 2.3, 0.0)):
            d = radii[name] * proj[1, 1] * h / 2 / disc
            beside[name] = eye + d * np.array([x_px / (proj[0, 0] * w / 2), 1.0, 40.0 / (proj[1, 1] * h / 2)])
    else:
        proj = orthographic(100.0, w, h)                    # discs of 0.9 px per unit of radius
        unit_px = proj[1, 1] * h / 2
        beside = {name: np.array([x, 5.0, 40.0]) for name, x in (("Uranus", -60.0), ("Jupiter", 0.0),
                                                                 ("Saturn", 60.0), ("Pluto", 90.0))}
    step = 10.0 / unit_px
    positions = {f"dot{i}": np.array([step * (i % 10 - 4.5), 0.3 * i, step * (i // 10 - 1)]) for i in range(20)}
    positions.update(beside)
    positions["Earth"] = eye - np.array([0.0, 2.0, 0.0])                   # behind the eye
    positions["Mars"] = eye + np.array([0.0, 0.5 * radii["Mars"], 0.0])    # the eye inside it
    assert overlays.MARKER_SLOTS < len(positions)
    got = offscreen_frame(w, h, lambda: overlays.draw_overlays(system, positions, view, proj, (w, h),
                                                               encode_srgb=False, for_render=True))
    want, covered = expected_markers(positions, radii, view, proj, w, h)
    dots = 20 + (1 if projection == "perspective" else 2)   # Uranus; and Pluto
    assert dots * 11 < (covered > 0.5).sum() < dots * 14 and covered.max() <= 1.0    # 4 pi px each, apart
    # float32 positions on the GPU: well under 1e-3 px, so coverage agrees to 2e-3
    np.testing.assert_allclose(got[..., :3], want, atol=2e-3)


@pytest.mark.gpu
@pytest.mark.shared_scene
def test_labels_are_drawn_next_to_their_bodies(system):
    from gluniverse_addon.draw import overlays
    w, h = 1280, 720
    _set(system, show_orbits=False, show_labels=True, show_markers=False)
    view, proj = scene_camera(system, w, h)
    pos = world_positions(system)
    img = offscreen_frame(w, h, lambda: overlays.draw_overlays(system, pos, view, proj, (w, h),
                                                               encode_srgb=False, for_render=True))
    projected = overlays.project_bodies(pos, overlays.body_radii(system), view, proj, (w, h))
    layout = overlays.label_layout(projected, overlays.text_size_fn(overlays.font_px((w, h))), (w, h))
    names = {n for n, *_ in layout}
    assert {"Jupiter", "Saturn", "Uranus", "Neptune", "Pluto"} <= names
    lit = img[..., :3].max(axis=-1) > 0.2
    mask = np.zeros_like(lit)
    for name, x, y, bw, bh in layout:
        x0, y0 = int(math.floor(x)) - 2, int(math.floor(y)) - 2
        box = lit[y0:int(math.ceil(y + bh)) + 2, x0:int(math.ceil(x + bw)) + 2]
        assert box.sum() > 4 * len(name), f"{name}: label not drawn in its box"
        mask[y0:int(math.ceil(y + bh)) + 2, x0:int(math.ceil(x + bw)) + 2] = True
        # Within a few pixels of the body: the box's nearest point is gap + disc radius away.
        cx, cy, r = projected[name][:3]
        nx, ny = min(max(cx, x), x + bw), min(max(cy, y), y + bh)
        assert math.hypot(cx - nx, cy - ny) <= max(r, overlays.MARKER_RADIUS_PX) + overlays.LABEL_GAP_PX + 0.5
    assert not (lit & ~mask).any(), "text drawn outside the label boxes"


# ----------------------------------------------------------------------------- antialiasing

def test_supersampling_averages_jittered_passes_into_pixel_coverage():
    from gluniverse_addon.draw import antialias
    w, h, edge = 16, 4, 7.3                       # a vertical edge at x = 7.3 px (pixel 7 covers 0.7)
    seen = []

    def draw_once(jitter):
        seen.append(jitter)
        dx = jitter[0] * w / 2                    # the image moves by dx px: pixel x shows x - dx
        x = np.arange(w) + 0.5 - dx
        img = np.zeros((h, w, 4))
        img[..., :] = (x > edge)[None, :, None]
        return img
    one = antialias.render_supersampled(draw_once, w, h, 1)
    assert seen == [(0.0, 0.0)] and one[0, 7, 0] == 1.0          # its centre 7.5 is past the edge
    seen.clear()
    avg = antialias.render_supersampled(draw_once, w, h, 16)
    assert len(seen) == 16 and avg.dtype == np.float32 and avg.shape == (h, w, 4)
    assert avg[0, 7, 0] == pytest.approx(0.7, abs=0.13)          # stratified 4 x 4: within 1/8
    assert np.all(avg[:, :7] == 0) and np.all(avg[:, 8:] == 1)
    offs = antialias.offsets_px(16)
    assert np.all(np.abs(offs) < 0.5) and np.allclose(offs.mean(axis=0), 0.0)
    for bad in (0, 65, 2.5, True):
        with pytest.raises(ValueError, match="samples"):
            antialias.render_supersampled(draw_once, w, h, bad)


def test_jitter_projection_moves_the_image_by_the_jitter():
    from gluniverse_addon.draw import antialias
    p = perspective(40, 200, 100)
    q = antialias.jitter_projection(p, (0.01, -0.02))
    for point in ([1.0, 2.0, -10.0, 1.0], [0.3, -0.2, -3.0, 1.0], [0.1, 0.2, -1.0, 0.0]):
        a, b = p @ point, q @ point
        np.testing.assert_allclose(b[:2] / b[3] - a[:2] / a[3], (0.01, -0.02), atol=1e-12)


@pytest.mark.gpu
def test_supersampled_frame_matches_the_ray_traced_reference_at_the_same_offsets(gpu_ready, monkeypatch):
    """The exact reference, cast through the same sub-pixel offsets and averaged, against the GL
    frame supersampled with jitter_projection: interior pixels within 1 level as unjittered."""
    from support import frames
    from gluniverse_addon.draw import antialias
    from gluniverse_addon.draw.scene_draw import draw_scene
    from gluniverse_addon.scene import build_scene
    w, h, n = 240, 135, 8
    scene = build_scene("heliocentric", textures=False, segments=128, rings=64)
    scene.camera.location, scene.camera.rotation_euler = (0, -120, 90), (0.93, 0, 0)
    scene.frame_set(30)
    dg = scene.view_layers[0].depsgraph
    dg.update()
    view, proj = frames.camera(scene, dg, w, h)

    def draw_once(jitter):
        def draw():
            draw_scene(scene, dg, view, antialias.jitter_projection(proj, jitter), encode_srgb=False)
        return offscreen_frame(w, h, draw)
    gl = antialias.render_supersampled(draw_once, w, h, n)[..., :3]
    ref = np.zeros((h, w, 3))
    ok = np.ones((h, w), dtype=bool)
    on_body = np.ones((h, w), dtype=bool)
    for dx, dy in antialias.offsets_px(n):
        jittered = antialias.jitter_projection(proj, (2 * dx / w, 2 * dy / h))
        monkeypatch.setattr(frames, "camera", lambda *_a, p=jittered: (view, p))
        colour, index = frames.reference_frame(scene, w, h)
        ref += colour[::-1] / n                  # the reference starts at the bottom row, these frames at the top
        ok &= frames.interior(index)[::-1]
        on_body &= index[::-1] >= 0
    diff = np.abs(frames.levels(gl) - frames.levels(ref)).max(axis=-1)[ok]
    assert ok.sum() > 0.5 * w * h and (ok & on_body).sum() > 500
    assert np.mean(diff <= 1) >= 0.999, f"{100 * np.mean(diff <= 1):.3f} % of interior pixels within 1 level"
    body = np.abs(frames.levels(gl) - frames.levels(ref)).max(axis=-1)[ok & on_body]
    assert np.mean(body <= 1) >= 0.999


# ----------------------------------------------------------------------------- curves for EEVEE / Cycles

@pytest.mark.bpy
@pytest.mark.parametrize("scale_mode, focus", [("compressed", "Sun"), ("true", "Earth")])
def test_orbit_curves_pass_through_the_bodies(scale_mode, focus):
    from gluniverse_addon.scene import body_objects, build_scene
    from gluniverse_addon.scene.builder import Builder
    from gluniverse_addon.core.options import validate
    from gluniverse_addon.scene.orbit_curves import add_orbit_curves
    from gluniverse_addon.scene.ownership import owned_objects
    opts = {"scale": scale_mode, "focus": focus, "textures": False, "frame_end": 10}
    scene = build_scene("solar_system", orbit_curves=True, **opts)
    curves = {o.gl_universe.body: o for o in owned_objects(scene) if o.type == "CURVE"}
    b = Builder(scene, scene.gl_universe.collection, validate("solar_system", opts))
    assert set(curves) == {"Mercury", "Venus", "Earth", "Moon", "Mars", "Jupiter", "Saturn", "Uranus",
                           "Neptune", "Pluto"}
    scene.frame_set(scene.gl_universe.epoch_frame)
    dg = scene.view_layers[0].depsgraph
    dg.update()
    bodies = body_objects(scene)
    for name, ob in curves.items():
        ev = ob.evaluated_get(dg)
        m = np.array(ev.matrix_world, dtype=np.float64)
        co = np.empty(len(ob.data.splines[0].points) * 4, dtype=np.float32)
        ob.data.splines[0].points.foreach_get("co", co)
        world = co.reshape(-1, 4)[:, :3] @ m[:3, :3].T + m[:3, 3]
        body = np.array(bodies[name].evaluated_get(dg).matrix_world.translation, dtype=np.float64)
        # Point 0 is the body (float32 storage: relative 1e-6 of the coordinates).
        tol = 2e-6 * max(1.0, np.abs(world[0]).max()) + 1e-4 * bodies[name].gl_universe.radius
        assert np.linalg.norm(world[0] - body) < max(tol, 1e-3 * bodies[name].gl_universe.radius), name
        assert ob.data.bevel_depth > 0
    with pytest.raises(ValueError, match="radius"):
        add_orbit_curves(b, ["Mars"], radius=-1.0)


def test_path_cache_gives_the_same_curve_frame_after_frame():
    cache = orbits.PathCache()
    for jd in (JD, JD + 1.0, JD + 2.5, JD + 400.0, JD - 3000.0):
        for name in ("Mercury", "Earth", "Moon", "Neptune"):
            age, pts = cache.path(name, jd, mode="compressed")
            span = orbits.period_days(name)
            direct = orbits._relative(name, jd - age * span, "compressed", "Sun") + \
                orbits._anchor(name, jd, "compressed", "Sun")
            np.testing.assert_allclose(pts, direct, rtol=0, atol=1e-9)
            np.testing.assert_allclose(pts[0], orbits.path(name, jd)[1][0], atol=1e-12)
            assert age[0] == 0 and np.all(np.diff(age) >= 0) and age[-1] > 1 - 2.0 / cache.samples
    age, pts = cache.path("Sun", JD, mode="true", focus="Earth", span_days=50.0)
    np.testing.assert_allclose(pts[0], -ephemeris.position("Earth", JD) / scale.TRUE_KM_PER_UNIT, atol=1e-6)
