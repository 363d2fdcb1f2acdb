"""Render GL-Universe frames headless.

    python scripts/render.py --preset heliocentric --frames 1-4 --out renders
    blender --background --python scripts/render.py -- --preset solar_system --engine eevee

Writes DIR/frame_0001.png ...  A frame is written completely or not at all: it goes to an
exclusive temporary file in DIR (.frame_0001.<host>-<pid>-<random>.tmp) that is synced, checked
and renamed, so parallel runs into one DIR never collide and --skip-existing resumes any stop.
Exit status: 0 done, 1 a frame could not be rendered or written, 2 a bad argument (one line on
stderr, checked before anything is built), 130 Ctrl-C, 143 SIGTERM.
"""
from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import signal
import socket
import stat
import struct
import sys
import tempfile
import threading
import time
import zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from gluniverse_addon.core.constants import CLASSIC_PRESETS as CLASSIC, MAX_FRAME, PRESETS  # noqa: E402
from gluniverse_addon.core.options import DEFAULT_DATE, MAX_DAYS_PER_FRAME, MIN_DAYS_PER_FRAME  # noqa: E402

ENGINES = {"gl": "GL_UNIVERSE", "eevee": None, "cycles": "CYCLES", "workbench": "BLENDER_WORKBENCH"}
MAX_RESOLUTION = 65536                         # Blender's resolution_x/_y limit
STALE_AGE_S = 3600.0                           # a temp file this old belongs to no live write
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SKY_FLAGS = (("orbits", "show_orbits"), ("labels", "show_labels"), ("markers", "show_markers"),
             ("samples", "aa_samples"), ("star_brightness", "star_brightness"),
             ("limiting_magnitude", "limiting_magnitude"), ("exposure", "exposure"), ("auto_exposure", "auto_exposure"))


class UsageError(Exception):
    """A bad argument: exit 2 with one line."""


class FrameError(Exception):
    """A frame that could not be rendered or written: exit 1."""

    def __init__(self, frame, message):
        super().__init__(f"frame {frame}: {message}")
        self.frame = frame


class Interrupted(Exception):
    def __init__(self, frame, signum):
        super().__init__(frame, signum)
        self.frame, self.signum = frame, signum


# ---------------------------------------------------------------- arguments

class Frames:
    """A sorted set of frame numbers held as merged inclusive ranges: '1-1000000' costs nothing."""

    def __init__(self, ranges):
        merged = []
        for a, b in sorted(ranges):
            if merged and a <= merged[-1][1] + 1:
                merged[-1][1] = max(merged[-1][1], b)
            else:
                merged.append([a, b])
        self.ranges = [tuple(r) for r in merged]

    def __iter__(self):
        for a, b in self.ranges:
            yield from range(a, b + 1)

    def __len__(self):
        return sum(b - a + 1 for a, b in self.ranges)

    def __contains__(self, frame):
        return any(a <= frame <= b for a, b in self.ranges)

    @property
    def first(self):
        return self.ranges[0][0]

    @property
    def last(self):
        return self.ranges[-1][1]

    def __repr__(self):
        return ",".join(str(a) if a == b else f"{a}-{b}" for a, b in self.ranges)


def parse_frames(text):
    """'1-120', '7', '1,5,9-12' -> Frames (each frame in 0..1048574; no range is expanded)."""
    ranges = []
    for part in str(text).split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not m:
            raise argparse.ArgumentTypeError(f"{part!r} is not N, N-M or a comma list of them")
        if len(m[1]) > 7 or (m[2] and len(m[2]) > 7):
            raise argparse.ArgumentTypeError(f"{part.strip()!r} runs past Blender's last frame {MAX_FRAME}")
        a = int(m[1])
        b = int(m[2]) if m[2] else a
        if b < a:
            raise argparse.ArgumentTypeError(f"range {part.strip()!r} runs backwards")
        if b > MAX_FRAME:
            raise argparse.ArgumentTypeError(f"{part.strip()!r} runs past Blender's last frame {MAX_FRAME}")
        ranges.append((a, b))
    frames = Frames(ranges)
    if frames.first >= MAX_FRAME:
        raise argparse.ArgumentTypeError(f"the first frame must be at most {MAX_FRAME - 1}")
    return frames


