"""Scene-unit positions of the solar_system preset, float64, pure functions of the date.

The builder keys these offsets; the draw routine uses world_positions() in true scale, where
Blender's float32 transforms would step by 512 km at 30 AU.
"""
from __future__ import annotations

import math
from functools import cache

import numpy as np

from . import bodies, ephemeris, moon, scale
from .constants import AU_KM, J2000

# The Moon's geocentric distance never leaves 356,000 - 407,000 km (Meeus, Astronomical Algorithms
# ch. 50: extreme perigee 356,375 km and apogee 406,720 km over 1500-2500).
MOON_DISTANCE_KM = (356_000.0, 407_000.0)


def local_offsets(name, jd, scale_mode, focus="Sun"):
    """Offset (n, 3) of `name`'s System empty from its parent (the Earth's for the Moon, else the
    world origin) on 1-D TDB dates `jd`."""
    jd = np.atleast_1d(np.asarray(jd, dtype=np.float64))
    if name == "Moon":
        geo = ephemeris.position("Moon", jd, center="earth")
        return scale.satellite(geo, bodies.get("Earth").radius_equatorial_km, scale_mode)
    if scale_mode == "true":
        return ephemeris.relative_to(name, focus, jd) / scale.TRUE_KM_PER_UNIT
    return scale.heliocentric(ephemeris.position(name, jd), scale_mode)


