"""Ctrl-C and SIGTERM as a flag the frame loop checks between steps."""
import signal
import threading

from .errors import Interrupted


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
