"""Kepler's equation E - e sin E = M, vectorised, accurate to 1e-15 rad for every 0 <= e < 1.

Method: F. L. Markley, "Kepler equation solver", Celest. Mech. Dyn. Astr. 63:101 (1995):
a cubic starter and one fifth-order correction (no iteration), followed by one Newton step
whose residual is formed without cancellation: E - e sin E - M is computed as
(1 - e) E + e (E - sin E) - M, with E - sin E from its series for |E| < 1, and the
derivative 1 - e cos E as (1 - e) + 2 e sin^2(E/2).  This is what makes the corner
e -> 1, M -> 0 (where naive Newton from E0 = M fails) as accurate as the rest.
M is reduced to [-pi, pi] with a two-part 2 pi, so for large |M| the result stays
within a few ulp of M.
"""
from __future__ import annotations

import numpy as np

TWO_PI_HI = 6.283185307179586          # float64 nearest 2 pi
TWO_PI_LO = 2.4492935982947064e-16     # 2 pi - TWO_PI_HI


def _e_minus_sin(E):
    """E - sin E without cancellation: series for |E| < 1, direct otherwise."""
    E = np.asarray(E, dtype=np.float64)
    small = np.abs(E) < 1.0
    x2 = E * E
    term = E * x2 / 6.0
    total = term.copy()
    for k in range(2, 10):              # 1/19! < 1e-17: enough for |E| < 1
        term = -term * x2 / ((2 * k) * (2 * k + 1))
        total = total + term
    return np.where(small, total, E - np.sin(E))


def _residual(E, e, M):
    return (1.0 - e) * E + e * _e_minus_sin(E) - M


def _derivative(E, e):
    s = np.sin(0.5 * E)
    return (1.0 - e) + 2.0 * e * s * s


def _markley(M, e):
    """Markley's starter and fifth-order correction for M in [0, pi]."""
    pi = np.pi
    alpha = (3 * pi * pi + 1.6 * pi * (pi - M) / (1 + e)) / (pi * pi - 6)
    d = 3 * (1 - e) + alpha * e
    q = 2 * alpha * d * (1 - e) - M * M
    r = 3 * alpha * d * (d - 1 + e) * M + M ** 3
    w = (np.abs(r) + np.sqrt(q ** 3 + r * r)) ** (2.0 / 3.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        E = (2 * r * w / (w * w + w * q + q * q) + M) / d
    E = np.where(M == 0, 0.0, E)
    f0 = _residual(E, e, M)
    f1 = _derivative(E, e)
    f2 = e * np.sin(E)
    f3 = 1.0 - f1
    f4 = -f2
    d3 = -f0 / (f1 - 0.5 * f0 * f2 / f1)
    d4 = -f0 / (f1 + 0.5 * d3 * f2 + d3 * d3 * f3 / 6.0)
    d5 = -f0 / (f1 + 0.5 * d4 * f2 + d4 * d4 * f3 / 6.0 + d4 ** 3 * f4 / 24.0)
    return E + d5


def reduce_angle(M):
    """(k, M - 2 pi k) with the remainder in [-pi, pi], computed with a two-part 2 pi."""
    M = np.asarray(M, dtype=np.float64)
    k = np.round(M / TWO_PI_HI)
    return k, (M - k * TWO_PI_HI) - k * TWO_PI_LO


def solve(M, e):
    """Eccentric anomaly E (rad) with E - e sin E = M, for any real M and 0 <= e < 1."""
    M = np.asarray(M, dtype=np.float64)
    e = np.asarray(e, dtype=np.float64)
    if not np.all(np.isfinite(M)):
        raise ValueError("M: every mean anomaly must be finite")
    if not np.all(np.isfinite(e)) or np.any(e < 0) or np.any(e >= 1):
        raise ValueError("e: eccentricity must be in [0, 1)")
    k, Mr = reduce_angle(M)
    sign = np.where(Mr < 0, -1.0, 1.0)
    Ma = np.abs(Mr)
    E = _markley(Ma, e)
    E = E - _residual(E, e, Ma) / _derivative(E, e)     # one careful Newton step
    E = np.clip(E, 0.0, np.pi)
    out = sign * E + k * TWO_PI_HI + k * TWO_PI_LO
    return out if out.ndim else float(out)
