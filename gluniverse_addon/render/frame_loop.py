"""The frame loop of a command-line run: render each frame, add the HUD, encode, write it atomically,
feed the movie, print progress.

With the gl engine a frame's pixels come from draw.engine.render_pixels and its encoding and write run
in a background thread while the next frame draws.  Blender's engines render through
bpy.ops.render.render; save_render writes the PNG itself, or (HUD, EXR frames or a movie) a linear
32-bit EXR that is read back so every engine's pixels take the same way out.
"""
import time

import numpy as np
from concurrent.futures import ThreadPoolExecutor

from . import exr, frame_files, png, srgb
from .errors import FrameError, UsageError
from .frame_files import FrameFile, frame_name


class Outputs:
    """Where a frame's linear pixels go: frame_NNNN.png or .exr in `out` (the movie is fed beside it)."""

    def __init__(self, args, scene):
        self.out, self.size, self.ext, self.exr_depth = args.out, args.resolution, args.format, args.exr_depth
        w, h = self.size
        self.dither = srgb.blender_dither(w, h, scene.render.dither_intensity)
        self._scratch = (np.empty((h, w, 4), np.float32), np.empty((h, w, 4), np.float32))

    def path(self, frame):
        return self.out / frame_name(frame, self.ext)

    def problem(self, frame):
        """None if the frame on disk is whole and of this size, else why not ('missing' if absent)."""
        check = png.png_problem if self.ext == "png" else exr.exr_problem
        return check(self.path(frame), self.size)

    def srgb8(self, px):
        return srgb.linear_to_srgb8(px, self.dither, self._scratch)

    def existing_srgb8(self, frame):
        """The 8-bit sRGB pixels (row 0 at the top) of a frame already on disk, for the movie."""
        if self.ext == "exr":
            return srgb.linear_to_srgb8(exr.decode_exr(self.path(frame)), self.dither)
        return read_png(self.path(frame))


def read_png(path):
    from PIL import Image
    with Image.open(path) as img:
        return np.asarray(img.convert("RGB"))


def _encode_and_write(outputs, frame, data):
    """The background half of a frame: encode (zlib releases the GIL) and the atomic write."""
    t0 = time.perf_counter()
    if outputs.ext == "png":
        encoded = png.encode_png(data)
    else:
        encoded = exr.encode_exr(data, outputs.exr_depth)
    t1 = time.perf_counter()
    frame_files.write_frame(outputs.out, frame, encoded, outputs.ext)
    return t1 - t0, time.perf_counter() - t1


def _render_blender(bpy, scene, outputs, frame, stop):
    """One frame through bpy.ops.render.render; returns its linear pixels when save_render wrote an EXR
    (read back, then removed), else None once save_render's PNG is checked and in place."""
    try:
        bpy.ops.render.render(scene=scene.name)
    except RuntimeError as exc:
        raise FrameError(frame, f"render failed: {str(exc).strip()}") from None
    stop.check(frame)                                     # Ctrl-C during the render: write nothing
    float_frames = scene.render.image_settings.file_format == "OPEN_EXR"
    with FrameFile(outputs.out, frame) as f:
        try:
            bpy.data.images["Render Result"].save_render(str(f.path), scene=scene)
        except (RuntimeError, OSError) as exc:
            raise FrameError(frame, f"could not write {f.path}: {str(exc).strip()}") from None
        if float_frames:
            try:
                return exr.decode_exr(f.path)
            except ValueError as exc:
                raise FrameError(frame, f"could not read back Blender's EXR: {exc}") from None
        f.sync_written_by_other(lambda p: png.png_problem(p, outputs.size))
        f.commit()
    return None


def render_frames(bpy, scene, args, stop, progress, movie=None, hud_items=None):
    """Render args.frames into args.out (and `movie`); returns the stage seconds of the gl engine."""
    out = args.out
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--out: cannot create {out}: {exc.strerror or exc}") from None
    removed = frame_files.remove_stale_temps(out)
    if removed:
        progress.say(f"removed {removed} stale temporary frame(s) from {out}")
    outputs = Outputs(args, scene)
    w, h = args.resolution
    fast = args.engine == "gl"
    if fast:
        from ..draw.engine import render_pixels
        depsgraph = scene.view_layers[0].depsgraph
    stages = {"draw": 0.0, "srgb": 0.0, "encode": 0.0, "write": 0.0}
    pending = None

    def finish(job):
        index, frame, future, t_start = job
        encode_s, write_s = future.result()
        stages["encode"] += encode_s
        stages["write"] += write_s
        progress.rendered_frame(index, outputs.path(frame), time.perf_counter() - t_start)

    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="encode")
    try:
        for frame in args.frames:
            stop.check(frame)
            index = progress.next_frame()
            if args.skip_existing:
                problem = outputs.problem(frame)
                if problem is None:
                    progress.skipped_frame(index, outputs.path(frame))
                    if movie is not None:
                        movie.add(outputs.existing_srgb8(frame), frame)
                    continue
                if problem != "missing":
                    progress.rerendering(index, outputs.path(frame), problem)
            t0 = time.perf_counter()
            scene.frame_set(frame)
            if fast:
                try:
                    px = render_pixels(scene, depsgraph, w, h)
                except Exception as exc:
                    raise FrameError(frame, f"render failed: {exc}") from None
            else:
                px = _render_blender(bpy, scene, outputs, frame, stop)
                if px is None:
                    progress.rendered_frame(index, outputs.path(frame), time.perf_counter() - t0)
                    continue
            t1 = time.perf_counter()
            stages["draw"] += t1 - t0
            stop.check(frame)
            if hud_items:
                from ..draw import hud
                from .hud import composite
                composite(px, hud.hud_lines(scene, frame, hud_items))
            # sRGB here: in the encoding thread each NumPy call would wait for the GIL
            pixels = outputs.srgb8(px) if (args.format == "png" or movie is not None) else None
            stages["srgb"] += time.perf_counter() - t1
            if pending is not None:
                job, pending = pending, None
                finish(job)
            data = pixels if args.format == "png" else px
            pending = (index, frame, pool.submit(_encode_and_write, outputs, frame, data), t0)
            if movie is not None:
                movie.add(pixels, frame)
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
        pool.shutdown(wait=True)
    return stages
