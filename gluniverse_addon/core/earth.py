"""The Earth's orientation to metres on the ground: ITRS axes in the J2000 ecliptic.

With pyerfa (`import erfa`): the IAU 2006/2000A celestial-to-terrestrial matrix `c2t06a`,
Earth Rotation Angle from UT1, no polar motion (at most ~0.3" = 10 m on the ground).
Without it, a NumPy fallback: ERA and GMST (IAU 2006 polynomial), IAU 1976 precession and the
four largest nutation terms (Meeus ch. 22): within 0.34" (11 m on the ground) of erfa over
1900-2050 (tested), at 4.7x the cost (240 us against 51 us per date).
Time: UT1 = TT - Delta-T (core.timescale; UTC is taken as UT1), TT = TDB - (TDB - TT).
The WGCCRE formula of core.rotation (W on TDB days, no nutation) is up to 10.4 km off over
1900-2050 and 9.0 km in April 2024 (docs/core.md): not good enough to place a shadow.
"""
from __future__ import annotations

import numpy as np

from . import timescale
from .constants import J2000, SECONDS_PER_DAY
from .frames import ARCSEC, ECLIPTIC_FROM_EQUATORIAL


def _erfa():
    try:
        import erfa
    except ImportError:
        return None
    return erfa


def ut1_tt(jd_tdb):
    """(UT1, TT) Julian dates, each (n,), from TDB dates."""
    jd = np.atleast_1d(np.asarray(jd_tdb, dtype=np.float64))
    if jd.ndim != 1 or not np.all(np.isfinite(jd)):
        raise ValueError("jd_tdb: expected finite dates (a number or a 1-D array)")
    tt = np.array([t - timescale.tdb_minus_tt(t) / SECONDS_PER_DAY for t in jd])
    dt = np.array([timescale.delta_t(timescale._decimal_year(t)) for t in tt])
    return tt - dt / SECONDS_PER_DAY, tt


def _r1(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.moveaxis(np.array([[o, z, z], [z, c, s], [z, -s, c]]), (0, 1), (-2, -1))


def _r2(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.moveaxis(np.array([[c, z, -s], [z, o, z], [s, z, c]]), (0, 1), (-2, -1))


def _r3(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.moveaxis(np.array([[c, s, z], [-s, c, z], [z, z, o]]), (0, 1), (-2, -1))


def celestial_to_terrestrial_numpy(ut1, tt):
    """(n, 3, 3) GCRS -> ITRS without erfa: R3(GAST) N P (frame bias and polar motion left out)."""
    t = (tt - J2000) / 36525.0
    era = 2 * np.pi * ((0.7790572732640 + 0.00273781191135448 * (ut1 - J2000) + (ut1 % 1.0)) % 1.0)
    gmst = era + (0.014506 + 4612.156534 * t + 1.3915817 * t**2 - 0.00000044 * t**3
                  - 0.000029956 * t**4) * ARCSEC
    zeta = (2306.2181 * t + 0.30188 * t**2 + 0.017998 * t**3) * ARCSEC
    z = (2306.2181 * t + 1.09468 * t**2 + 0.018203 * t**3) * ARCSEC
    theta = (2004.3109 * t - 0.42665 * t**2 - 0.041833 * t**3) * ARCSEC
    P = _r3(-z) @ _r2(theta) @ _r3(-zeta)
    omega = np.radians(125.04452 - 1934.136261 * t)
    L, Lm = np.radians(280.4665 + 36000.7698 * t), np.radians(218.3165 + 481267.8813 * t)
    dpsi = (-17.20 * np.sin(omega) - 1.32 * np.sin(2 * L) - 0.23 * np.sin(2 * Lm)
            + 0.21 * np.sin(2 * omega)) * ARCSEC
    deps = (9.20 * np.cos(omega) + 0.57 * np.cos(2 * L) + 0.10 * np.cos(2 * Lm)
            - 0.09 * np.cos(2 * omega)) * ARCSEC
    eps = (84381.448 - 46.8150 * t - 0.00059 * t**2 + 0.001813 * t**3) * ARCSEC
    N = _r1(-(eps + deps)) @ _r3(-dpsi) @ _r1(eps)
    return _r3(gmst + dpsi * np.cos(eps)) @ N @ P


def celestial_to_terrestrial(jd_tdb, use_erfa=True):
    """(n, 3, 3) matrices taking ICRS (GCRS) vectors to the ITRS (the Earth's body-fixed frame)."""
    ut1, tt = ut1_tt(jd_tdb)
    erfa = _erfa() if use_erfa else None
    if erfa is None:
        return celestial_to_terrestrial_numpy(ut1, tt)
    whole_ut, whole_tt = np.floor(ut1), np.floor(tt)
    m = erfa.c2t06a(whole_tt, tt - whole_tt, whole_ut, ut1 - whole_ut, 0.0, 0.0)
    return np.asarray(m).reshape(-1, 3, 3)


def orientation_many(jd_tdb, use_erfa=True):
    """Earth-fixed axes (n, 3, 3) in the J2000 ecliptic (columns x, y, z), like core.rotation."""
    c2t = celestial_to_terrestrial(jd_tdb, use_erfa)
    return np.einsum("ij,nkj->nik", ECLIPTIC_FROM_EQUATORIAL, c2t)


def orientation(jd_tdb, use_erfa=True):
    """Earth-fixed axes (3, 3) at one date."""
    return orientation_many(float(jd_tdb), use_erfa)[0]
