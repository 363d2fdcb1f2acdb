"""Progress lines: `frame 3/120: PATH, 0.21 s, elapsed 0:00:02, ETA 0:00:25`, and a closing summary."""
import sys
import time


def clock(seconds):
    """H:MM:SS of a duration."""
    s = int(round(max(0.0, seconds)))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class Progress:
    """Counts the frames of one run; say() prints unless quiet (errors go to stderr elsewhere).

    The ETA is the time so far per rendered frame times the frames left (skipped frames cost next to
    nothing, so they are not counted as rendered)."""

    def __init__(self, total, quiet=False, out=None):
        self.total, self.quiet, self.out = total, quiet, out or sys.stdout
        self.index, self.rendered, self.skipped = 0, 0, 0
        self.started = time.perf_counter()

    def say(self, text):
        if not self.quiet:
            print(text, file=self.out, flush=True)

    def elapsed(self):
        return time.perf_counter() - self.started

    def next_frame(self):
        """The ordinal (1, 2, ...) of the frame the loop turns to now, skipped or rendered."""
        self.index += 1
        return self.index

    def _prefix(self, index):
        return f"frame {index:{len(str(self.total))}d}/{self.total}"

    def skipped_frame(self, index, path):
        self.skipped += 1
        self.say(f"{self._prefix(index)}: {path} exists, skipped")

    def rerendering(self, index, path, problem):
        self.say(f"{self._prefix(index)}: {path}: existing file {problem}, rendering again")

    def rendered_frame(self, index, path, seconds):
        """A frame is on disk; `seconds` from its start to now."""
        self.rendered += 1
        eta = self.elapsed() / self.rendered * (self.total - index)
        self.say(f"{self._prefix(index)}: {path}, {seconds:.2f} s, elapsed {clock(self.elapsed())}, "
                 f"ETA {clock(eta)}")

    def summary(self, what):
        """`rendered N frame(s) WHAT in T s, F frames/s`, with the skipped count when there were any."""
        total = self.elapsed()
        rate = f", {self.rendered / total:.2f} frames/s" if self.rendered and total > 0 else ""
        skipped = f" ({self.skipped} already on disk)" if self.skipped else ""
        self.say(f"rendered {self.rendered} frame(s){skipped} {what} in {total:.1f} s ({clock(total)}){rate}")
