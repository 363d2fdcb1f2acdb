"""Body orientation from the IAU WGCCRE rotation elements, in the J2000 ecliptic frame.

The body's north pole points to (ra0, dec0) in the ICRF; the prime meridian lies at angle
W east of the node Q of the body equator on the ICRF equator (Q at right ascension ra0 + 90).
"""
from __future__ import annotations

import numpy as np

from . import bodies
from .constants import J2000
from .frames import ECLIPTIC_FROM_EQUATORIAL



def elements(body, jd_tdb):
    """(ra0, dec0, W) in degrees, each (n,), including the periodic terms of the data file."""
    r = bodies.get(body).rotation
    jd = np.atleast_1d(np.asarray(jd_tdb, dtype=np.float64))
    if not np.all(np.isfinite(jd)):
        raise ValueError("jd_tdb: every date must be finite")
    d = jd - J2000
    T = d / 36525.0
    ra = r.ra0 + r.ra_rate * T
    dec = r.dec0 + r.dec_rate * T
    w = r.w0 + r.w_rate * d + r.w_quad * d * d
    if r.periodic:
        p = r.periodic
        t = d if p["arg_unit"] == "day" else T
        args = np.radians(np.asarray(p["arg_deg"])[None, :] + np.asarray(p["arg_rate"])[None, :] * t[:, None])
        ra = ra + np.sin(args) @ np.asarray(p["ra_sin"])
        dec = dec + np.cos(args) @ np.asarray(p["dec_cos"])
        w = w + np.sin(args) @ np.asarray(p["w_sin"])
    return ra, dec, w


def orientation_many(body, jd_tdb):
    """Body-fixed axes (n, 3, 3) in the J2000 ecliptic: columns are the body's x, y, z axes."""
    ra, dec, w = (np.radians(a) for a in elements(body, jd_tdb))
    pole = np.stack([np.cos(dec) * np.cos(ra), np.cos(dec) * np.sin(ra), np.sin(dec)], axis=-1)
    node = np.stack([-np.sin(ra), np.cos(ra), np.zeros_like(ra)], axis=-1)
    across = np.cross(pole, node)
    x = node * np.cos(w)[:, None] + across * np.sin(w)[:, None]
    y = np.cross(pole, x)
    axes_eq = np.stack([x, y, pole], axis=-1)                 # columns x, y, z
    return np.einsum("ij,njk->nik", ECLIPTIC_FROM_EQUATORIAL, axes_eq)


def orientation(body, jd_tdb):
    """Body-fixed axes (3, 3) at one date: columns are the body's x, y, z axes (J2000 ecliptic)."""
    return orientation_many(body, float(jd_tdb))[0]


def sidereal_period_days(body) -> float:
    """Rotation period from the prime-meridian rate; negative for retrograde rotation."""
    return 360.0 / bodies.get(body).rotation.w_rate