def parse_resolution(text):
    m = re.fullmatch(r"\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*", str(text))
    if not m or not (1 <= int(m[1]) <= MAX_RESOLUTION and 1 <= int(m[2]) <= MAX_RESOLUTION):
        raise argparse.ArgumentTypeError(f"{text!r} must be WIDTHxHEIGHT, each 1-{MAX_RESOLUTION}")
    return int(m[1]), int(m[2])


def _number(kind, lo=None, hi=None, open_low=False):
    """An argparse type: a finite int/float in [lo, hi] (or (lo, hi])."""
    def convert(text):
        try:
            x = kind(text)
        except (TypeError, ValueError):
            x = None
        low_ok = x is not None and (lo is None or (x > lo if open_low else x >= lo))
        if x is None or not math.isfinite(x) or not low_ok or (hi is not None and x > hi):
            lo_s = "-inf" if lo is None else f"{lo:g}"
            hi_s = "inf" if hi is None else f"{hi:g}"
            what = "a whole number" if kind is int else "a finite number"
            raise argparse.ArgumentTypeError(
                f"must be {what} in {'(' if open_low else '['}{lo_s}, {hi_s}], got {text!r}")
        return x
    convert.__name__ = kind.__name__
    return convert


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: {message}\n")


class _Help(argparse.ArgumentDefaultsHelpFormatter):
    """Show '(default: X)' except where the default is 'unset' (the help text says it then)."""

    def _get_help_string(self, action):
        if action.default in (None, False) or action.default is argparse.SUPPRESS:
            return action.help
        return super()._get_help_string(action)


def parser():
    p = _Parser(prog="render.py", description="Render GL-Universe frames headless.", formatter_class=_Help)
    p.add_argument("--preset", choices=PRESETS, default="heliocentric", help="which scene to build")
    p.add_argument("--date", default=None,
                   help=f"UTC ISO 8601 date shown at --date-frame, e.g. {DEFAULT_DATE} "
                        f"(solar_system only; default: {DEFAULT_DATE})")
    p.add_argument("--date-frame", type=_number(int, -MAX_FRAME, MAX_FRAME), default=1,
                   help="the frame that shows --date, whatever --frames says (renders of parts of "
                        "a range then match the whole)")
    p.add_argument("--eclipse", default=None, metavar="DATE",
                   help="solar_system at the greatest eclipse nearest DATE (UTC, ISO 8601) at --date-frame, the "
                        "camera on the shadow (replaces --date)")
    p.add_argument("--eclipse-kind", choices=("solar", "lunar"), default="solar",
                   help="with --eclipse: the Moon's shadow on the Earth or the Earth's on the Moon")
    p.add_argument("--frames", type=parse_frames, default="1-4", help="N, N-M or a comma list: 1-120, 7, 1,5,9-12")
    p.add_argument("--resolution", type=parse_resolution, default="1280x720", help="WIDTHxHEIGHT in pixels")
    p.add_argument("--engine", choices=sorted(ENGINES), default="gl",
                   help="gl: GL-Universe's own lighting (fast path); the others render through Blender")
    p.add_argument("--shading", choices=("blinn", "phong"), default="blinn", help="specular model (gl engine)")
    p.add_argument("--scale", choices=("classic", "compressed", "true"), default=None,
                   help="distances and sizes (default: classic for the 2016 presets, compressed for solar_system)")
    p.add_argument("--days-per-frame", type=_number(float, MIN_DAYS_PER_FRAME, MAX_DAYS_PER_FRAME), default=None,
                   help=f"simulated days per frame, {MIN_DAYS_PER_FRAME:.3g}-{MAX_DAYS_PER_FRAME:g} "
                        "(solar_system only; default: 1)")
    p.add_argument("--camera", default="default",
                   help="'default' (the preset's camera), 'top' (looking down on the ecliptic) "
                        "or the name of a body to frame and follow, in any case")
    p.add_argument("--no-textures", action="store_true", help="flat white textures")
    p.add_argument("--orbits", action="store_true", help="draw the orbits (gl engine)")
    p.add_argument("--labels", action="store_true", help="draw body labels (gl engine)")
    p.add_argument("--markers", action="store_true", help="draw markers for bodies too small to see (gl engine)")
    p.add_argument("--samples", type=_number(int, 1, 64), default=None,
                   help="antialiasing samples per pixel, 1-64 (default: the engine's own setting)")
    p.add_argument("--star-brightness", type=_number(float, 0.0, 1e6, open_low=True), default=None,
                   help="star brightness factor, > 0 (default: the scene's)")
    p.add_argument("--limiting-magnitude", type=_number(float, -2.0, 12.0), default=None,
                   help="faintest star drawn, -2 to 12 (default: the scene's)")
    p.add_argument("--exposure", type=_number(float, -24.0, 24.0), default=None, metavar="EV",
                   help="exposure in stops, -24 to 24: a pixel is 2^EV x I/F x (1 AU / r)^2 (physical photometry, "
                        "solar_system; default: the scene's, -2)")
    p.add_argument("--auto-exposure", action="store_true",
                   help="meter the brightest lit body in view (--exposure then shifts the metered value)")
    p.add_argument("--out", default="renders", help="output directory (created if missing)")
    p.add_argument("--skip-existing", action="store_true",
                   help="keep final frames that decode as complete PNGs of this resolution")
    return p


