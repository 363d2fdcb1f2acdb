"""Reference frames: J2000 ecliptic <-> equatorial (ICRF), and ecliptic precession.

The scene frame is the mean ecliptic and equinox of J2000 (x to the equinox, z to the
ecliptic north pole).  The obliquity at J2000 is the IAU 1976 value 84381.448".
"""
from __future__ import annotations

import numpy as np

from .constants import OBLIQUITY_J2000, J2000

ARCSEC = np.pi / (180.0 * 3600.0)


def _rx(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rz(angle):
    """Rotation of vectors by `angle` (rad) about +z; angle may be an array (n,) -> (n, 3, 3)."""
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.moveaxis(np.array([[c, -s, z], [s, c, z], [z, z, o]]), (0, 1), (-2, -1))


# v_ecliptic = ECLIPTIC_FROM_EQUATORIAL @ v_equatorial
ECLIPTIC_FROM_EQUATORIAL = _rx(-OBLIQUITY_J2000)
EQUATORIAL_FROM_ECLIPTIC = ECLIPTIC_FROM_EQUATORIAL.T


def precession_to_j2000(jd_tt):
    """Matrices (n, 3, 3) taking mean-ecliptic-of-date vectors to the J2000 ecliptic.

    Meeus, Astronomical Algorithms ch. 21 (eq. 21.5-21.7, Lieske et al. 1977 angles) with
    the starting epoch J2000: eta (inclination of the ecliptic of date), Pi (its node) and
    p (general precession in longitude).
    """
    t = (np.asarray(jd_tt, dtype=np.float64) - J2000) / 36525.0
    eta = (47.0029 * t - 0.03302 * t**2 + 0.000060 * t**3) * ARCSEC
    big_pi = np.radians(174.876384) + (-869.8089 * t + 0.03536 * t**2) * ARCSEC
    p = (5029.0966 * t + 1.11113 * t**2 - 0.000006 * t**3) * ARCSEC
    # v_date = Rz(Pi + p) Q(eta) Rz(-Pi) v_j2000, Q(eta) = Rx(-eta); invert it.
    c, s = np.cos(eta), np.sin(eta)
    z, o = np.zeros_like(eta), np.ones_like(eta)
    q_t = np.moveaxis(np.array([[o, z, z], [z, c, -s], [z, s, c]]), (0, 1), (-2, -1))
    return rz(big_pi) @ q_t @ rz(-(big_pi + p))
