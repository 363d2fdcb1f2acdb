"""Limb darkening, the Sun's colour and the glare in float64, written from docs/phenomena.md.

factor(mu) = sum_k a_k mu^k / (2 sum_k a_k/(k + 2)), mu clamped to [0, 1]; coefficients are inputs
(rows (3, 6)), so the published table is checked separately from the arithmetic.  sun_colour() integrates
the spectrum itself (1 nm, the CIE's 1 nm table, the sRGB matrix derived from the primaries) where the
core sums a 5 nm table into six polynomial coefficients.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def factor(mu, coefficients):
    a = np.asarray(coefficients, dtype=np.float64)
    m = np.clip(np.asarray(mu, dtype=np.float64), 0.0, 1.0)
    mean = np.array([2.0 * sum(row[k] / (k + 2) for k in range(6)) for row in a])
    poly = np.stack([np.polynomial.polynomial.polyval(m, row) for row in a], axis=-1)
    return poly / mean


def glare(theta, radius, strength, extent):
    theta = np.asarray(theta, dtype=np.float64)
    out = np.zeros(theta.shape)
    if strength <= 0:
        return out
    x = theta / radius
    sel = (x > 1) & (x < extent)
    out[sel] = strength * (x[sel] ** -2 - extent ** -2) / (1 - extent ** -2)
    return out


def _srgb_matrix():
    """XYZ -> linear sRGB, derived from the sRGB primaries and D65 chromaticities (IEC 61966-2-1)."""
    xy = np.array([[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]])
    primaries = np.stack([xy[:, 0] / xy[:, 1], np.ones(3), (1 - xy.sum(axis=1)) / xy[:, 1]])    # columns: X, Y, Z
    white = np.array([0.3127 / 0.3290, 1.0, (1 - 0.3127 - 0.3290) / 0.3290])
    rgb_to_xyz = primaries * np.linalg.solve(primaries, white)[None, :]
    return np.linalg.inv(rgb_to_xyz)


def sun_colour(mu, table, temperature_k):
    """Linear sRGB (n, 3) of the Sun's disc at mu: the spectral integral over the CIE table's 360-830 nm
    at 1 nm (trapezoid) of Planck(lambda, T) I(lambda, mu) / (disc mean of I(lambda)), I from the
    Neckel & Labs rows `table` (wavelength nm, a0 .. a5, ...) interpolated linearly in wavelength,
    divided by the luminance of the same integral with the factor 1 (the disc mean)."""
    cie = np.loadtxt(Path(__file__).with_name("cie1931_2deg_1nm.csv"), delimiter=",", comments="#")
    lam, cmf = cie[:, 0], cie[:, 1:]
    rows = np.asarray(table, dtype=np.float64)
    m = np.clip(np.atleast_1d(np.asarray(mu, dtype=np.float64)), 0.0, 1.0)
    at_rows = np.stack([np.polynomial.polynomial.polyval(m, r[1:7]) for r in rows])            # (rows, n)
    means = np.array([2.0 * sum(r[1 + k] / (k + 2) for k in range(6)) for r in rows])
    intensity = np.stack([np.interp(lam, rows[:, 0], at_rows[:, i]) for i in range(len(m))])  # (n, lam)
    mean = np.interp(lam, rows[:, 0], means)
    x = lam * 1e-9
    planck = 2 * 6.62607015e-34 * 299792458.0 ** 2 / x ** 5 / np.expm1(1.438776877e-2 / (x * temperature_k))
    xyz = np.trapz((planck * intensity / mean)[:, :, None] * cmf[None], lam, axis=1)
    return xyz @ _srgb_matrix().T / np.trapz(planck * cmf[:, 1], lam)
