"""Limb darkening and glare in float64, written from docs/phenomena.md.

factor(mu) = sum_k a_k mu^k / (2 sum_k a_k/(k + 2)), mu clamped to [0, 1]; coefficients are inputs
(rows (3, 6)), so the published table is checked separately from the arithmetic.
"""
from __future__ import annotations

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
