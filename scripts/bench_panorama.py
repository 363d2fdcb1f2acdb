"""A dome master against a perspective frame of the same size, in one run.

    .venv/bin/python scripts/bench_panorama.py [--size 4096] [--repeats 3] [--samples 4] [--memory 8192]

Builds the solar_system scene (textures, orbits, labels and markers on) and renders, alternately, a
SIZE x SIZE perspective frame (the default camera, 40 degrees) and a SIZE x SIZE 180 degree equidistant
fisheye from the same camera through draw.engine.render_pixels (draw, resample and readback included);
prints the best time of each, their ratio, the fisheye's faces, and for --memory N the GPU memory an
N x N dome master holds at its peak (draw.panorama.face_memory_bytes) and this process's peak resident
memory over one such render (llvmpipe keeps GPU buffers in host memory).
"""
import argparse
import math
import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def _best(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=4096)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--memory", type=int, default=0, help="also render an N x N dome master once for its memory")
    args = ap.parse_args()
    import bpy  # noqa: F401  (gpu needs it)
    from gluniverse_addon import registration
    from gluniverse_addon.draw import gpu_context
    from gluniverse_addon.core import panorama as core
    from gluniverse_addon.draw import engine, panorama
    from gluniverse_addon.scene import build_scene, camera
    registration.register()
    gpu_context.ensure()
    scene = build_scene("solar_system", date="2024-04-08T18:17:00Z")
    g = scene.gl_universe
    g.show_orbits = g.show_labels = g.show_markers = True
    dg = scene.view_layers[0].depsgraph
    n = args.size

    def frame(projection, size=n):
        camera.set_projection(scene.camera, projection, fov=180.0)
        dg.update()
        return engine.render_pixels(scene, dg, size, size, samples=args.samples)

    frame("perspective")                       # warm: shaders, batches, textures
    frame("fisheye")
    persp, fish = [], []
    for _ in range(args.repeats):
        persp.append(_best(lambda: frame("perspective"), 1))
        fish.append(_best(lambda: frame("fisheye"), 1))
    tp, tf = min(persp), min(fish)
    faces = core.plan(core.Lens("FISHEYE_EQUIDISTANT", math.pi), n, n)
    texels = sum(w * h for w, h in (f.size for f in faces))
    print(f"| {n} x {n}, {args.samples} AA samples | perspective {1000 * tp:.0f} ms | dome master {1000 * tf:.0f} ms "
          f"| ratio {tf / tp:.2f} | {len(faces)} faces, {texels / 1e6:.1f} M texels = {texels / n / n:.2f} x the "
          f"frame's pixels |")
    if args.memory:
        m = args.memory
        lens = core.Lens("FISHEYE_EQUIDISTANT", math.pi)
        estimate = panorama.face_memory_bytes(lens, m, m, args.samples)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        t = time.perf_counter()
        frame("fisheye", m)
        took = time.perf_counter() - t
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        print(f"| {m} x {m} dome master | {took:.1f} s | GPU buffers at the peak {estimate / 2 ** 30:.2f} GiB "
              f"| process peak resident {peak / 2 ** 20:.2f} GiB (was {before / 2 ** 20:.2f} GiB) |")


if __name__ == "__main__":
    main()
