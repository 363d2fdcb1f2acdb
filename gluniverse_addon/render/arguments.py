"""Flag values: frame lists, resolutions, bounded numbers and writable paths (no bpy)."""
import argparse
import math
import os
import re
import tempfile
from pathlib import Path

from ..core.constants import MAX_FRAME
from .errors import UsageError

MAX_RESOLUTION = 65536                         # Blender's resolution_x/_y limit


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


def number(kind, lo=None, hi=None, open_low=False):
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


def _probe(flag, path, what):
    """UsageError unless a file can be created in the existing directory nearest `path`."""
    probe = path
    while not os.path.lexists(probe):
        probe = probe.parent
    if not probe.is_dir():
        label = what if probe == path else f"{path}'s parent"
        raise UsageError(f"{flag}: {probe} ({label}) exists and is not a directory")
    try:
        fd, name = tempfile.mkstemp(prefix=".render-probe-", dir=probe)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise UsageError(f"{flag}: cannot create files in {probe}: {exc.strerror or exc}") from None


def _absolute(flag, text, kind):
    if not str(text).strip():
        raise UsageError(f"{flag}: must name a {kind}, got ''")
    return Path(os.path.abspath(os.path.expanduser(text)))


def writable_dir(flag, text):
    """The absolute directory `text`, or UsageError: it must be (or be creatable as) a directory
    we can create files in; probed by creating and deleting a temporary file."""
    path = _absolute(flag, text, "directory")
    _probe(flag, path, "the output directory")
    return path


def writable_file(flag, text):
    """The absolute file path `text`, or UsageError: not a directory, its folder writable."""
    path = _absolute(flag, text, "file")
    if path.is_dir():
        raise UsageError(f"{flag}: {path} is a directory")
    _probe(flag, path.parent, "the folder")
    return path
