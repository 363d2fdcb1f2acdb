"""Render GL-Universe frames headless.

    python scripts/render.py --preset heliocentric --frames 1-4 --out renders
    blender --background --python scripts/render.py -- --preset solar_system --engine eevee

Writes DIR/frame_0001.png ...; each frame goes to a temporary name and is renamed, so an
interrupted run leaves no half-written frame and --skip-existing resumes it.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ENGINES = {"gl": "GL_UNIVERSE", "eevee": None, "cycles": "CYCLES", "workbench": "BLENDER_WORKBENCH"}
PRESETS = ("geocentric", "heliocentric", "solar_system")


def parse_frames(text):
    """'1-120', '7', '1,5,9-12' -> sorted list of frame numbers."""
    frames = set()
    for part in text.split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not m:
            raise argparse.ArgumentTypeError(f"--frames: {part!r} is not N, N-M or a comma list of them")
        a = int(m[1])
        b = int(m[2]) if m[2] else a
        if b < a:
            raise argparse.ArgumentTypeError(f"--frames: range {part!r} runs backwards")
        frames.update(range(a, b + 1))
    return sorted(frames)


def parse_resolution(text):
    m = re.fullmatch(r"(\d+)x(\d+)", text)
    if not m or not (1 <= int(m[1]) <= 16384 and 1 <= int(m[2]) <= 16384):
        raise argparse.ArgumentTypeError(f"--resolution: {text!r} must be WIDTHxHEIGHT, each 1-16384")
    return int(m[1]), int(m[2])


def parser():
    p = argparse.ArgumentParser(prog="render.py", description="Render GL-Universe frames headless.")
    p.add_argument("--preset", choices=PRESETS, default="heliocentric")
    p.add_argument("--date", default=None, help="UTC ISO 8601, e.g. 2024-04-08T18:17:00Z (solar_system)")
    p.add_argument("--frames", type=parse_frames, default=[1, 2, 3, 4], help="1-120, 7 or 1,5,9-12")
    p.add_argument("--resolution", type=parse_resolution, default=(1280, 720))
    p.add_argument("--engine", choices=sorted(ENGINES), default="gl")
    p.add_argument("--shading", choices=("blinn", "phong"), default="blinn")
    p.add_argument("--scale", choices=("classic", "compressed", "true"), default=None)
    p.add_argument("--days-per-frame", type=float, default=None)
    p.add_argument("--camera", default="default",
                   help="'default' (the preset's camera), 'top' (looking down on the ecliptic) "
                        "or the name of a body to frame and follow")
    p.add_argument("--no-textures", action="store_true", help="flat white textures")
    p.add_argument("--out", default="renders")
    p.add_argument("--skip-existing", action="store_true")
    return p


def _argv():
    argv = sys.argv[1:]
    if "--" in argv:                      # blender --background --python render.py -- ARGS
        argv = argv[argv.index("--") + 1:]
    elif argv and argv[0].endswith(".py"):
        argv = argv[1:]
    return argv


def _engine_id(bpy, name):
    if name != "eevee":
        return ENGINES[name]
    items = bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items.keys()
    return "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in items else "BLENDER_EEVEE"


def _top_view(scene):
    """Look straight down on the ecliptic from above, framing every body at the first frame."""
    import math
    from gluniverse_addon.scene import body_objects
    scene.frame_set(scene.frame_start)
    dg = scene.view_layers[0].depsgraph
    extent = max((ob.evaluated_get(dg).matrix_world.translation.length + max(ob.dimensions) / 2
                  for name, ob in body_objects(scene).items() if name != "Stars"), default=1.0)
    cam = scene.camera
    half_height = cam.data.angle_y / 2 if cam.data.sensor_fit == "VERTICAL" else cam.data.angle / 2
    cam.parent = None
    cam.location = (0.0, 0.0, 1.1 * extent / math.tan(half_height))
    cam.rotation_euler = (0.0, 0.0, 0.0)
    cam.data.clip_end = max(cam.data.clip_end, 4 * cam.location.z)


def _aim_camera(scene, body_name):
    from gluniverse_addon.scene import body_objects
    objs = body_objects(scene)
    if body_name not in objs:
        raise SystemExit(f"--camera: no body {body_name!r} in this scene (have: {', '.join(sorted(objs))})")
    import bpy
    result = bpy.ops.glu.focus_body(body=body_name)       # aims and follows, as in the add-on
    if result != {"FINISHED"}:
        raise SystemExit(f"--camera: could not focus {body_name}")


def main(argv=None):
    args = parser().parse_args(_argv() if argv is None else argv)
    if args.days_per_frame is not None and args.preset != "solar_system":
        parser().error("--days-per-frame: only the solar_system preset has a date")
    sys.path.insert(0, str(ROOT))
    import bpy
    from gluniverse_addon import gpu_context, registration
    from gluniverse_addon.scene import build_scene
    options = {"textures": not args.no_textures, "frame_start": min(args.frames),
               "frame_end": max(max(args.frames), min(args.frames) + 1)}
    for key, value in (("date", args.date), ("scale", args.scale), ("days_per_frame", args.days_per_frame)):
        if value is not None:
            options[key] = value
    try:
        registration.register()
        scene = build_scene(args.preset, **options)
    except ValueError as exc:
        print(f"render.py: {exc}", file=sys.stderr)
        return 2
    scene.gl_universe.shading_model = args.shading
    scene.render.engine = _engine_id(bpy, args.engine)
    scene.render.resolution_x, scene.render.resolution_y = args.resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.view_settings.view_transform = "Standard"
    if args.engine == "cycles":
        scene.cycles.samples = 16
    elif args.engine == "eevee":
        scene.eevee.taa_render_samples = 4
    window = bpy.context.window
    if window is not None:
        window.scene = scene
    if args.camera == "top":
        _top_view(scene)
    elif args.camera != "default":
        _aim_camera(scene, args.camera)
    if args.engine == "gl":
        gpu_context.ensure()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    started, done = time.perf_counter(), 0
    for frame in args.frames:
        final = out / f"frame_{frame:04d}.png"
        if args.skip_existing and final.exists():
            print(f"frame {frame:4d}: exists, skipped")
            continue
        t0 = time.perf_counter()
        scene.frame_set(frame)
        tmp = out / f".frame_{frame:04d}.tmp.png"
        try:
            bpy.ops.render.render(scene=scene.name)
            bpy.data.images["Render Result"].save_render(str(tmp), scene=scene)
            os.replace(tmp, final)
        finally:
            if tmp.exists():
                tmp.unlink()
        done += 1
        print(f"frame {frame:4d}: {final} ({time.perf_counter() - t0:.2f} s)", flush=True)
    total = time.perf_counter() - started
    print(f"rendered {done} frame(s) of {args.preset} with {args.engine} into {out} in {total:.1f} s")
    return 0


def _finish(code):
    """Exit with `code`.  As a bpy module, skip interpreter finalisation: the bpy modules of
    Blender 4.2 crash there once an operator class is registered (4.5 can hang), after every frame
    is already on disk.  Inside a Blender binary, Blender itself exits."""
    import bpy
    if not bpy.app.binary_path:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    if code:
        sys.exit(code)


if __name__ == "__main__":
    try:
        exit_code = main()
    except SystemExit as stop:          # argparse and explicit errors: keep their code and message
        exit_code = stop.code if isinstance(stop.code, int) else 1
        if not isinstance(stop.code, int) and stop.code is not None:
            print(stop.code, file=sys.stderr)
    _finish(exit_code)
