"""The solar_system orbit paths as key plans (no bpy): each body's System offset as a function of the
frame, the window that sets its key spacing, and the Hermite plan within the key budget.

Key times lie on a grid anchored at the epoch frame with a spacing chosen from one period about it
(core.keyframes.plan_hermite_channels), never from the frame range: frame f shows the same position
whichever range was built, so chunks of a render join up.  Each body's budget (budgets) is fixed by
the options and the orbits' geometry alone, never by the range either.
"""
import numpy as np

from . import bodies, keyframes, positions, scale

YEAR_DAYS = 365.25


def frame_jd(o, frames):
    """TDB Julian date of `frames` (float64) under validated options: one epoch, fixed rate."""
    return o["jd_tdb"] + (frames - o["epoch_frame"]) * o["days_per_frame"]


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


def least_distance(o, name):
    """Least distance in scene units `name` can come to the true-scale focus (at the origin), from the
    orbits' bounds over the whole model range (core.positions.distance_bounds), so the same for every
    date and frame range: |r - r_focus| >= max(q - Q_focus, q_focus - Q) for heliocentric distances in
    [q, Q].  The Earth and the Moon about each other: the Moon's least geocentric distance."""
    if {name, o["focus"]} == {"Earth", "Moon"}:
        km = positions.MOON_DISTANCE_KM[0]
    else:
        (q, big_q), (qf, big_qf) = positions.distance_bounds(name), positions.distance_bounds(o["focus"])
        km = max(q - big_qf, qf - big_q, 0.0)
    return km / scale.TRUE_KM_PER_UNIT


def budgets(o):
    """Key budget per moving body, in the scene units of its System empty's offset.

    Compressed: the half pixel (tolerance_px) at the default camera, key_budget, for every body.  True
    scale: what tolerance_px pixels subtend at the default camera, which sits cam_dist from the focus, at
    the least distance the body can be from that camera - key_budget x (d - cam_dist) / cam_dist for a
    body at least d from the focus (least_distance), at least key_budget but where shared below.  Saturn
    (at least 7.8 AU from the Earth) may be off by 590,000 km in a build about the Earth; the old 26 km
    budget lay below float32's resolution there (0.125 units) and sent its keys to the float32 floor.  What else each body's error moves stays within the half pixel:
    - the Moon's System empty is a child of the Earth's: the Moon's world error is the Earth's plus its
      own, so the two share the budget of the nearer (half each);
    - focus Earth: the Moon's shadow on the Earth moves by the Moon's error plus the Sun's scaled by
      (Moon - Earth) / (Sun - Moon) (under 1/360), and the Earth's near side is cam_dist - R from the
      camera: of the half pixel there the Moon takes 0.9 and the Sun 0.1 (x 360; the split that needs
      the fewest keys);
    - focus Moon: the Moon's world error is the Earth's plus its own, seen on its near side: 0.45 of the
      half pixel there each; the Earth's shadow on the Moon moves by the Moon's error plus the Sun's x
      (Earth - Moon) / (Sun - Earth): the Sun's share as above.
    """
    kb = o["key_budget"]
    names = [n for n in bodies.BODY_NAMES if moving(o, n)]
    if o["scale"] != "true":
        return {n: kb for n in names}
    cam = o["cam_dist"]
    out = {n: max(kb, kb * (least_distance(o, n) - cam) / cam) for n in names}
    focus = o["focus"]
    if focus not in ("Earth", "Moon"):
        share = min(out["Earth"], out["Moon"]) / 2.0
        out["Earth"] = out["Moon"] = share
        return out
    near = kb * (cam - bodies.get(focus).radius_equatorial_km / scale.TRUE_KM_PER_UNIT) / cam
    apogee = positions.MOON_DISTANCE_KM[1]
    q_earth = positions.distance_bounds("Earth")[0]
    sun_to_caster = q_earth - apogee if focus == "Earth" else q_earth     # the Moon's or the Earth's least, from the Sun
    if focus == "Earth":
        out["Moon"] = 0.9 * near
    else:
        out["Earth"] = out["Moon"] = 0.45 * near
    out["Sun"] = min(out["Sun"], 0.1 * near * sun_to_caster / apogee)
    return out


def plan(o, name):
    return keyframes.plan_hermite_channels(trajectory(o, name), float(o["frame_start"]), float(o["frame_end"]),
                                           budgets(o)[name], anchor_frame=float(o["epoch_frame"]),
                                           period_frames=period_frames(o, name))


def estimate_values(o):
    """Key values all paths will write (ValueError naming tolerance_px / frame_end past the caps)."""
    b = budgets(o)
    return sum(keyframes.estimate_channels(trajectory(o, n), float(o["frame_start"]), float(o["frame_end"]),
                                           b[n], anchor_frame=float(o["epoch_frame"]),
                                           period_frames=period_frames(o, n))
               for n in b)
