"""What each output of scripts/render.py costs per frame, against the frame's own draw + readback.

    python scripts/bench_outputs.py [--resolution 1280x720] [--repeat 5]

One heliocentric frame is drawn (draw.engine.render_pixels); each stage of the way out is timed on it,
the median of --repeat runs, and printed as a Markdown table with its ratio to the draw: 8-bit sRGB,
PNG encoding, EXR half and float encoding, one H.264 frame (--video-crf default, the encoder's
lookahead filled first), the date overlay.  Sizes are of the encoded frame.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def median_ms(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1000.0 * statistics.median(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--resolution", default="1280x720")
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    w, h = (int(v) for v in args.resolution.lower().split("x"))
    import bpy  # noqa: F401
    from gluniverse_addon import registration
    from gluniverse_addon.draw import gpu_context
    from gluniverse_addon.draw import engine, hud as draw_hud
    from gluniverse_addon.render import exr, hud, png, srgb, video
    from gluniverse_addon.scene import build_scene
    registration.register()
    gpu_context.ensure()
    scene = build_scene("heliocentric")
    dg = scene.view_layers[0].depsgraph
    engine.render_pixels(scene, dg, w, h)
    rows = []
    draw_ms = median_ms(lambda: engine.render_pixels(scene, dg, w, h), args.repeat)
    px = engine.render_pixels(scene, dg, w, h)
    dither = srgb.blender_dither(w, h, 1.0)
    b8 = srgb.linear_to_srgb8(px, dither)
    rows.append(("draw + readback (the baseline)", draw_ms, None))
    rows.append(("linear -> 8-bit sRGB with dither", median_ms(lambda: srgb.linear_to_srgb8(px, dither), args.repeat), None))
    rows.append(("PNG encoding", median_ms(lambda: png.encode_png(b8), args.repeat), len(png.encode_png(b8))))
    for depth in (16, 32):
        rows.append((f"EXR encoding, {'half' if depth == 16 else 'float'}",
                     median_ms(lambda d=depth: exr.encode_exr(px, d), args.repeat), len(exr.encode_exr(px, depth))))
    lines = draw_hud.hud_lines(scene, 1, draw_hud.ITEMS)
    draw_hud.coverage(lines, w, h)
    rows.append(("date overlay (all items)", median_ms(lambda: hud.composite(px.copy(), lines), args.repeat), None))
    with tempfile.TemporaryDirectory() as tmp:
        movie = video.VideoFile(Path(tmp) / "bench.mp4", (w, h), 24, video.DEFAULT_CRF)
        for i in range(48):                                   # past x264's lookahead: frames come out
            movie.add(b8, i)
        n = 24
        t0 = time.perf_counter()
        for i in range(n):
            movie.add(b8, 48 + i)
        add_ms = 1000.0 * (time.perf_counter() - t0) / n
        movie.commit()
        size = os.path.getsize(Path(tmp) / "bench.mp4") / (48 + n)
    rows.append((f"H.264 frame (crf {video.DEFAULT_CRF}, the same picture)", add_ms, int(size)))
    print(f"| stage ({w} x {h}) | ms per frame | vs draw | bytes per frame |\n|---|---|---|---|")
    for name, ms, nbytes in rows:
        print(f"| {name} | {ms:.1f} | {ms / draw_ms:.2f} | {'' if nbytes is None else f'{nbytes:,}'} |")
    sys.stdout.flush()
    os._exit(0)                    # the bpy module's interpreter exit (see scripts/render.py's _finish)


if __name__ == "__main__":
    main()
