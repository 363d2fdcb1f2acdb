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


def _relative(name, jd, mode, focus):
    """Positions (n, 3) on dates `jd` relative to the path's anchor (see _anchor): scaled
    heliocentric for planets, scaled geocentric for the Moon, minus the focus for the Sun."""
    if name == "Moon":
        geo = ephemeris.position("Moon", jd, center="earth")
        return scale.satellite(geo, bodies.get("Earth").radius_equatorial_km, mode)
    if name == "Sun":
        return -ephemeris.relative_to(focus, "Sun", jd) / scale.TRUE_KM_PER_UNIT
    return scale.heliocentric(ephemeris.position(name, jd), mode)


def _anchor(name, jd_now, mode, focus):
    """World offset (3,) of the path at jd_now: the Earth's place for the Moon, minus the
    focus body's heliocentric place for planets in true scale, else zero."""
    if name == "Moon":
        return _relative("Earth", np.array([jd_now]), mode, focus)[0] + _anchor("Earth", jd_now, mode, focus)
    if mode == "true" and focus != "Sun" and name != "Sun":
        return -ephemeris.position(focus, np.array([jd_now]))[0] / scale.TRUE_KM_PER_UNIT
    return np.zeros(3)


def _anchors(name, jds, mode, focus):
    """_anchor on 1-D dates at once: (n, 3)."""
    if name == "Moon":
        return _relative("Earth", jds, mode, focus) + _anchors("Earth", jds, mode, focus)
    if mode == "true" and focus != "Sun" and name != "Sun":
        return -ephemeris.position(focus, jds) / scale.TRUE_KM_PER_UNIT
    return np.zeros((len(jds), 3))


def _check(name, jd_tdb, mode, focus, span_days):
    name = bodies.canonical(name)
    focus = bodies.canonical(focus, "focus")
    scale.check_mode(mode)
    if mode == "classic":
        raise ValueError("mode: orbit paths exist for 'compressed' and 'true' scale")
    if not math.isfinite(jd_tdb):
        raise ValueError(f"jd_tdb: must be finite, got {jd_tdb!r}")
    if span_days is not None and not (math.isfinite(span_days) and span_days > 0):
        raise ValueError(f"span_days: must be > 0, got {span_days!r}")
    if name == "Sun":
        if mode != "true" or focus == "Sun":
            return name, focus, None
        return name, focus, max(span_days or 0.0, period_days(focus) if focus != "Moon" else 365.25)
    if name == "Moon":
        return name, focus, max(span_days or 0.0, MOON_SIDEREAL_DAYS)
    return name, focus, period_days(name)


def path(name, jd_tdb, *, mode="compressed", focus="Sun", span_days=None, samples=DEFAULT_SAMPLES):
    """(age (m,), points (m, 3) float64): the path of `name` behind it up to `jd_tdb`.

    mode: "compressed" or "true" (the solar_system preset's scales); focus: the true-scale
    origin body.  span_days: defaults to one period; the Moon and the Sun (in true scale about
    another focus) use it as given, at least one period (a month; a year of the focus).
    The Sun in a Sun-centred scene has no path: (empty, empty).
    """
    name, focus, span = _check(name, jd_tdb, mode, focus, span_days)
    age = ages(samples)
    if span is None:
        return np.zeros(0), np.zeros((0, 3))
    return age, _relative(name, jd_tdb - age * span, mode, focus) + _anchor(name, jd_tdb, mode, focus)


class PathCache:
    """path() for frame after frame at little cost: the samples older than the near run sit on a
    date grid (span / samples apart) computed once for a window of dates and reused while the
    date moves inside it; the body's place and the near run are computed fresh each call.
    Same curve as path(), sampled at grid dates instead of at fixed ages."""

    def __init__(self, samples=DEFAULT_SAMPLES, margin=0.25):
        ages(samples)                                   # validates
        self.samples, self.margin = int(samples), float(margin)
        self._grids = {}

    def path(self, name, jd_tdb, *, mode="compressed", focus="Sun", span_days=None):
        name, focus, span = _check(name, jd_tdb, mode, focus, span_days)
        if span is None:
            return np.zeros(0), np.zeros((0, 3))
        step, near, grid, k_lo, k_hi = self._grid(name, mode, focus, span, jd_tdb, jd_tdb)
        fresh_age = np.concatenate([[0.0], near])
        fresh = _relative(name, jd_tdb - fresh_age * span, mode, focus)
        return self._assemble(jd_tdb, span, step, grid, fresh_age, fresh, _anchor(name, jd_tdb, mode, focus))

    def paths(self, name, jds, *, mode="compressed", focus="Sun", span_days=None):
        """[path(name, jd) for jd in jds], the ephemeris asked once for all of them (the fresh samples and
        anchors of every date in one vectorised call): frames of a window at the cost of about one."""
        jds = [float(j) for j in jds]
        if not jds:
            return []
        name, focus, span = _check(name, min(jds), mode, focus, span_days)
        _check(name, max(jds), mode, focus, span_days)
        if span is None:
            return [(np.zeros(0), np.zeros((0, 3))) for _ in jds]
        step, near, grid, _, _ = self._grid(name, mode, focus, span, min(jds), max(jds))
        fresh_age = np.concatenate([[0.0], near])
        dates = np.array(jds)[:, None] - fresh_age[None, :] * span
        fresh = _relative(name, dates.ravel(), mode, focus).reshape(len(jds), len(fresh_age), 3)
        anchors = _anchors(name, np.array(jds), mode, focus)
        return [self._assemble(jd, span, step, grid, fresh_age, f, a) for jd, f, a in zip(jds, fresh, anchors)]

    def _grid(self, name, mode, focus, span, jd_first, jd_last):
        """(step, near ages, grid, k_lo, k_hi of jd_first): the date grid, made to cover both dates."""
        step = span / self.samples
        near = np.geomspace(1e-7, 1.0 / self.samples, NEAR_SAMPLES)
        k_lo = math.ceil((jd_first - span) / step)
        k_hi = math.floor((jd_last - near[-1] * span) / step)
        key = (name, mode, focus, span)
        grid = self._grids.get(key)
        if grid is None or k_lo < grid[0] or k_hi >= grid[0] + len(grid[1]):
            pad = int(self.margin * self.samples)
            first = k_lo - pad
            count = k_hi - k_lo + 1 + 2 * pad
            dates = (first + np.arange(count)) * step
            if len(self._grids) > 64:
                self._grids.clear()
            grid = self._grids[key] = (first, _relative(name, dates, mode, focus))
        return step, near, grid, k_lo, k_hi

    @staticmethod
    def _assemble(jd_tdb, span, step, grid, fresh_age, fresh, anchor):
        near_end = fresh_age[-1]
        k_lo = math.ceil((jd_tdb - span) / step)
        k_hi = math.floor((jd_tdb - near_end * span) / step)
        old = grid[1][k_lo - grid[0]:k_hi - grid[0] + 1][::-1]          # newest first
        old_age = (jd_tdb - np.arange(k_hi, k_lo - 1, -1) * step) / span
        age = np.concatenate([fresh_age, old_age])
        pts = np.concatenate([fresh, old]) + anchor
        order = np.argsort(age, kind="stable")
        return age[order], pts[order]
