"""render.py --join DIR --video PATH: a movie from frames rendered earlier (farm chunks), no Blender.

Every frame_NNNN.<ext> in DIR from the lowest number to the highest goes in, in order; a gap, a
damaged frame or frames of different sizes are refused before the movie is started.
"""
import re
import time

from . import exr, png, srgb
from .errors import UsageError
from .frame_loop import read_png


def _ranges(numbers):
    """[3, 4, 5, 9] -> '3-5, 9'."""
    out, start = [], None
    for i, n in enumerate(numbers):
        if start is None:
            start = n
        if i + 1 == len(numbers) or numbers[i + 1] != n + 1:
            out.append(str(start) if start == n else f"{start}-{n}")
            start = None
    return ", ".join(out)


def frames_in(folder, ext):
    """{frame number: path} of the frame files in `folder`, and (w, h); UsageError naming --join when
    there are none, when numbers are missing between the first and the last, or a frame is not whole."""
    if not folder.is_dir():
        raise UsageError(f"--join: {folder} is not a directory")
    pattern = re.compile(r"frame_(\d+)\." + ext)
    found = {int(m[1]): p for p in folder.iterdir() if (m := pattern.fullmatch(p.name))}
    if not found:
        raise UsageError(f"--join: no frame_NNNN.{ext} in {folder}")
    first, last = min(found), max(found)
    missing = [n for n in range(first, last + 1) if n not in found]
    if missing:
        raise UsageError(f"--join: {len(missing)} frame(s) missing in {folder} between {first} and {last}: "
                         f"{_ranges(missing)}")
    check = png.png_problem if ext == "png" else exr.exr_problem
    size = None
    for n in range(first, last + 1):
        problem = check(found[n], size)
        if problem is None and size is None:
            size = _size(found[n], ext)
        if problem:
            raise UsageError(f"--join: {found[n].name} {problem}")
    return found, size


def _size(path, ext):
    if ext == "png":
        data = path.read_bytes()
        return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    h, w, _ = exr.decode_exr(path).shape
    return w, h


def join(found, size, movie, progress, stop, dither=1.0):
    """Add the frames `found` ({number: path}) to `movie` in order, printing progress; EXR frames
    through the sRGB encoder with Blender's default dither, as PNG frames are written."""
    w, h = size
    pattern = srgb.blender_dither(w, h, dither)
    for n in sorted(found):
        stop.check(n)
        t0 = time.perf_counter()
        index = progress.next_frame()
        path = found[n]
        if path.suffix == ".png":
            pixels = read_png(path)
        else:
            pixels = srgb.linear_to_srgb8(exr.decode_exr(path), pattern)
        movie.add(pixels, n)
        progress.rendered_frame(index, path, time.perf_counter() - t0)
