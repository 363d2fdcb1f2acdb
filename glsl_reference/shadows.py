"""Eclipse shadows in float64, written from the equations in docs/lighting.md ("Eclipses").

The covered part of the Sun's disc (angular radius R) by an occluder's disc (radius r) with
centres d apart is the lens area of two circles, here in the law-of-cosines form
    A = r^2 acos(x_r) + R^2 acos(x_R) - sqrt((-d+r+R)(d+r-R)(d-r+R)(d+r+R)) / 2,
    x_r = (d^2 + r^2 - R^2) / (2 d r),  x_R = (d^2 + R^2 - r^2) / (2 d R),
with the containment case pi min(R, r)^2 and no overlap beyond R + r.  Conventions: a point
inside the Sun sees all of it, a point inside an occluder none; an occluder whose centre is
farther than the Sun's hides nothing; occluders add their covered parts, visible >= 0; an
occluder of radius 0 is an unused slot; a point light (R = 0) is hidden where d < r.
Separation of directions: atan2(|a x b|, a.b).
"""
from __future__ import annotations

import numpy as np


def _lens(R, r, d):
    with np.errstate(divide="ignore", invalid="ignore"):
        xr = np.clip((d * d + r * r - R * R) / (2 * d * r), -1.0, 1.0)
        xR = np.clip((d * d + R * R - r * r) / (2 * d * R), -1.0, 1.0)
    k = (-d + r + R) * (d + r - R) * (d - r + R) * (d + r + R)
    return r * r * np.arccos(xr) + R * R * np.arccos(xR) - 0.5 * np.sqrt(np.maximum(k, 0.0))


def covered(R, r, d):
    """Covered part of the disc R, in [0, 1]; scalars or arrays that broadcast."""
    R, r, d = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (R, r, d)))
    point = R == 0.0
    Rs = np.where(point, 1.0, R)
    lens = np.clip(np.nan_to_num(_lens(Rs, r, d)) / (np.pi * Rs * Rs), 0.0, 1.0)
    inside = np.minimum(R, r) ** 2 / Rs ** 2
    out = np.where(d >= R + r, 0.0, np.where(d <= np.abs(R - r), inside, lens))
    return np.where(point, (d < r).astype(np.float64), out)


def angle_between(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def hidden_by(to_sun, sun_radius, to_occ, occ_radius):
    """Part of the Sun hidden by one sphere; vectors (..., 3) from the point to the centres."""
    to_sun, to_occ = np.asarray(to_sun, dtype=np.float64), np.asarray(to_occ, dtype=np.float64)
    sun_radius, occ_radius = np.asarray(sun_radius, dtype=np.float64), np.asarray(occ_radius, dtype=np.float64)
    ls, lo = np.sqrt(np.sum(to_sun ** 2, axis=-1)), np.sqrt(np.sum(to_occ ** 2, axis=-1))
    inside_sun, inside_occ = ls <= sun_radius, lo <= occ_radius
    R = np.arcsin(np.where(inside_sun, 0.0, sun_radius / np.where(ls > 0, ls, 1.0)))
    r = np.arcsin(np.where(inside_occ, 0.0, occ_radius / np.where(lo > 0, lo, 1.0)))
    part = covered(R, r, angle_between(to_sun, to_occ))
    part = np.where(lo > ls, 0.0, part)
    part = np.where(inside_occ, 1.0, part)
    return np.where((occ_radius <= 0.0) | inside_sun, 0.0, part)


def sunlight(points, sun_centre, sun_radius, occ_centres, occ_radii):
    """Visible part of the Sun from points (..., 3); occluders (k, 3) with radii (k,); one frame."""
    p = np.asarray(points, dtype=np.float64)
    total = np.zeros(p.shape[:-1])
    for c, rad in zip(np.reshape(occ_centres, (-1, 3)), np.reshape(occ_radii, (-1,))):
        total = total + hidden_by(np.asarray(sun_centre, dtype=np.float64) - p, sun_radius,
                                  np.asarray(c, dtype=np.float64) - p, rad)
    return np.maximum(1.0 - total, 0.0)
