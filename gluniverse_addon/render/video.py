"""H.264 movies through PyAV (FFmpeg's libraries), written atomically.

The movie goes to an exclusive temporary file beside its final name (.NAME.<host>-<pid>-<random>.tmp),
is closed, fsynced and renamed only when every frame is in it: Ctrl-C, a full disk or a failed frame
leave the previous movie (or none), never a half file.  Frames are 8-bit sRGB; they are converted to
BT.709 limited-range YUV 4:2:0 (what players assume for HD H.264) and tagged so.
"""
import os
import tempfile
from fractions import Fraction
from pathlib import Path

from .errors import FrameError, RunError, UsageError
from .frame_files import HOST, fsync_dir

CONTAINERS = {".mp4": "mp4", ".mov": "mov", ".mkv": "matroska"}
CODECS = {"h264": "libx264"}
DEFAULT_CRF = 16                 # x264's scale: 0 best, 51 worst; about 18 is called visually lossless
PIXEL_FORMAT = "yuv420p"


def check(path, codec, size):
    """UsageError naming the flag unless `path` (absolute, folder writable) can hold a `codec` movie of
    `size` = (w, h): a known container by its suffix, PyAV with that encoder, an even frame."""
    container = CONTAINERS.get(path.suffix.lower())
    if container is None:
        raise UsageError(f"--video: unknown container {path.suffix or '(no suffix)'!r} in {path.name}; "
                         f"use one of {', '.join(CONTAINERS)}")
    try:
        import av
    except ImportError:
        raise UsageError("--video: needs PyAV (pip install av, pinned in requirements.txt)") from None
    if CODECS[codec] not in av.codecs_available:
        raise UsageError(f"--video-codec: this PyAV has no {CODECS[codec]} encoder")
    w, h = size
    if w % 2 or h % 2:
        raise UsageError(f"--video: {PIXEL_FORMAT} needs an even width and height, got {w}x{h}")


class VideoFile:
    """One movie being written: add() frames in order, commit() to publish it, discard() otherwise."""

    def __init__(self, path, size, fps, crf, codec="h264"):
        import av
        self.path = Path(path)
        fd, name = tempfile.mkstemp(prefix=f".{self.path.name}.{HOST}-{os.getpid()}-", suffix=".tmp",
                                    dir=self.path.parent)
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)                # what a plain open() would have given the movie
        os.close(fd)
        self.temp, self.frames = Path(name), 0
        try:
            self.container = av.open(name, "w", format=CONTAINERS[self.path.suffix.lower()])
            stream = self.container.add_stream(CODECS[codec], rate=Fraction(fps).limit_denominator(1001))
            stream.width, stream.height = size
            stream.pix_fmt = PIXEL_FORMAT
            stream.options = {"crf": str(crf), "preset": "medium"}
            cc = stream.codec_context
            cc.color_range, cc.colorspace, cc.color_primaries, cc.color_trc = 1, 1, 1, 1   # MPEG range, BT.709
        except Exception:
            self.discard()
            raise
        self.stream = stream

    def add(self, rgb8, frame):
        """Encode one 8-bit sRGB frame (h, w, 3|4), row 0 at the top; FrameError naming `frame`."""
        import av
        try:
            image = av.VideoFrame.from_ndarray(rgb8[..., :3].copy() if rgb8.shape[2] == 4 else rgb8, format="rgb24")
            yuv = image.reformat(format=PIXEL_FORMAT, src_colorspace="ITU709", dst_colorspace="ITU709",
                                 dst_color_range="MPEG")
            yuv.pts = self.frames
            for packet in self.stream.encode(yuv):
                self.container.mux(packet)
        except (av.FFmpegError, OSError) as exc:
            raise FrameError(frame, f"could not add to the video {self.temp}: {exc}") from None
        self.frames += 1

    def commit(self):
        """Flush the encoder, close, fsync and rename the movie over its final name."""
        import av
        try:
            for packet in self.stream.encode():
                self.container.mux(packet)
            self.container.close()
            self.container = None
            fd = os.open(self.temp, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
            os.replace(self.temp, self.path)
        except (av.FFmpegError, OSError) as exc:
            self.discard()
            raise RunError(f"could not write the video {self.path}: {getattr(exc, 'strerror', None) or exc}") from None
        fsync_dir(self.path.parent)

    def discard(self):
        container, self.container = getattr(self, "container", None), None
        if container is not None:
            try:
                container.close()
            except Exception:                 # a full disk fails the close too; the file goes anyway
                pass
        try:
            os.unlink(self.temp)
        except OSError:
            pass
