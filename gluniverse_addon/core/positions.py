"""Scene-unit positions of the solar_system preset, float64, pure functions of the date.

The builder keys these offsets; the draw routine uses world_positions() in true scale, where
Blender's float32 transforms would step by 512 km at 30 AU.
"""
from __future__ import annotations

import math

import numpy as np

from . import bodies, ephemeris, scale
from .constants import J2000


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


def world_positions(jd, scale_mode, focus="Sun"):
    """{body: (3,) world position} of every body at one TDB date, from one ephemeris pass."""
    jd = np.atleast_1d(np.asarray(jd, dtype=np.float64))[:1]
    helio = {n: ephemeris.position(n, jd)[0] for n in bodies.BODY_NAMES if n not in ("Sun", "Moon")}
    helio["Sun"] = np.zeros(3)
    geo_moon = ephemeris.position("Moon", jd, center="earth")[0]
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