def _argv():
    argv = sys.argv[1:]
    if "--" in argv:                      # blender --background --python render.py -- ARGS
        argv = argv[argv.index("--") + 1:]
    elif argv and argv[0].endswith(".py"):
        argv = argv[1:]
    return argv


def preset_bodies(preset):
    """Body names the preset builds (never 'Stars', the sky sphere), from the core tables."""
    if preset == "solar_system":
        from gluniverse_addon.core import bodies
        return tuple(bodies.BODY_NAMES)
    from gluniverse_addon.core import classic
    return tuple(n for n in classic.scene(preset) if n != "Stars")


def check_out_dir(text):
    """The absolute output directory, or UsageError: it must be (or be creatable as) a directory
    we can create files in; probed by creating and deleting a temporary file."""
    if not str(text).strip():
        raise UsageError("--out: must name a directory, got ''")
    path = Path(os.path.abspath(os.path.expanduser(text)))
    probe = path
    while not os.path.lexists(probe):
        probe = probe.parent
    if not probe.is_dir():
        what = "the output directory" if probe == path else f"{path}'s parent"
        raise UsageError(f"--out: {probe} ({what}) exists and is not a directory")
    try:
        fd, name = tempfile.mkstemp(prefix=".render-probe-", dir=probe)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise UsageError(f"--out: cannot create files in {probe}: {exc.strerror or exc}") from None
    return path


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
        from gluniverse_addon.scene import eclipse_view
        try:
            args.eclipse_found, args.date = eclipse_view.eclipse_date(args.eclipse, args.eclipse_kind)
        except ValueError as exc:
            raise UsageError(f"--eclipse: {re.sub(r'^(date|date_or_jd): ', '', str(exc))}") from None
    if args.date is not None:
        from gluniverse_addon.core import timescale, ephemeris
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
        from gluniverse_addon.core import bodies
        try:
            args.camera = bodies.canonical(camera, field="--camera", names=names)
        except ValueError:
            raise UsageError(f"--camera: {camera!r} is not 'default', 'top' or a body of the {args.preset} "
                             f"preset ({', '.join(names)})") from None
    args.out = check_out_dir(args.out)


def check_gpu(args):
    """The gl engine: a GPU context exists and the frame fits its largest texture."""
    from gluniverse_addon.draw import gpu_context
    gpu_context.ensure()
    import gpu
    limit = int(gpu.capabilities.max_texture_size_get())
    w, h = args.resolution
    if w > limit or h > limit:
        raise UsageError(f"--resolution: {w}x{h} exceeds this GPU's maximum texture size {limit}")


# ---------------------------------------------------------------- PNG bytes

def blender_dither(width, height, intensity):
    """Blender's float-to-byte dither for a width x height frame, in 8-bit levels, rows top-down,
    shape (h, w, 4) with 0 on alpha; None when intensity is 0.

    What imbuf adds before rounding (float_to_byte_dither_v4): a triangle-distributed value in
    [-1, 1) from the iqint3 hash of the integer pixel position (Jarzynski & Olano, "Hash Functions
    for GPU Rendering", JCGT 9(3), 2020), times 0.0033 times scene.render.dither_intensity.
    Checked against save_render in tests/test_render_cli_pixels.py.
    """
    if not intensity:
        return None
    y, x = np.mgrid[0:height, 0:width].astype(np.uint32)          # y = 0 is the bottom row in imbuf
    k = np.uint32(1103515245)
    with np.errstate(over="ignore"):
        qx = k * ((x >> np.uint32(1)) ^ y)
        qy = k * ((y >> np.uint32(1)) ^ x)
        n = k * (qx ^ (qy >> np.uint32(3)))
    v = n.astype(np.float32) * np.float32(2.0 / 4294967295.0) - np.float32(1.0)
    tri = np.sign(v) * (np.float32(1.0) - np.sqrt(np.float32(1.0) - np.abs(v)))
    out = np.zeros((height, width, 4), np.float32)
    out[..., :3] = (tri[::-1] * np.float32(0.0033 * 255.0 * intensity))[..., None]
    return out