def moon_rate(jd, scale_mode):
    """d local_offsets("Moon") / d jd (n, 3), scene units per day, from the series' own derivative
    (moon.geocentric_motion) on 1-D TDB dates, in blocks of ephemeris.BLOCK_DATES."""
    jd = ephemeris.dates(np.atleast_1d(np.asarray(jd, dtype=np.float64)))
    parts = np.array_split(jd, max(1, jd.size // ephemeris.BLOCK_DATES))
    earth_km = bodies.get("Earth").radius_equatorial_km
    return np.concatenate([scale.satellite_rate(*moon.geocentric_motion(part), earth_km, scale_mode)
                           for part in parts])


def world_positions(jd, scale_mode, focus="Sun"):
    """{body: (3,) world position} of every body at one TDB date, from one ephemeris pass."""
    jd = np.atleast_1d(np.asarray(jd, dtype=np.float64))[:1]
    helio = {n: ephemeris.position(n, jd)[0] for n in bodies.BODY_NAMES if n not in ("Sun", "Moon")}
    return world_positions_from(helio, ephemeris.position("Moon", jd, center="earth")[0], scale_mode, focus)


def world_positions_from(helio, geo_moon, scale_mode, focus="Sun"):
    """world_positions() from heliocentric km positions of the planets (`helio`, the Moon left out) and
    the Moon's geocentric one (the draw routine's per-window snapshots hand these over)."""
    helio = {n: p for n, p in helio.items() if n != "Moon"}
    helio["Sun"] = np.zeros(3)
    if scale_mode == "true":
        origin = helio[focus] if focus != "Moon" else helio["Earth"] + geo_moon
        out = {n: (p - origin) / scale.TRUE_KM_PER_UNIT for n, p in helio.items()}
    else:
        out = {n: scale.heliocentric(p, scale_mode) for n, p in helio.items()}
    out["Moon"] = out["Earth"] + scale.satellite(geo_moon, bodies.get("Earth").radius_equatorial_km, scale_mode)
    return out


def kepler_phase(name, jd0, days_per_frame):
    """(eccentricity, mean anomaly at jd0 in rad, mean motion in rad per frame) of a JPL Table 1
    orbit, or None for bodies without one; the key planner spaces keys uniformly in E with it."""
    orbit = bodies.get(name).orbit
    if not orbit or orbit.get("model") != "kepler":
        return None
    T = (jd0 - J2000) / 36525.0
    el, rt = np.asarray(orbit["t1"]), np.asarray(orbit["t1_rates"])
    mean_anomaly = math.radians((el[3] - el[4]) + (rt[3] - rt[4]) * T)      # L - varpi
    rate = math.radians(rt[3] - rt[4]) / 36525.0 * days_per_frame
    return float(el[1]), mean_anomaly, rate


def period_days(name):
    """Sidereal orbital period (days) from the mean-longitude rate; the Moon's is 27.32 days."""
    if name == "Moon":
        return 27.321661
    orbit = bodies.get(name).orbit
    return 36525.0 * 360.0 / orbit["t1_rates"][3]



# The Moon's orbit keeps within 5.3 degrees of the ecliptic (5.145 +- 0.15; Meeus ch. 47).
MOON_INCLINATION_DEG = 5.3


def _inclination_bound(name):
    """Greatest inclination (rad) of both JPL tables' elements with their rates over the model's range."""
    orbit = bodies.get(name).orbit
    lo, hi = ((r - J2000) / 36525.0 for r in ephemeris.TABLE2_RANGE)
    t = np.linspace(lo, hi, 601)
    return max(math.radians(float(np.max(np.abs(np.asarray(orbit[k])[2] + np.asarray(orbit[f"{k}_rates"])[2] * t))))
               for k in ("t1", "t2"))


@cache
def height_bound(name):
    """Greatest |z| in km (height above the J2000 ecliptic) that ephemeris.position(name, ..., model="auto")
    can give over its range: a (1 + e) sin(i) of the ellipses, widened as distance_bounds widens them
    (the Sun's barycentric offset, the Earth's offset from the barycentre, the fade); the Moon: the Earth's
    plus its apogee x sin(MOON_INCLINATION_DEG); the Sun: 0."""
    if name == "Sun":
        return 0.0
    if name == "Moon":
        return height_bound("Earth") + MOON_DISTANCE_KM[1] * math.sin(math.radians(MOON_INCLINATION_DEG))
    big_q = _ellipse_bounds(name)[1]
    return big_q * math.sin(_inclination_bound(name)) + (distance_bounds(name)[1] - big_q)


def _ellipse_bounds(name):
    """(least a (1 - e), greatest a (1 + e), greatest a) in km of both JPL tables' elements with their
    rates over the model's range, at every tenth of a century (each is a quadratic in time)."""
    orbit = bodies.get(name).orbit
    lo, hi = ((r - J2000) / 36525.0 for r in ephemeris.TABLE2_RANGE)
    t = np.linspace(lo, hi, 601)
    q, big_q, a_max = np.inf, 0.0, 0.0
    for table in ("t1", "t2"):
        el, rt = np.asarray(orbit[table]), np.asarray(orbit[f"{table}_rates"])
        a = (el[0] + rt[0] * t) * AU_KM
        e = el[1] + rt[1] * t
        q, big_q, a_max = min(q, float(np.min(a * (1 - e)))), max(big_q, float(np.max(a * (1 + e)))), max(
            a_max, float(np.max(a)))
    return q, big_q, a_max


@cache
def distance_bounds(name):
    """(least, greatest) heliocentric distance in km that ephemeris.position(name, ..., model="auto") can
    give anywhere in its range (3000 BC - 3000 AD), from the orbital elements rather than from dates.

    The ellipses' a (1 - e) and a (1 + e) (_ellipse_bounds), widened by what the model adds to them: the
    Sun's offset from the barycentre (at most sum a (1 + e) / mass ratio over the giant planets, 0.011 AU)
    for the orbits about the barycentre, the Earth's offset from the Earth-Moon barycentre (the Moon's
    greatest distance / (1 + EMRAT)), and 0.1 % of a for the fade between the tables (a mix of two points
    at least q from the Sun lies within their separation^2 / 8q of that: some 20,000 km at most).  The Moon:
    the Earth's bounds widened by its greatest geocentric distance; the Sun: (0, 0)."""
    if name == "Sun":
        return 0.0, 0.0
    if name == "Moon":
        lo, hi = distance_bounds("Earth")
        return max(0.0, lo - MOON_DISTANCE_KM[1]), hi + MOON_DISTANCE_KM[1]
    orbit = bodies.get(name).orbit
    q, big_q, a_max = _ellipse_bounds(name)
    widen = 1e-3 * a_max
    if orbit["frame"] == "barycentric":
        widen += sum(_ellipse_bounds(n)[1] / ratio for n, ratio in ephemeris._SUN_MASS_RATIO.items())
    if orbit["barycentre"]:
        widen += MOON_DISTANCE_KM[1] / (1.0 + bodies.EARTH_MOON_MASS_RATIO)
    return max(0.0, q - widen), big_q + widen
