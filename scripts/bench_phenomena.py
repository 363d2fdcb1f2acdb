"""Benchmarks of this round's lighting terms and the sky, as sections of scripts/bench.py's report:
eclipse shadows (cost per frame, compact against precise positions), the star sky (stars drawn against
frame time, by limiting magnitude), antialiasing samples against frame time and edge error, and each
term (rings, atmosphere, limb darkening) on and off."""
from __future__ import annotations

import statistics
import time

import numpy as np

W, H = 1280, 720


def _frame_ms(scene, repeat, samples=1):
    from gluniverse_addon.draw import engine
    dg = scene.view_layers[0].depsgraph
    engine.render_pixels(scene, dg, W, H, samples=samples)          # warm: shaders, batches, caches
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        engine.render_pixels(scene, dg, W, H, samples=samples)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1000


def _aim(scene, body, radii, sun_side=0.6):
    from mathutils import Vector
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    objs = body_objects(scene)
    p = objs[body].evaluated_get(dg).matrix_world.translation
    s = objs["Sun"].evaluated_get(dg).matrix_world.translation
    d = (s - p).normalized()
    side = d.cross(Vector((0, 0, 1))).normalized()
    r = objs[body].gl_universe.radius
    cam = scene.camera
    cam.parent = None
    cam.location = p + (d * sun_side + side * (1 - sun_side) + Vector((0, 0, 0.3))).normalized() * r * radii
    cam.rotation_euler = (p - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start = r * 0.01
    dg.update()


def bench_shadows(rep, quick, plot):
    from gluniverse_addon.core import shadows
    from gluniverse_addon.draw import shadow_state
    from gluniverse_addon.draw.cache import CACHE
    from gluniverse_addon.scene import body_objects, build_scene, frame_to_jd
    repeat = 3 if quick else 7
    scene = build_scene("solar_system", date="2024-04-08T18:17:20Z", frame_end=240, days_per_frame=1 / 1440)
    _aim(scene, "Earth", 3.0, sun_side=0.9)
    rows = []
    with_ms = _frame_ms(scene, repeat)
    saved = shadow_state.blocks
    shadow_state.blocks = lambda *a, **k: {}
    try:
        without_ms = _frame_ms(scene, repeat)
    finally:
        shadow_state.blocks = saved
    jd = frame_to_jd(scene, 1)
    shown = tuple(body_objects(scene))
    cold, warm = [], []
    for _ in range(repeat):
        CACHE.clear()
        t0 = time.perf_counter()
        shadow_state.blocks(scene, 1.0, lambda body: np.eye(3), shown)      # a window's first frame
        t1 = time.perf_counter()
        for f in range(2, 34):                                       # the next new frames of that window
            shadow_state.blocks(scene, float(f), lambda body: np.eye(3), shown)
        cold.append(t1 - t0)
        warm.append((time.perf_counter() - t1) / 32)
    first_ms, next_ms = statistics.median(cold) * 1000, statistics.median(warm) * 1000
    rows.append(("frame at 1280 x 720, 1 sample, Earth close-up", f"{without_ms:.0f}", f"{with_ms:.0f}",
                 f"{with_ms / without_ms:.2f}"))
    rep.table("Eclipse shadows: cost per frame",
              "solar_system at the 2024-04-08 greatest eclipse, the camera on the Earth's day side; GL frame with "
              "and without the shadow term (ms, median). The shadow blocks (occluder pre-pass and light-time "
              f"positions of the candidates) cost {first_ms:.1f} ms on the first frame of an ephemeris window (the "
              f"pre-pass and the light-time positions for all of the window's frames) and {next_ms:.2f} ms on each "
              "further new frame of it; redraws of a frame reuse its blocks.",
              ["frame", "without shadows, ms", "with shadows, ms", "ratio"], rows,
              "shadows always on in solar_system: the fragment cost is a few arithmetic operations per occluder slot "
              "in use, and bodies with no possible occluder get an empty block.")
    rows = []
    grid = np.linspace(-2.0, 2.0, 41)
    lat, lon = np.meshgrid(25.29 + grid * 1.5, -104.15 + grid * 1.5)
    for model in ("de421", "kepler_rates"):
        t0 = time.perf_counter()
        f = shadows.sunlight("Earth", lat, lon, jd, model=model)
        ms = (time.perf_counter() - t0) * 1000
        umbra = f == 0
        centre = (lat[umbra].mean(), lon[umbra].mean()) if umbra.any() else (np.nan, np.nan)
        rows.append((model, f"{ms:.1f}", f"{f.size}", f"{centre[0]:.3f}, {centre[1]:.3f}"))
    de, compact = [tuple(float(x) for x in r[3].split(", ")) for r in rows]
    km = np.hypot((de[0] - compact[0]) * 111.2, (de[1] - compact[1]) * 111.2 * np.cos(np.radians(de[0])))
    rep.table("Eclipse shadows: compact against precise positions",
              "core.shadows.sunlight() on a 41 x 41 grid (0.075 deg steps) about NASA's point of greatest eclipse "
              "(25.29 N, 104.15 W); the umbra's centre as the mean of the points with no sunlight. NASA/GSFC, and "
              "tests/test_eclipses.py: DE421 within 1.2 km of NASA's point, the compact model within 19 km.",
              ["model", "ms for the grid", "points", "umbra centre (lat, lon)"], rows,
              f"DE421 where installed (the add-on falls back to the compact model and says so in the sidebar): the "
              f"compact model's umbra is {km:.0f} km from DE421's on this grid, which is under a pixel unless the "
              "Earth is more than ~700 px across.")


def bench_sky(rep, quick, plot):
    from gluniverse_addon.core import starfield
    from gluniverse_addon.scene import build_scene
    repeat = 3 if quick else 7
    scene = build_scene("solar_system")
    data = starfield.load()
    rows, xs, ys = [], [], []
    for mag in (4.0, 6.0, 7.0, 8.0, 9.0):
        scene.gl_universe.limiting_magnitude = mag
        ms = _frame_ms(scene, repeat)
        n = starfield.count_brighter(data, mag)
        rows.append((f"{mag:g}", f"{n:,}", f"{ms:.0f}"))
        xs.append(n)
        ys.append(ms)
    if plot:
        ax = rep.figure("bench_sky.png", "stars drawn (whole sky)", "frame ms (1280 x 720, 1 sample)")
        ax.plot(xs, ys, "o-")
        ax.set_xscale("log")
    rep.table("The star sky: stars against frame time",
              "The default solar_system view, GL frame at 1280 x 720, 1 sample, median ms, by limiting magnitude "
              "(the catalogue holds 130,257 stars to V 9; each star is one quad, drawn only where it falls in the "
              "view).", ["limiting magnitude", "stars on the whole sky", "frame ms"], rows,
              f"limiting magnitude 8 ({xs[3]:,} stars): a V 8 star peaks near 13 sRGB levels at the default "
              f"brightness, fainter ones are below what 8-bit frames show; its frame costs {ys[3] / ys[0]:.2f}x the "
              "V 4 frame.")


def _full_supersampled(scene, w, h, samples):
    """Every pass at every pixel (the sky included), averaged: the reference the edge mask is held to."""
    import gpu
    from gluniverse_addon.draw import antialias, frame_state
    from gluniverse_addon.draw.scene_draw import draw_scene
    dg = scene.view_layers[0].depsgraph
    proj = np.array(scene.camera.evaluated_get(dg).calc_matrix_camera(dg, x=w, y=h), dtype=np.float64)
    view = np.linalg.inv(frame_state.camera_world(scene, dg, scene.frame_current))
    off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")

    def draw_once(jitter):
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            draw_scene(scene, dg, view, antialias.jitter_projection(proj, jitter))
            buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
        buf.dimensions = w * h * 4
        return np.asarray(buf, dtype=np.float32).reshape(h, w, 4)
    try:
        return antialias.render_supersampled(draw_once, w, h, samples)[..., :3]
    finally:
        off.free()


def bench_antialias(rep, quick, plot):
    from gluniverse_addon.draw import engine, supersample
    from gluniverse_addon.scene import build_scene
    repeat = 2 if quick else 5
    scene = build_scene("heliocentric", textures=False)
    dg = scene.view_layers[0].depsgraph
    w, h = W // 2, H // 2
    ref = _full_supersampled(scene, w, h, 64)
    one = _frame_ms(scene, repeat, samples=1)
    proj = np.array(scene.camera.evaluated_get(dg).calc_matrix_camera(dg, x=W, y=H), dtype=np.float64)
    from gluniverse_addon.draw import frame_state
    view = np.linalg.inv(frame_state.camera_world(scene, dg, scene.frame_current))
    mask = supersample.mask_pixels(supersample.scene_quads(scene, dg, view, proj, W, H, scene.frame_current), W, H)
    rows, xs, ys, full_ms = [], [], [], []
    for n in (1, 2, 4, 8, 16):
        ms = _frame_ms(scene, repeat, samples=n)
        err = float(np.sqrt(np.mean((engine.render_pixels(scene, dg, w, h, samples=n)[..., :3] - ref) ** 2)))
        full_err = float(np.sqrt(np.mean((_full_supersampled(scene, w, h, n) - ref) ** 2)))
        rows.append((n, f"{n * one:.0f}", f"{full_err:.4f}", f"{ms:.0f}", f"{err:.4f}"))
        xs.append((n, err))
        ys.append(ms)
        full_ms.append(n * one)
    if plot:
        ax = rep.figure("bench_antialias.png", "samples per pixel", "frame ms (1280 x 720)")
        ax.plot([n for n, _ in xs], ys, "o-", label="edge-masked (the engine)")
        ax.plot([n for n, _ in xs], full_ms, "s--", label="every pass at every pixel (n x the 1-sample frame)")
        ax.legend(fontsize=7)
    (_, e1), (_, e4) = xs[0], xs[2]
    rep.table("Antialiasing: samples against frame time and edge error",
              "heliocentric (flat textures), GL frame at 1280 x 720, median ms; error: RMS linear difference at "
              "640 x 360 from 64 jittered passes at every pixel (sky included). Edge-masked: the engine "
              f"(draw/supersample.py), one pass at every pixel and one per sample at the {100 * mask.mean():.1f} % "
              "of pixels the edge mask holds here; every pass at every pixel: n times the 1-sample frame (what "
              "the previous engine paid; its RMS error from the same passes averaged).",
              ["samples", "every pass at every pixel: ms", "its RMS error", "edge-masked: frame ms",
               "its RMS error"], rows,
              f"4 samples by default (Samples in the sidebar, --samples): {1 - e4 / e1:.0%} of the 1-sample edge "
              f"error gone at {ys[2] / ys[0]:.1f}x the 1-sample frame's cost (every pass at every pixel: 4x); the "
              "edge-masked error stays within a few per cent of the full supersampling's, the rest being the "
              "interior shaded at the pixel centre; 1 sample for previews.")


def bench_terms(rep, quick, plot):
    from gluniverse_addon.scene import build_scene
    repeat = 3 if quick else 7
    rows = []
    cases = (("rings (Saturn close-up, 2017)", "show_rings", "Saturn", "2017-10-16T00:00:00Z", {}),
             ("atmosphere (Earth close-up)", "show_atmosphere", "Earth", "2024-06-21T06:00:00Z",
              {"scale": "true", "focus": "Earth"}),
             ("limb darkening (Sun close-up)", "limb_darkening", "Sun", "2024-06-21T06:00:00Z",
              {"scale": "true", "focus": "Earth"}))
    for label, prop, body, date, opts in cases:
        scene = build_scene("solar_system", date=date, frame_end=3, **opts)
        if body == "Sun":
            from gluniverse_addon.scene import body_objects
            dg = scene.view_layers[0].depsgraph
            sun = body_objects(scene)["Sun"]
            p = sun.evaluated_get(dg).matrix_world.translation
            cam = scene.camera
            cam.parent = None
            cam.location = p + (-p).normalized() * sun.gl_universe.radius * 4
            cam.rotation_euler = (p - cam.location).to_track_quat("-Z", "Y").to_euler()
            cam.data.clip_start = sun.gl_universe.radius * 0.01
            dg.update()
        else:
            _aim(scene, body, 3.5)
        on = _frame_ms(scene, repeat)
        setattr(scene.gl_universe, prop, False)
        off = _frame_ms(scene, repeat)
        rows.append((label, f"{off:.0f}", f"{on:.0f}", f"{on - off:+.0f}"))
    rep.table("Rings, atmosphere and limb darkening: frame cost on and off",
              "GL frames at 1280 x 720, 1 sample, median ms, each term's body filling much of the frame (the cost "
              "follows the pixels a term covers). Atmosphere samples against error (docs/phenomena.md): 4 / 8 / 16 / "
              "32 / 64 samples give 0.234 / 0.030 / 0.0070 / 0.0018 / 0.0007 of the brightest limb value against a "
              "fine quadrature.", ["term", "off, ms", "on, ms", "difference"], rows,
              "all on in solar_system (toggles in the sidebar); the atmosphere uses 8 samples in the viewport and 16 "
              "in rendered frames (0.7 % of the limb's brightness).")


BENCHES = ("bench_shadows", "bench_sky", "bench_antialias", "bench_terms")