_SRGB_T = np.float32(0.0031308)                                  # where the sRGB curve turns linear
_SRGB_B_T = np.power(_SRGB_T, np.float32(1.0 / 2.4)) * np.float32(1.055 * 255.0)


def linear_to_srgb8(px, dither=None, scratch=None):
    """Linear float RGBA (h, w, 4), row 0 at the bottom -> 8-bit sRGB (h, w, 4), row 0 at the top.

    The piecewise sRGB curve (IEC 61966-2-1) that Blender's Standard view transform applies,
    clamped to [0, 1] (NaN -> 0), plus `dither` (blender_dither()), rounded half up and clamped
    like Blender's float-to-byte conversion; alpha stays linear.  Branch-free in float32:
    f(x) = 12.92 min(x, t) + (1.055 max(x, t)^(1/2.4) - 0.055) - f(t), both pieces meeting at t.
    `scratch`: two float32 arrays of px's shape to reuse between frames.
    """
    x, lin = scratch if scratch is not None else (np.empty(px.shape, np.float32), np.empty(px.shape, np.float32))
    np.fmax(px[::-1], np.float32(0.0), out=x)       # fmax maps NaN to 0
    np.minimum(x, np.float32(1.0), out=x)
    alpha = x[..., 3] * np.float32(255.0) + np.float32(0.5)
    np.minimum(x, _SRGB_T, out=lin)
    lin *= np.float32(12.92 * 255.0)
    np.maximum(x, _SRGB_T, out=x)
    np.power(x, np.float32(1.0 / 2.4), out=x)
    x *= np.float32(1.055 * 255.0)
    x += lin
    x += np.float32(0.5) - _SRGB_B_T
    if dither is not None:
        x += dither
        np.maximum(x, np.float32(0.0), out=x)
        np.minimum(x, np.float32(255.5), out=x)
    x[..., 3] = alpha
    return x.astype(np.uint8)                       # truncation: floor(255 v + 0.5)


def _chunk(kind, data):
    """One PNG chunk as a list of byte strings (length, type, data, CRC of type and data)."""
    return [struct.pack(">I", len(data)), kind, data, struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)))]


def encode_png(pixels, level=1):
    """PNG bytes of 8-bit (h, w, 3|4) pixels, row 0 at the top: NumPy for the 'Up' filter, zlib.

    Needs no Pillow (so it also runs inside a Blender binary); at 1280x720 RGBA and zlib level 1
    it measured 30 ms against Pillow's 54 ms (adaptive filters) for files 0.4 % larger.
    """
    h, w, c = pixels.shape
    rows = pixels.reshape(h, w * c)
    raw = np.empty((h, 1 + w * c), dtype=np.uint8)
    raw[:, 0] = 2                                        # filter type 2: Up
    raw[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=raw[1:, 1:])    # mod 256 in uint8
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6 if c == 4 else 2, 0, 0, 0)
    idat = zlib.compress(memoryview(raw).cast("B"), level)
    return b"".join([PNG_SIGNATURE, *_chunk(b"IHDR", ihdr), *_chunk(b"IDAT", idat), *_chunk(b"IEND", b"")])


