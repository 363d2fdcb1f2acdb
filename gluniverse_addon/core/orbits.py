"""Orbit paths as float64 polylines from the core model, in the solar_system scene's world frame.

A path runs backwards in time from the body's place at `jd_tdb` (point 0, age 0) over one
period (planets: 360 degrees of mean longitude at the JPL Table 1 rate), or over `span_days`
for the Moon and for the Sun seen from a true-scale focus body (paths that are no ellipse):
- compressed scale: scale.heliocentric of each heliocentric position; the Moon as the Earth's
  place now plus scale.satellite of its geocentric positions (its path about the Earth);
- true scale: heliocentric positions minus the focus body's heliocentric position now, in
  scene units, so the Sun-centred ellipse stands where the Sun is in the frame.
Samples are uniform in time plus a geometric run near the body, so the line meets the body
within a small fraction of its radius even in close-ups.
"""
from __future__ import annotations

import math

import numpy as np

from . import bodies, ephemeris, scale

MOON_SIDEREAL_DAYS = 27.321661
DEFAULT_SAMPLES = 512
NEAR_SAMPLES = 32


def period_days(name: str) -> float:
    """Sidereal period (days): Table 1 mean-longitude rate for planets, 27.32 d for the Moon."""
    name = bodies.canonical(name)
    if name == "Moon":
        return MOON_SIDEREAL_DAYS
    orbit = bodies.get(name).orbit
    if not orbit or orbit.get("model") != "kepler":
        raise ValueError(f"body: {name!r} has no heliocentric orbit")
    return 36525.0 * 360.0 / float(orbit["t1_rates"][3])


def ages(samples: int = DEFAULT_SAMPLES) -> np.ndarray:
    """Fractions of the span behind the body, 0 (the body) to 1, increasing."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or not 16 <= samples <= 100_000:
        raise ValueError(f"samples: must be an integer within [16, 100000], got {samples!r}")
    near = np.geomspace(1e-7, 1.0 / samples, NEAR_SAMPLES)
    return np.unique(np.concatenate([[0.0], near, np.linspace(0.0, 1.0, samples + 1)]))


def _world(name, jd, mode, focus, jd_now):
    """Scene world positions (n, 3) of `name` on dates `jd` (see the module docstring)."""
    if name == "Moon":
        geo = ephemeris.position("Moon", jd, center="earth")
        earth_now = _world("Earth", np.array([jd_now]), mode, focus, jd_now)[0]
        return earth_now + scale.satellite(geo, bodies.get("Earth").radius_equatorial_km, mode)
    helio = ephemeris.position(name, jd)
    if mode == "true":
        origin = ephemeris.position(focus, np.array([jd_now]))[0] if focus != "Sun" else np.zeros(3)
        return (helio - origin) / scale.TRUE_KM_PER_UNIT
    return scale.heliocentric(helio, mode)


def path(name, jd_tdb, *, mode="compressed", focus="Sun", span_days=None, samples=DEFAULT_SAMPLES):
    """(age (m,), points (m, 3) float64): the path of `name` behind it up to `jd_tdb`.

    mode: "compressed" or "true" (the solar_system preset's scales); focus: the true-scale
    origin body.  span_days: defaults to one period; the Moon and the Sun (in true scale about
    another focus) use it as given, at least one period (a month; a year of the focus).
    The Sun in a Sun-centred scene has no path: (empty, empty).
    """
    name = bodies.canonical(name)
    focus = bodies.canonical(focus, "focus")
    scale.check_mode(mode)
    if mode == "classic":
        raise ValueError("mode: orbit paths exist for 'compressed' and 'true' scale")
    if not math.isfinite(jd_tdb):
        raise ValueError(f"jd_tdb: must be finite, got {jd_tdb!r}")
    if span_days is not None and not (math.isfinite(span_days) and span_days > 0):
        raise ValueError(f"span_days: must be > 0, got {span_days!r}")
    age = ages(samples)
    if name == "Sun":
        if mode != "true" or focus == "Sun":
            return np.zeros(0), np.zeros((0, 3))
        span = max(span_days or 0.0, period_days(focus) if focus != "Moon" else 365.25)
        jd = jd_tdb - age * span
        return age, -ephemeris.relative_to(focus, "Sun", jd) / scale.TRUE_KM_PER_UNIT
    if name == "Moon":
        span = max(span_days or 0.0, MOON_SIDEREAL_DAYS)
    else:
        span = period_days(name)
    jd = jd_tdb - age * span
    return age, _world(name, jd, mode, focus, jd_tdb)
