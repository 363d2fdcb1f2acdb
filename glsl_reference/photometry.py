"""The physical photometry of the solar_system preset in float64, written from docs/lighting.md.

Radiance factor (I/F) of a surface element, without its map:

    r = A * f(alpha) * D(mu0, mu)
    D = L * 2 mu0 / (mu0 + mu) + (1 - L) * mu0^k * mu^(k - 1)        (mu0 > 0 and mu > 0, else 0)
    f = 10^(-0.4 * sum_i c_i x^i), i = 1..6, x = min(alpha, alpha_max) / pi

L = 1 is Lommel-Seeliger, L = 0 and k = 1 Lambert, L = 0 Minnaert, 0 < L < 1 McEwen's lunar-Lambert.
disc_integral() is the disc-integrated I/F of any such law over the lit, visible disc (the
phase law's reference quadrature), in photometric latitude and longitude.
"""
from __future__ import annotations

import numpy as np


def disk(mu0, mu, L, k):
    mu0 = np.asarray(mu0, dtype=np.float64)
    mu = np.asarray(mu, dtype=np.float64)
    lit = (mu0 > 0) & (mu > 0)
    a = np.where(lit, mu0, 1.0)
    b = np.where(lit, mu, 1.0)
    value = L * 2.0 * a / (a + b) + (1.0 - L) * a ** k * b ** (k - 1.0)
    return np.where(lit, value, 0.0)


def phase(alpha, coefficients, alpha_max):
    """f(alpha), alpha in radians (held at alpha_max beyond it)."""
    x = np.minimum(np.asarray(alpha, dtype=np.float64), alpha_max) / np.pi
    magnitudes = sum(c * x ** (i + 1) for i, c in enumerate(coefficients))
    return 10.0 ** (-0.4 * magnitudes)


def reflectance(mu0, mu, alpha, *, scale, L, k, coefficients, alpha_max):
    """I/F of the law at one or many points (scale = A)."""
    return scale * phase(alpha, coefficients, alpha_max) * disk(mu0, mu, L, k)


def disc_integral(law, alpha, n=96):
    """(1 / pi) * integral of law(mu0, mu) over the projected disc (unit radius) at phase alpha (radians).

    Photometric coordinates: latitude b, longitude l from the sub-observer point toward the Sun, so
    mu = cos b cos l, mu0 = cos b cos(l - alpha), projected area mu cos b db dl, lit and visible for
    l in [alpha - pi/2, pi/2]; Gauss-Legendre in both."""
    alpha = float(alpha)
    x, w = np.polynomial.legendre.leggauss(n)
    b = 0.5 * np.pi * x
    wb = 0.5 * np.pi * w
    lo, hi = alpha - 0.5 * np.pi, 0.5 * np.pi
    if hi <= lo:
        return 0.0
    lon = lo + (hi - lo) * 0.5 * (x + 1.0)
    wl = (hi - lo) * 0.5 * w
    B, Lo = np.meshgrid(b, lon, indexing="ij")
    mu = np.cos(B) * np.cos(Lo)
    mu0 = np.cos(B) * np.cos(Lo - alpha)
    integrand = law(mu0, mu) * mu * np.cos(B)
    return float(wb @ integrand @ wl) / np.pi
