"""The three ways a run ends early, each with its exit status."""


class UsageError(Exception):
    """A bad argument: exit 2 with one line."""


class RunError(Exception):
    """The run cannot start or finish (no GPU, a movie that cannot be written): exit 1."""


class FrameError(Exception):
    """A frame that could not be rendered or written: exit 1."""

    def __init__(self, frame, message):
        super().__init__(f"frame {frame}: {message}")
        self.frame = frame


class Interrupted(Exception):
    """Ctrl-C or SIGTERM, noticed between steps of `frame`: exit 128 + signum."""

    def __init__(self, frame, signum):
        super().__init__(frame, signum)
        self.frame, self.signum = frame, signum
