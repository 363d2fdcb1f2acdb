"""Scene scale: km and real radii to Blender units, three modes.

- "classic": the 2016 numbers, used only by the geocentric and heliocentric presets.
- "true": one factor, TRUE_KM_PER_UNIT km per Blender unit, for positions and radii alike.
  float32 (Blender's storage) spaces values 16 km apart at 1 AU and 512 km at 30 AU, so the
  scene puts a focus body at the origin and keys everything relative to it (in float64 here).
- "compressed": every body visible in one frame.  Directions (Sun -> planet, planet -> moon)
  are kept; distances and radii go through monotone power laws:
    distance from the Sun   r' = COMPRESSED_AU_UNITS * (r / 1 AU) ** 0.5
    radius                  R' = COMPRESSED_EARTH_UNITS * (R / R_earth) ** 0.4
    moon from its planet    d' = R'_planet * (d / R_planet) ** 0.4
"""
from __future__ import annotations

import numpy as np

from .constants import AU_KM, SCALES as MODES

EARTH_RADIUS_KM = 6378.1366
TRUE_KM_PER_UNIT = 1000.0
COMPRESSED_AU_UNITS = 20.0
COMPRESSED_EARTH_UNITS = 1.0
DISTANCE_POWER = 0.5
RADIUS_POWER = 0.4


def check_mode(mode):
    if mode not in MODES:
        raise ValueError(f"scale: must be one of {MODES}, got {mode!r}")
    return mode


def radius(radius_km, mode):
    """Scene radius of a body of radius `radius_km`."""
    if check_mode(mode) == "true":
        return radius_km / TRUE_KM_PER_UNIT
    if mode == "compressed":
        return COMPRESSED_EARTH_UNITS * (radius_km / EARTH_RADIUS_KM) ** RADIUS_POWER
    raise ValueError("scale: 'classic' radii come from the classic scene data")


def _along(vectors_km, law):
    v = np.asarray(vectors_km, dtype=np.float64)
    r = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = np.where(r > 0, v / r, 0.0)
    return unit * law(r)


def heliocentric(vectors_km, mode):
    """Scene offset from the Sun of heliocentric vectors (…, 3) km."""
    if check_mode(mode) == "true":
        return np.asarray(vectors_km, dtype=np.float64) / TRUE_KM_PER_UNIT
    return _along(vectors_km, lambda r: COMPRESSED_AU_UNITS * (r / AU_KM) ** DISTANCE_POWER)


def satellite(vectors_km, planet_radius_km, mode):
    """Scene offset of a moon from its planet, from planet-centred vectors (…, 3) km."""
    if check_mode(mode) == "true":
        return np.asarray(vectors_km, dtype=np.float64) / TRUE_KM_PER_UNIT
    planet_r = radius(planet_radius_km, mode)
    return _along(vectors_km, lambda d: planet_r * (d / planet_radius_km) ** RADIUS_POWER)


def satellite_rate(vectors_km, rates_km, planet_radius_km, mode):
    """The rate of satellite(vectors_km) for vectors moving at rates_km (…, 3), per the rates' unit of time:
    compressed, d' = R' (d / R)^p along the unit vector u has the rate (d' / d) (v - (1 - p) u (u . v))."""
    v = np.asarray(rates_km, dtype=np.float64)
    if check_mode(mode) == "true":
        return v / TRUE_KM_PER_UNIT
    g = np.asarray(vectors_km, dtype=np.float64)
    d = np.linalg.norm(g, axis=-1, keepdims=True)
    u = g / d
    gain = radius(planet_radius_km, mode) * (d / planet_radius_km) ** RADIUS_POWER / d
    return gain * (v - (1.0 - RADIUS_POWER) * u * np.sum(u * v, axis=-1, keepdims=True))
