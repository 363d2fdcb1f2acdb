"""Atomic frame files: an exclusive temporary file in the output directory, synced, checked, renamed.

Parallel runs into one directory never collide (the temporary name holds host, pid and a random part),
a kill leaves only temporary files that remove_stale_temps() recognises, and a link at the final name
is replaced, never written through.
"""
import os
import re
import socket
import stat
import tempfile
import time
from pathlib import Path

from .errors import FrameError

STALE_AGE_S = 3600.0                           # a temp file this old belongs to no live write

HOST = re.sub(r"[^A-Za-z0-9]", "", socket.gethostname())[:32] or "host"
TEMP_NAME = re.compile(r"\.(?:frame_\d+|.+\.(?:mp4|mov|mkv))\.(?P<host>[A-Za-z0-9]+)-(?P<pid>\d+)-[A-Za-z0-9_]+\.tmp")


def frame_name(frame, ext="png"):
    return f"frame_{frame:04d}.{ext}"


def read_regular(path):
    """(bytes, None) of the regular file at `path` (links not followed), or (None, why not)."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except FileNotFoundError:
        return None, "missing"
    except OSError as exc:
        return None, f"unreadable ({exc.strerror})"
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return None, "not a regular file"
        with os.fdopen(fd, "rb", closefd=False) as f:
            return f.read(), None
    except OSError as exc:
        return None, f"unreadable ({exc.strerror})"
    finally:
        os.close(fd)


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def remove_stale_temps(out):
    """Delete temporary frames (and movies) left by killed runs: only names of our own pattern, only regular
    files, only those of a dead process on this host or older than an hour.  Returns the count."""
    removed, now = 0, time.time()
    try:
        entries = list(os.scandir(out))
    except OSError:
        return 0
    for entry in entries:
        m = TEMP_NAME.fullmatch(entry.name)
        if not m:
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            if not stat.S_ISREG(st.st_mode):
                continue
            dead = m["host"] == HOST and int(m["pid"]) != os.getpid() and not _pid_alive(int(m["pid"]))
            if dead or now - st.st_mtime > STALE_AGE_S:
                os.unlink(entry.path)
                removed += 1
        except OSError:
            continue
    return removed


def fsync_dir(path):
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
    """One frame's exclusive temporary file in `out`; commit() renames it over frame_NNNN.<ext>.

    Used as a context manager: leaving the block without commit() removes the temporary file.
    """

    def __init__(self, out, frame, ext="png"):
        self.out, self.frame = Path(out), frame
        self.final = self.out / frame_name(frame, ext)
        try:
            fd, name = tempfile.mkstemp(prefix=f".frame_{frame:04d}.{HOST}-{os.getpid()}-",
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

    def sync_written_by_other(self, problem_of):
        """After Blender wrote the file by name: fsync it and check it (`problem_of(path)`: None if whole)."""
        try:
            os.fsync(self.fd)
        except OSError as exc:
            raise FrameError(self.frame, f"could not write {self.path}: {exc.strerror or exc}") from None
        problem = problem_of(self.path)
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
        fsync_dir(self.out)


def write_frame(out, frame, data, ext="png"):
    """Atomically put `data` at out/frame_NNNN.<ext> (complete or not at all)."""
    with FrameFile(out, frame, ext) as f:
        f.write(data)
        f.commit()
