"""Everything about the flags that can be checked before Blender builds anything: UsageError naming
the flag (exit 2, one line)."""
import os
import re
from pathlib import Path

from ..core.constants import CLASSIC_PRESETS as CLASSIC
from . import arguments, join, video
from .errors import UsageError


def preset_bodies(preset):
    """Body names the preset builds (never 'Stars', the sky sphere), from the core tables."""
    if preset == "solar_system":
        from ..core import bodies
        return tuple(bodies.BODY_NAMES)
    from ..core import classic
    return tuple(n for n in classic.scene(preset) if n != "Stars")


def check_args(args):
    """Everything that can be checked without Blender; raises UsageError naming the flag."""
    classic = args.preset in CLASSIC
    for flag, value in (("--date", args.date), ("--days-per-frame", args.days_per_frame)):
        if value is not None and classic:
            raise UsageError(f"{flag}: the {args.preset} preset is the 2016 scene and has no date "
                             "(use --preset solar_system)")
    if args.eclipse is not None:
        if args.preset != "solar_system":
            raise UsageError(f"--eclipse: needs --preset solar_system (got {args.preset})")
        if args.date is not None:
            raise UsageError("--eclipse: sets the date itself; leave out --date")
        if args.camera != "default":
            raise UsageError("--eclipse: aims the camera at the shadow; leave out --camera")
        from ..scene import aims
        try:
            args.eclipse_found, args.date = aims.eclipse_date(args.eclipse, args.eclipse_kind)
        except ValueError as exc:
            raise UsageError(f"--eclipse: {re.sub(r'^(date|date_or_jd): ', '', str(exc))}") from None
    if args.date is not None:
        from ..core import timescale, ephemeris
        try:
            jd = timescale.iso_to_jd_tdb(args.date)
        except (ValueError, OverflowError) as exc:
            raise UsageError(f"--date: {re.sub(r'^date: ', '', str(exc))}") from None
        lo, hi = ephemeris.TABLE2_RANGE
        if not lo <= jd <= hi:
            raise UsageError(f"--date: {args.date!r} is outside 3000 BC - 3000 AD")
    names = preset_bodies(args.preset)
    camera = str(args.camera).strip()
    if camera.lower() in ("default", "top"):
        args.camera = camera.lower()
    else:
        from ..core import bodies
        try:
            args.camera = bodies.canonical(camera, field="--camera", names=names)
        except ValueError:
            raise UsageError(f"--camera: {camera!r} is not 'default', 'top' or a body of the {args.preset} "
                             f"preset ({', '.join(names)})") from None
    if args.join is None:                          # --join writes only the movie
        args.out = arguments.writable_dir("--out", args.out)
    check_output_args(args)


def check_output_args(args):
    """--hud, --video and --join: UsageError naming the flag."""
    if args.hud is not None:
        from ..draw import hud
        try:
            args.hud = hud.parse_items(args.hud)
        except ValueError as exc:
            raise UsageError(f"--hud: {exc}") from None
    if args.video is None:
        for flag in ("join", "video_crf"):
            if getattr(args, flag) is not None:
                raise UsageError(f"--{flag.replace('_', '-')}: needs --video PATH")
        return
    args.video = arguments.writable_file("--video", args.video)
    if args.video_crf is None:
        args.video_crf = video.DEFAULT_CRF
    size = args.resolution
    if args.join is not None:
        args.join_frames, size = join.frames_in(Path(os.path.abspath(os.path.expanduser(args.join))), args.format)
    video.check(args.video, args.video_codec, size)
    args.video_size = size


def check_gpu(args):
    """The gl engine: a GPU context exists and the frame fits its largest texture."""
    from ..draw import gpu_context
    gpu_context.ensure()
    import gpu
    limit = int(gpu.capabilities.max_texture_size_get())
    w, h = args.resolution
    if w > limit or h > limit:
        raise UsageError(f"--resolution: {w}x{h} exceeds this GPU's maximum texture size {limit}")
