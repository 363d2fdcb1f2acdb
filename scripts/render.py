"""Render GL-Universe frames headless: parse the flags, then run gluniverse_addon.render.

    python scripts/render.py --preset heliocentric --frames 1-4 --out renders
    python scripts/render.py --preset solar_system --frames 1-240 --hud --video renders/year.mp4
    python scripts/render.py --join renders --video renders/whole.mp4        # farm chunks into one movie
    blender --background --python scripts/render.py -- --preset solar_system --engine eevee

Writes DIR/frame_0001.png (or .exr) ...  A frame is written completely or not at all: it goes to an
exclusive temporary file in DIR (.frame_0001.<host>-<pid>-<random>.tmp) that is synced, checked
and renamed, so parallel runs into one DIR never collide and --skip-existing resumes any stop; a
movie is published the same way, once it holds every frame.
Exit status: 0 done, 1 a frame could not be rendered or written, 2 a bad argument (one line on
stderr, checked before anything is built), 130 Ctrl-C, 143 SIGTERM.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import sys
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from gluniverse_addon.core.constants import MAX_FRAME, PRESETS  # noqa: E402
from gluniverse_addon.core.panorama import PROJECTIONS  # noqa: E402
from gluniverse_addon.draw import hud  # noqa: E402
from gluniverse_addon.render import frame_loop, join, scene_setup, video  # noqa: E402
from gluniverse_addon.render import checks  # noqa: E402
from gluniverse_addon.render.checks import check_gpu  # noqa: E402,F401  (tests call it)
from gluniverse_addon.render.arguments import number, parse_frames, parse_resolution  # noqa: E402
from gluniverse_addon.render.errors import FrameError, Interrupted, RunError, UsageError  # noqa: E402
from gluniverse_addon.render.progress import Progress  # noqa: E402
from gluniverse_addon.render.signals import StopFlag  # noqa: E402
from gluniverse_addon.render.srgb import blender_dither, linear_to_srgb8  # noqa: E402,F401  (tests call these)

from gluniverse_addon.core.options import (  # noqa: E402
    DEFAULT_DATE, DEFAULT_FPS, MAX_DAYS_PER_FRAME, MIN_DAYS_PER_FRAME)


# ---------------------------------------------------------------- flags (one function per group)

DEFAULT_RESOLUTIONS = {"fisheye": (1024, 1024), "equisolid": (1024, 1024), "equirect": (2048, 1024)}


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: {message}\n")


class _Help(argparse.ArgumentDefaultsHelpFormatter):
    """Show '(default: X)' except where the default is 'unset' (the help text says it then)."""

    def _get_help_string(self, action):
        if action.default in (None, False) or action.default is argparse.SUPPRESS:
            return action.help
        return super()._get_help_string(action)


def scene_flags(p):
    p.add_argument("--preset", choices=PRESETS, default="heliocentric", help="which scene to build")
    p.add_argument("--date", default=None,
                   help=f"UTC ISO 8601 date shown at --date-frame, e.g. {DEFAULT_DATE} "
                        f"(solar_system only; default: {DEFAULT_DATE})")
    p.add_argument("--date-frame", type=number(int, -MAX_FRAME, MAX_FRAME), default=1,
                   help="the frame that shows --date, whatever --frames says (renders of parts of "
                        "a range then match the whole)")
    p.add_argument("--eclipse", default=None, metavar="DATE",
                   help="solar_system at the greatest eclipse nearest DATE (UTC, ISO 8601) at --date-frame, the "
                        "camera on the shadow (replaces --date)")
    p.add_argument("--eclipse-kind", choices=("solar", "lunar"), default="solar",
                   help="with --eclipse: the Moon's shadow on the Earth or the Earth's on the Moon")
    p.add_argument("--frames", type=parse_frames, default="1-4", help="N, N-M or a comma list: 1-120, 7, 1,5,9-12")
    p.add_argument("--resolution", type=parse_resolution, default=None,
                   help="WIDTHxHEIGHT in pixels (default: 1280x720); fisheye and equisolid 1024x1024, "
                        "equirect 2048x1024")
    p.add_argument("--scale", choices=("classic", "compressed", "true"), default=None,
                   help="distances and sizes (default: classic for the 2016 presets, compressed for solar_system)")
    p.add_argument("--days-per-frame", type=number(float, MIN_DAYS_PER_FRAME, MAX_DAYS_PER_FRAME), default=None,
                   help=f"simulated days per frame, {MIN_DAYS_PER_FRAME:.3g}-{MAX_DAYS_PER_FRAME:g} "
                        "(solar_system only; default: 1)")
    p.add_argument("--fps", type=number(int, 1, 240), default=None,
                   help=f"frames per second of the scene and the movie, 1-240 (default: {DEFAULT_FPS})")
    p.add_argument("--camera", default="default",
                   help="'default' (the preset's camera), 'top' (looking down on the ecliptic) "
                        "or the name of a body to frame and follow, in any case")
    p.add_argument("--no-textures", action="store_true", help="flat white textures")


def drawing_flags(p):
    p.add_argument("--engine", choices=sorted(scene_setup.ENGINES), default="gl",
                   help="gl: GL-Universe's own lighting (fast path); the others render through Blender")
    p.add_argument("--shading", choices=("blinn", "phong"), default="blinn", help="specular model (gl engine)")
    p.add_argument("--orbits", action="store_true", help="draw the orbits (gl engine)")
    p.add_argument("--labels", action="store_true", help="draw body labels (gl engine)")
    p.add_argument("--markers", action="store_true", help="draw markers for bodies too small to see (gl engine)")
    p.add_argument("--samples", type=number(int, 1, 64), default=None,
                   help="antialiasing samples per pixel, 1-64 (default: the engine's own setting)")
    p.add_argument("--star-brightness", type=number(float, 0.0, 1e6, open_low=True), default=None,
                   help="star brightness factor, > 0 (default: the scene's)")
    p.add_argument("--limiting-magnitude", type=number(float, -2.0, 12.0), default=None,
                   help="faintest star drawn, -2 to 12 (default: the scene's)")
    p.add_argument("--exposure", type=number(float, -24.0, 24.0), default=None, metavar="EV",
                   help="exposure in stops, -24 to 24: a pixel is 2^EV x I/F x (1 AU / r)^2 (physical photometry, "
                        "solar_system; default: the scene's, -2)")
    p.add_argument("--auto-exposure", action="store_true",
                   help="meter the brightest lit body in view (--exposure then shifts the metered value)")
    p.add_argument("--hud", nargs="?", const=hud.DEFAULT_ITEMS, default=None, metavar="ITEMS",
                   help=f"an overlay bottom left, any engine: a comma list of {', '.join(hud.ITEMS)} "
                        f"(date and time in UTC; alone: {hud.DEFAULT_ITEMS})")


def output_flags(p):
    p.add_argument("--out", default="renders", help="output directory (created if missing)")
    p.add_argument("--format", choices=("png", "exr"), default="png",
                   help="png: 8-bit sRGB; exr: linear light RGBA, no view transform")
    p.add_argument("--exr-depth", type=int, choices=(16, 32), default=16, help="EXR bits per channel (float)")
    p.add_argument("--skip-existing", action="store_true",
                   help="keep final frames that decode as complete PNGs (EXRs) of this resolution")
    p.add_argument("--video", default=None, metavar="PATH",
                   help=f"also write the frames as one H.264 movie ({', '.join(video.CONTAINERS)}), at --fps")
    p.add_argument("--video-crf", type=number(int, 0, 51), default=None,
                   help=f"H.264 quality, 0 (best) to 51 (default: {video.DEFAULT_CRF}, visually lossless)")
    p.add_argument("--video-codec", choices=sorted(video.CODECS), default="h264", help="the movie's codec")
    p.add_argument("--join", default=None, metavar="DIR",
                   help="render nothing: make --video from the frame files already in DIR (farm chunks)")
    p.add_argument("--quiet", action="store_true", help="print only errors")


def projection_flags(p):
    p.add_argument("--projection", choices=PROJECTIONS, default="perspective",
                   help="the camera's projection (gl and cycles engines): a dome master is fisheye at --fov 180")
    p.add_argument("--fov", type=number(float, 10.0, 360.0), default=180.0,
                   help="field of view of fisheye and equisolid, in degrees")
    p.add_argument("--tilt", type=number(float, -90.0, 90.0), default=0.0,
                   help="dome tilt in degrees: the camera pitched up, its aim that far below the image centre")


def check_projection(args):
    """--projection against the engine, and the resolution it defaults to (before check_args reads it)."""
    if args.projection != "perspective" and args.engine in ("eevee", "workbench"):
        raise UsageError(f"--projection: {args.engine} draws only perspective and orthographic cameras "
                         f"(use --engine gl or cycles for {args.projection})")
    if args.resolution is None:
        args.resolution = DEFAULT_RESOLUTIONS.get(args.projection, (1280, 720))


def check_args(args):
    """Every flag checked before anything is built or written (UsageError naming the flag)."""
    check_projection(args)
    checks.check_args(args)


def set_projection(scene, args):
    """--projection, --fov, --tilt onto the aimed camera (gluniverse_addon.scene.camera)."""
    from gluniverse_addon.scene import camera
    try:
        camera.set_projection(scene.camera, args.projection, fov=args.fov, tilt=args.tilt, resolution=args.resolution)
    except ValueError as exc:
        raise UsageError(f"--{exc}") from None


FLAG_GROUPS = [scene_flags, drawing_flags, output_flags, projection_flags]   # a new group of flags: append its function


def parser():
    p = _Parser(prog="render.py", description="Render GL-Universe frames headless.", formatter_class=_Help)
    for group in FLAG_GROUPS:
        group(p)
    return p


def _argv():
    argv = sys.argv[1:]
    if "--" in argv:                      # blender --background --python render.py -- ARGS
        argv = argv[argv.index("--") + 1:]
    elif argv and argv[0].endswith(".py"):
        argv = argv[1:]
    return argv


# ---------------------------------------------------------------- camera aims

def aim_camera(scene, args, progress):
    """--eclipse, --camera top or --camera BODY through scene.aims, which replans the keys the view needs."""
    from gluniverse_addon.scene import aims
    replanned = []
    if getattr(args, "eclipse_found", None) is not None:
        _, replanned = aims.eclipse(scene, args.eclipse_found)
        progress.say(f"greatest {args.eclipse_kind} eclipse: {args.date} (frame {args.date_frame})")
    elif args.camera == "top":
        replanned = aims.top(scene, args.date_frame)
    elif args.camera != "default":
        try:
            # aims and follows, as in the add-on; the body's exposure unless --exposure gave one
            replanned = aims.focus(scene, args.camera, exposure=args.exposure is None)
        except ValueError as exc:
            raise UsageError(f"--camera: {exc}") from None
        ev = aims.focus_exposure(scene, args.camera) if args.exposure is None else None
        if ev is not None:
            progress.say(f"exposure {ev:+.2f} EV for {args.camera} (a full disc as bright as a full Earth's)")
    if replanned:
        progress.say(f"replanned the keys of {', '.join(replanned)} for this view")


def setup_scene(bpy, args, progress=None):
    """The scene of this run, built, set up and with its camera aimed."""
    scene = scene_setup.setup_scene(bpy, args)
    aim_camera(scene, args, progress or Progress(0, quiet=True))
    set_projection(scene, args)
    return scene


# ---------------------------------------------------------------- the run

def _movie(args, fps):
    if args.video is None:
        return None
    from gluniverse_addon.render import frame_files
    try:
        args.video.parent.mkdir(parents=True, exist_ok=True)
        frame_files.remove_stale_temps(args.video.parent)
        return video.VideoFile(args.video, args.video_size, fps, args.video_crf, args.video_codec)
    except Exception as exc:
        raise RunError(f"could not start the video {args.video}: {exc}") from None


def _publish(movie, args, fps, progress):
    movie.commit()
    progress.say(f"video: {args.video} ({movie.frames} frames, {fps:g} fps, {args.video_codec} "
                 f"crf {args.video_crf})")


def run_join(args, stop, progress):
    """--join DIR --video PATH."""
    fps = args.fps or DEFAULT_FPS
    movie = _movie(args, fps)
    try:
        join.join(args.join_frames, args.video_size, movie, progress, stop)
    except BaseException:
        movie.discard()
        raise
    _publish(movie, args, fps, progress)
    progress.summary(f"joined into {args.video}")


def run_render(args, stop, progress):
    import bpy
    from gluniverse_addon import registration
    registration.register()
    if args.engine == "gl" or args.hud:
        try:
            check_gpu(args)
        except RuntimeError as exc:
            raise RunError(str(exc)) from None
    progress.say(f"building {args.preset} for {len(args.frames)} frame(s) {args.frames!r}, camera {args.camera}")
    scene = setup_scene(bpy, args, progress)
    fps = scene.render.fps / scene.render.fps_base
    movie = _movie(args, fps)
    progress.started = time.perf_counter()
    try:
        stages = frame_loop.render_frames(bpy, scene, args, stop, progress, movie, args.hud)
    except BaseException:
        if movie is not None:
            movie.discard()
        raise
    if movie is not None:
        _publish(movie, args, fps, progress)
    progress.summary(f"of {args.preset} with {args.engine} into {args.out}")
    done = progress.rendered
    if args.engine == "gl" and done:
        ms = {k: 1000.0 * v / done for k, v in stages.items()}
        serial = sum(ms.values())
        progress.say(f"per frame: draw+readback {ms['draw']:.1f} ms, sRGB {ms['srgb']:.1f} ms, {args.format.upper()} "
                     f"encode {ms['encode']:.1f} ms, write+sync {ms['write']:.1f} ms (encode and write overlap the "
                     f"next draw); one after the other: {serial:.1f} ms = {1000.0 / serial:.2f} frames/s")


def main(argv=None):
    """Run the command line; returns the exit status (prints errors as one line)."""
    stop = StopFlag().install()
    try:
        args = parser().parse_args(_argv() if argv is None else argv)
        check_args(args)
        stop.check(args.frames.first)
        if args.join is not None:
            progress = Progress(len(args.join_frames), args.quiet)
            run_join(args, stop, progress)
        else:
            progress = Progress(len(args.frames), args.quiet)
            run_render(args, stop, progress)
    except UsageError as exc:
        print(f"render.py: {exc}", file=sys.stderr)
        return 2
    except (FrameError, RunError) as exc:
        print(f"render.py: {exc}", file=sys.stderr)
        return 1
    except Interrupted as exc:
        what = "interrupted" if exc.signum == signal.SIGINT else f"stopped by signal {exc.signum}"
        print(f"render.py: {what} at frame {exc.frame}", file=sys.stderr)
        return 128 + exc.signum
    finally:
        stop.restore()
    return 0


def _remove_blender_tempdir():
    """Blender purges bpy.app.tempdir (/tmp/blender_XXXX) on a normal exit only: do it ourselves."""
    bpy = sys.modules.get("bpy")
    if bpy is None:
        return
    tmp = os.path.normpath(bpy.app.tempdir or "")
    if re.fullmatch(r"blender_\w+", os.path.basename(tmp)) and os.path.isdir(tmp) and not os.path.islink(tmp):
        shutil.rmtree(tmp, ignore_errors=True)


def _finish(code):
    """Exit with `code`.  As a bpy module, skip interpreter finalisation: the bpy modules of
    Blender 4.2 crash there once an operator class is registered (4.5 can hang), after every frame
    is already on disk.  Inside a Blender binary, Blender itself exits."""
    sys.stdout.flush()
    sys.stderr.flush()
    bpy = sys.modules.get("bpy")
    if bpy is None:
        sys.exit(code)
    if not bpy.app.binary_path:
        _remove_blender_tempdir()
        os._exit(code)
    if code:
        _remove_blender_tempdir()
        sys.exit(code)


if __name__ == "__main__":
    try:
        exit_code = main()
    except SystemExit as stop:          # argparse (--help, errors): keep its code
        exit_code = stop.code if isinstance(stop.code, int) else 1
        if not isinstance(stop.code, int) and stop.code is not None:
            print(stop.code, file=sys.stderr)
    except BaseException:               # a bug: show it, then exit like any other run
        import traceback
        traceback.print_exc()
        exit_code = 1
    _finish(exit_code)
