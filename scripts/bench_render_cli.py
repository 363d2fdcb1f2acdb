"""scripts/render.py --engine gl frames per second against the floor draw + readback + PNG."""
from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

from benchkit import ROOT, median_time


def bench_render_cli(rep, quick, plot):
    """scripts/render.py --engine gl frames/s against the floor draw + readback + PNG encoding."""
    import subprocess
    import bpy
    from gluniverse_addon.draw import engine
    from gluniverse_addon.render import png, srgb
    from gluniverse_addon.scene import build_scene
    w, h = (640, 360) if quick else (1280, 720)
    scene = build_scene("heliocentric")
    dg = scene.view_layers[0].depsgraph
    engine.render_pixels(scene, dg, w, h)
    t_px = median_time(lambda: engine.render_pixels(scene, dg, w, h), 3 if quick else 7)
    px = engine.render_pixels(scene, dg, w, h)
    t_srgb = median_time(lambda: srgb.linear_to_srgb8(px), 5)
    b8 = srgb.linear_to_srgb8(px)
    t_png = median_time(lambda: png.encode_png(b8), 5)
    floor = t_px + t_srgb + t_png
    short, long = (2, 8) if quick else (4, 40)
    walls = {}
    for n in (short, long):
        out = Path(tempfile.mkdtemp(prefix="glu-bench-render-"))
        cmd = [sys.executable, str(ROOT / "scripts" / "render.py"), "--preset", "heliocentric", "--engine", "gl",
               "--resolution", f"{w}x{h}", "--frames", f"1-{n}", "--out", str(out)]
        t0 = time.perf_counter()
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        walls[n] = time.perf_counter() - t0
        written = len(list(out.glob("frame_*.png")))
        shutil.rmtree(out, ignore_errors=True)
        if run.returncode != 0 or written != n:
            raise RuntimeError(f"render.py failed ({run.returncode}, {written} frames): {run.stderr[-2000:]}")
    per_frame = (walls[long] - walls[short]) / (long - short)
    ratio = per_frame / floor
    rep.headline.update(cli_fps=1 / per_frame, cli_ratio=ratio, cli_res=f"{w}x{h}")
    ms = lambda t: f"{t * 1000:.1f}"      # noqa: E731
    rep.table(f"render.py --engine gl: frames per second against the floor ({w} x {h})",
              f"heliocentric scene. Floor, measured in this process: render_pixels (draw + float readback) "
              f"{ms(t_px)} ms + linear -> sRGB 8-bit {ms(t_srgb)} ms + PNG encoding (render.py's encoder) "
              f"{ms(t_png)} ms. render.py per frame = (wall of {long} frames - wall of {short} frames) / "
              f"{long - short}, so start-up and the build cancel.",
              ["what", "ms per frame", "frames / s", "vs floor"],
              [("floor: draw + readback + sRGB + PNG", ms(floor), f"{1 / floor:.1f}", "1.00"),
               ("render.py --engine gl (as it is now)", ms(per_frame), f"{1 / per_frame:.1f}", f"{ratio:.2f}")],
              f"goal: within 1.5x of the floor ({'met' if ratio <= 1.5 else 'not met'}: {ratio:.2f}x); "
              "encoding and the atomic write can overlap the next frame's draw.")
    return bpy