def png_problem(path, size=None):
    """None if `path` is a regular file holding one complete PNG (of `size` = (w, h) if given),
    else why not.  Checks every chunk CRC, IHDR, the whole zlib stream and IEND; needs no Pillow."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except FileNotFoundError:
        return "missing"
    except OSError as exc:
        return f"unreadable ({exc.strerror})"
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return "not a regular file"
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read()
    except OSError as exc:
        return f"unreadable ({exc.strerror})"
    finally:
        os.close(fd)
    if not data.startswith(PNG_SIGNATURE):
        return "not a PNG"
    pos, ihdr, idat, ended = len(PNG_SIGNATURE), None, [], False
    while pos < len(data):
        if len(data) - pos < 12:
            return "truncated"
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if length > 2**31 - 1 or len(body) < length or len(data) < pos + 12 + length:
            return "truncated"
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            return f"bad CRC in {kind.decode('latin-1')!r}"
        pos += 12 + length
        if ihdr is None and kind != b"IHDR":
            return "no IHDR first"
        if kind == b"IHDR":
            if ihdr is not None or length != 13:
                return "bad IHDR"
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            ended = True
            break
    if not ended:
        return "truncated (no IEND)"
    if pos != len(data):
        return "data after IEND"
    w, h, depth, colour, _, _, interlace = ihdr
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(colour)
    if channels is None or w == 0 or h == 0:
        return "bad IHDR"
    if size is not None and (w, h) != tuple(size):
        return f"is {w}x{h}, not {size[0]}x{size[1]}"
    stride = 1 + (w * channels * depth + 7) // 8
    expected = h * stride if interlace == 0 else None
    z = zlib.decompressobj()
    try:
        raw = z.decompress(b"".join(idat), (expected or 2**31 - 1) + 1)
    except zlib.error:
        return "corrupt image data"
    if not z.eof:
        return "truncated image data"
    if expected is not None:
        if len(raw) != expected:
            return "wrong amount of image data"
        if max(raw[::stride]) > 4:
            return "bad row filter"
    return None


# ---------------------------------------------------------------- files

_HOST = re.sub(r"[^A-Za-z0-9]", "", socket.gethostname())[:32] or "host"
_TEMP = re.compile(r"\.frame_\d+\.(?P<host>[A-Za-z0-9]+)-(?P<pid>\d+)-[A-Za-z0-9_]+\.tmp")


def frame_name(frame):
    return f"frame_{frame:04d}.png"


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def remove_stale_temps(out):
    """Delete temporary frames left by killed runs: only names of our own pattern, only regular
    files, only those of a dead process on this host or older than an hour.  Returns the count."""
    removed, now = 0, time.time()
    try:
        entries = list(os.scandir(out))
    except OSError:
        return 0
    for entry in entries:
        m = _TEMP.fullmatch(entry.name)
        if not m:
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            if not stat.S_ISREG(st.st_mode):
                continue
            dead = m["host"] == _HOST and int(m["pid"]) != os.getpid() and not _pid_alive(int(m["pid"]))
            if dead or now - st.st_mtime > STALE_AGE_S:
                os.unlink(entry.path)
                removed += 1
        except OSError:
            continue
    return removed


def _fsync_dir(path):
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


class FrameFile:
    """One frame's exclusive temporary file in `out`; commit() renames it over frame_NNNN.png.

    Used as a context manager: leaving the block without commit() removes the temporary file.
    """

    def __init__(self, out, frame):
        self.out, self.frame = Path(out), frame
        self.final = self.out / frame_name(frame)
        try:
            fd, name = tempfile.mkstemp(prefix=f".frame_{frame:04d}.{_HOST}-{os.getpid()}-",
                                        suffix=".tmp", dir=self.out)   # O_CREAT | O_EXCL | O_NOFOLLOW
        except OSError as exc:
            raise FrameError(frame, f"could not create a file in {out}: {exc.strerror or exc}") from None
        self.fd, self.path = fd, Path(name)
        umask = os.umask(0)
        os.umask(umask)
        try:
            os.fchmod(fd, 0o666 & ~umask)          # what a plain open() would have given the frame
        except OSError:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        self.discard()
        return False

    def close(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def discard(self):
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass
        except OSError:
            pass

    def write(self, data):
        """Write all of `data`, flush and fsync it, check the size on disk."""
        try:
            view, done = memoryview(data), 0
            while done < len(view):
                done += os.write(self.fd, view[done:])
            os.fsync(self.fd)
            size = os.fstat(self.fd).st_size
        except OSError as exc:
            raise FrameError(self.frame, f"could not write {self.path}: {exc.strerror or exc}") from None
        if size != len(data):
            raise FrameError(self.frame, f"could not write {self.path}: {size} of {len(data)} bytes on disk")

    def sync_written_by_other(self, size):
        """After Blender wrote the file by name: fsync it and check it is a complete PNG of `size`."""
        try:
            os.fsync(self.fd)
        except OSError as exc:
            raise FrameError(self.frame, f"could not write {self.path}: {exc.strerror or exc}") from None
        problem = png_problem(self.path, size)
        if problem:
            try:
                st = os.statvfs(self.out)
                problem += f"; {st.f_bavail * st.f_frsize} bytes free on the device"
            except OSError:
                pass
            raise FrameError(self.frame, f"could not write {self.path}: Blender's file is {problem}")

    def commit(self):
        self.close()
        try:
            os.replace(self.path, self.final)
        except OSError as exc:
            raise FrameError(self.frame, f"could not rename {self.path} to {self.final.name}: "
                                         f"{exc.strerror or exc}") from None
        _fsync_dir(self.out)


def write_frame(out, frame, png_bytes):
    """Atomically put `png_bytes` at out/frame_NNNN.png (complete or not at all)."""
    with FrameFile(out, frame) as f:
        f.write(png_bytes)
        f.commit()


# ---------------------------------------------------------------- signals

class StopFlag:
    """Ctrl-C / SIGTERM set a flag that the frame loop checks between steps; a second one kills."""

    def __init__(self):
        self.signum = None
        self._old = {}

    def install(self):
        if threading.current_thread() is not threading.main_thread():
            return self
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._old[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum, _frame):
        self.signum = signum
        signal.signal(signum, signal.SIG_DFL)        # a second Ctrl-C stops at once

    def restore(self):
        for sig, old in self._old.items():
            signal.signal(sig, old if old is not None else signal.SIG_DFL)
        self._old = {}

    def check(self, frame):
        if self.signum is not None:
            raise Interrupted(frame, self.signum)


# ---------------------------------------------------------------- Blender

def _engine_id(bpy, name):
    if name != "eevee":
        return ENGINES[name]
    items = bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items.keys()
    return "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in items else "BLENDER_EEVEE"


def _top_extent(scene, preset, date_frame):
    """Scene units from the origin that hold every body: at the date frame for solar_system (the
    core's float64 positions, not keys, so part of a range frames like the whole), any frame for
    the 2016 scenes (circular orbits: the chain of orbit radii)."""
    from gluniverse_addon.scene import body_objects
    objs = {n: o for n, o in body_objects(scene).items() if n != "Stars"}
    if preset in CLASSIC:
        from gluniverse_addon.core import classic
        table = classic.scene(preset)

        def reach(name):
            b = table[name]
            return b.orbit_radius + (reach(b.parent) if b.parent else 0.0)
        dist = {n: reach(n) for n in objs if n in table}
    else:
        from gluniverse_addon.core import positions
        from gluniverse_addon.scene import frame_to_jd
        g = scene.gl_universe
        at = positions.world_positions(frame_to_jd(scene, date_frame), g.scale, g.focus or "Sun")
        dist = {n: float(np.linalg.norm(p)) for n, p in at.items()}
    return max((dist.get(n, 0.0) + max(o.dimensions) / 2 for n, o in objs.items()), default=1.0)


def _top_view(scene, preset, date_frame):
    """Look straight down on the ecliptic from above, framing every body (see _top_extent)."""
    extent = _top_extent(scene, preset, date_frame)
    cam = scene.camera
    half_height = cam.data.angle_y / 2 if cam.data.sensor_fit == "VERTICAL" else cam.data.angle / 2
    cam.parent = None
    cam.location = (0.0, 0.0, 1.1 * extent / math.tan(half_height))
    cam.rotation_euler = (0.0, 0.0, 0.0)
    cam.data.clip_end = max(cam.data.clip_end, 4 * cam.location.z)


def _aim_camera(scene, body_name):
    from gluniverse_addon.scene import body_objects
    import bpy
    if body_name not in body_objects(scene):
        raise UsageError(f"--camera: no body {body_name!r} in this scene")
    result = bpy.ops.glu.focus_body(body=body_name)       # aims and follows, as in the add-on
    if result != {"FINISHED"}:
        raise UsageError(f"--camera: could not focus {body_name}")


def _apply_sky_flags(scene, args):
    """--orbits ... --limiting-magnitude onto scene.gl_universe where the add-on has the field."""
    glu = scene.gl_universe
    for flag, attr in SKY_FLAGS:
        value = getattr(args, flag)
        if value is None or value is False:
            continue
        if hasattr(glu, attr):
            setattr(glu, attr, value)
        else:
            print(f"render.py: --{flag.replace('_', '-')}: this GL-Universe has no scene.gl_universe.{attr} "
                  "yet; ignored", file=sys.stderr)


def _engine_samples(scene, engine, samples):
    if samples is None:
        if engine == "cycles":
            scene.cycles.samples = 16
        elif engine == "eevee":
            scene.eevee.taa_render_samples = 4
        return
    if engine == "cycles":
        scene.cycles.samples = samples
    elif engine == "eevee":
        scene.eevee.taa_render_samples = samples
    elif engine == "workbench":
        steps = [("OFF", 1), ("FXAA", 1), ("5", 5), ("8", 8), ("11", 11), ("16", 16), ("32", 32)]
        scene.display.render_aa = next((k for k, n in steps[1:] if n >= samples), "32") if samples > 1 else "OFF"


def setup_scene(bpy, args):
    """Build the scene and set everything the frames need; UsageError for builder refusals."""
    from gluniverse_addon.scene import build_scene
    frames = args.frames
    options = {"textures": not args.no_textures, "epoch_frame": args.date_frame,
               "frame_start": frames.first, "frame_end": max(frames.last, frames.first + 1)}
    for key, value in (("date", args.date), ("scale", args.scale), ("days_per_frame", args.days_per_frame)):
        if value is not None:
            options[key] = value
    if args.orbits and args.engine != "gl" and args.preset == "solar_system":
        options["orbit_curves"] = True           # Blender's engines see the orbits as curve objects
    try:
        scene = build_scene(args.preset, **options)
    except ValueError as exc:
        raise UsageError(str(exc).splitlines()[0] if str(exc) else "build_scene refused the options") from None
    scene.gl_universe.shading_model = args.shading
    _apply_sky_flags(scene, args)
    r = scene.render
    r.engine = _engine_id(bpy, args.engine)
    r.resolution_x, r.resolution_y = args.resolution
    r.resolution_percentage = 100
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGBA"
    r.image_settings.color_depth = "8"
    vs = scene.view_settings
    vs.view_transform, vs.look, vs.exposure, vs.gamma, vs.use_curve_mapping = "Standard", "None", 0.0, 1.0, False
    scene.display_settings.display_device = "sRGB"
    _engine_samples(scene, args.engine, args.samples)
    window = bpy.context.window
    if window is not None:
        window.scene = scene
    if getattr(args, "eclipse_found", None) is not None:
        from gluniverse_addon.scene import eclipse_view
        eclipse_view.aim(scene, args.eclipse_found)
        print(f"greatest {args.eclipse_kind} eclipse: {args.date} (frame {args.date_frame})")
    elif args.camera == "top":
        _top_view(scene, args.preset, args.date_frame)
    elif args.camera != "default":
        _aim_camera(scene, args.camera)
    return scene


def _render_blender(bpy, scene, out, frame, size, stop):
    """One frame through bpy.ops.render.render and save_render, into an exclusive temp file."""
    try:
        bpy.ops.render.render(scene=scene.name)
    except RuntimeError as exc:
        raise FrameError(frame, f"render failed: {str(exc).strip()}") from None
    stop.check(frame)                                     # Ctrl-C during the render: write nothing
    with FrameFile(out, frame) as f:
        try:
            bpy.data.images["Render Result"].save_render(str(f.path), scene=scene)
        except (RuntimeError, OSError) as exc:
            raise FrameError(frame, f"could not write {f.path}: {str(exc).strip()}") from None
        f.sync_written_by_other(size)
        f.commit()


def _encode_and_write(out, frame, pixels):
    """The background half of a gl frame: PNG encode (zlib releases the GIL) and the atomic write."""
    t0 = time.perf_counter()
    png = encode_png(pixels)
    t1 = time.perf_counter()
    write_frame(out, frame, png)
    return t1 - t0, time.perf_counter() - t1


def render_frames(bpy, scene, args, stop):
    """Render args.frames into args.out; prints a line per frame; returns (done, stage seconds)."""
    out, (w, h) = args.out, args.resolution
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--out: cannot create {out}: {exc.strerror or exc}") from None
    removed = remove_stale_temps(out)
    if removed:
        print(f"removed {removed} stale temporary frame(s) from {out}")
    fast = args.engine == "gl"
    if fast:
        from gluniverse_addon.draw.engine import render_pixels
        depsgraph = scene.view_layers[0].depsgraph
        dither = blender_dither(w, h, scene.render.dither_intensity)
        scratch = (np.empty((h, w, 4), np.float32), np.empty((h, w, 4), np.float32))
    stages = {"draw": 0.0, "srgb": 0.0, "encode": 0.0, "write": 0.0}
    done, pending = 0, None

    def finish(job):
        nonlocal done
        frame, future, t_start = job
        encode_s, write_s = future.result()
        stages["encode"] += encode_s
        stages["write"] += write_s
        done += 1
        print(f"frame {frame:4d}: {out / frame_name(frame)} ({time.perf_counter() - t_start:.2f} s)", flush=True)

    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="png") if fast else None
    try:
        for frame in args.frames:
            stop.check(frame)
            if args.skip_existing:
                problem = png_problem(out / frame_name(frame), (w, h))
                if problem is None:
                    print(f"frame {frame:4d}: exists, skipped", flush=True)
                    continue
                if problem != "missing":
                    print(f"frame {frame:4d}: existing file {problem}, rendering again", flush=True)
            t0 = time.perf_counter()
            scene.frame_set(frame)
            if not fast:
                _render_blender(bpy, scene, out, frame, (w, h), stop)
                done += 1
                print(f"frame {frame:4d}: {out / frame_name(frame)} ({time.perf_counter() - t0:.2f} s)", flush=True)
                continue
            try:
                px = render_pixels(scene, depsgraph, w, h)
            except Exception as exc:
                raise FrameError(frame, f"render failed: {exc}") from None
            t1 = time.perf_counter()
            stages["draw"] += t1 - t0
            stop.check(frame)
            pixels = linear_to_srgb8(px, dither, scratch)    # here: in the PNG thread each NumPy call waits for the GIL
            stages["srgb"] += time.perf_counter() - t1
            if pending is not None:
                job, pending = pending, None
                finish(job)
            pending = (frame, pool.submit(_encode_and_write, out, frame, pixels), t0)
        if pending is not None:
            job, pending = pending, None
            finish(job)
    except BaseException:
        if pending is not None:                 # the frame before: let its write end whole
            try:
                finish(pending)
            except FrameError:
                pass
        raise
    finally:
        if pool is not None:
            pool.shutdown(wait=True)
    return done, stages


def main(argv=None):
    """Run the command line; returns the exit status (prints errors as one line)."""
    stop = StopFlag().install()
    try:
        args = parser().parse_args(_argv() if argv is None else argv)
        check_args(args)
        stop.check(args.frames.first)
        import bpy
        from gluniverse_addon import registration
        registration.register()
        if args.engine == "gl":
            try:
                check_gpu(args)
            except RuntimeError as exc:
                print(f"render.py: {exc}", file=sys.stderr)
                return 1
        print(f"building {args.preset} for {len(args.frames)} frame(s) {args.frames!r}, camera {args.camera}",
              flush=True)
        scene = setup_scene(bpy, args)
        started = time.perf_counter()
        done, stages = render_frames(bpy, scene, args, stop)
    except UsageError as exc:
        print(f"render.py: {exc}", file=sys.stderr)
        return 2
    except FrameError as exc:
        print(f"render.py: {exc}", file=sys.stderr)
        return 1
    except Interrupted as exc:
        what = "interrupted" if exc.signum == signal.SIGINT else f"stopped by signal {exc.signum}"
        print(f"render.py: {what} at frame {exc.frame}", file=sys.stderr)
        return 128 + exc.signum
    finally:
        stop.restore()
    total = time.perf_counter() - started
    rate = f", {done / total:.2f} frames/s" if done and total > 0 else ""
    print(f"rendered {done} frame(s) of {args.preset} with {args.engine} into {args.out} in {total:.1f} s{rate}")
    if args.engine == "gl" and done:
        ms = {k: 1000.0 * v / done for k, v in stages.items()}
        serial = sum(ms.values())
        print(f"per frame: draw+readback {ms['draw']:.1f} ms, sRGB {ms['srgb']:.1f} ms, PNG encode "
              f"{ms['encode']:.1f} ms, write+sync {ms['write']:.1f} ms (encode and write overlap the next draw); "
              f"one after the other: {serial:.1f} ms = {1000.0 / serial:.2f} frames/s")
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
