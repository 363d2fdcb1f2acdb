"""The solar_system orbit paths as key plans (no bpy): each body's System offset as a function of the
frame, the window that sets its key spacing, and the Hermite plan within the key budget.

Key times lie on a grid anchored at the epoch frame with a spacing chosen from one period about it
(core.keyframes.plan_hermite_channels), never from the frame range: frame f shows the same position
whichever range was built, so chunks of a render join up.
"""
import numpy as np

from ..core import bodies, keyframes, positions
from .options import frame_jd

YEAR_DAYS = 365.25


def moving(o, name):
    """True when the body's System empty moves (everything but the Sun at the origin)."""
    return name != "Sun" or (o["scale"] == "true" and o["focus"] != "Sun")


def trajectory(o, name):
    """Scene-unit offsets of `name`'s System empty at (fractional) frames, float64."""
    return lambda frames: positions.local_offsets(name, frame_jd(o, np.asarray(frames, dtype=np.float64)),
                                                  o["scale"], o["focus"])


def period_frames(o, name):
    """The canonical window for the key spacing: one orbit (the Moon's month); relative to a focus
    other than the Sun a path also carries the focus's year, so at most a year (the Sun: the focus's)."""
    if name == "Sun":
        days = positions.period_days(o["focus"] if o["focus"] != "Sun" else "Earth")
    else:
        days = positions.period_days(name)
        if o["scale"] == "true" and o["focus"] not in ("Sun", name):
            days = min(days, YEAR_DAYS)
    return days / o["days_per_frame"]


def plan(o, name):
    return keyframes.plan_hermite_channels(trajectory(o, name), float(o["frame_start"]), float(o["frame_end"]),
                                           o["key_budget"], anchor_frame=float(o["epoch_frame"]),
                                           period_frames=period_frames(o, name))


def estimate_values(o):
    """Key values all paths will write (ValueError naming tolerance_px / frame_end past the caps)."""
    return sum(keyframes.estimate_channels(trajectory(o, n), float(o["frame_start"]), float(o["frame_end"]),
                                           o["key_budget"], anchor_frame=float(o["epoch_frame"]),
                                           period_frames=period_frames(o, n))
               for n in bodies.BODY_NAMES if moving(o, n))
