"""The single-scattering atmosphere in float64, written from docs/phenomena.md.

I/F = pi * int [bR exp(-h/HR) PR + bMs exp(-h/HM) PM] exp(-tau_eye - tau_sun) dt along the view ray
inside the shell (stopping at the ground), tau_sun infinite where the planet hides the Sun; the
medium ends at the top of the shell.

- march(): the shader's scheme (midpoint samples; each step's source times exp(-tau) integrated
  across the step with its extinction constant, exp(-tau_before) (1 - exp(-dtau))/dtau; tau_sun
  read from the optical-depth table with bilinear interpolation), for checking the GPU in float32.
- exact(): the same integral by fine quadrature (a fine Simpson grid along the view ray, Gauss-
  Legendre panels along each ray to the Sun), for measuring the cheap scheme's discretisation error.
The atmosphere is a dict with radius, top, rayleigh (3,), rayleigh_height, mie_scattering,
mie_extinction, mie_height, mie_g (km, 1/km).
"""
from __future__ import annotations

import numpy as np


def _phases(cos_theta, g):
    pr = 3.0 / (16.0 * np.pi) * (1.0 + cos_theta ** 2)
    pm = 3.0 / (8.0 * np.pi) * (1 - g * g) * (1 + cos_theta ** 2) / (
        (2 + g * g) * (1 + g * g - 2 * g * cos_theta) ** 1.5)
    return pr, pm


def _segment(o, d, atm):
    """[t0, t1] of the ray inside the shell and above the ground, or None."""
    def roots(R):
        b = o @ d
        disc = b * b - (o @ o - R * R)
        if disc < 0:
            return None
        s = np.sqrt(disc)
        return -b - s, -b + s
    shell = roots(atm["top"])
    if shell is None or shell[1] <= 0:
        return None
    t0, t1 = max(shell[0], 0.0), shell[1]
    ground = roots(atm["radius"])
    if ground is not None and ground[0] > 0:
        t1 = min(t1, ground[0])
    return (t0, t1) if t1 > t0 else None


def lut_columns(lut, r, mu, atm):
    """Column densities (n, 2) read from the optical-depth table (rows x_r, columns v = 1 - sqrt(1 - x_mu)
    with Bruneton's x_mu), texel i at i/(n - 1), bilinear between texels."""
    lut = np.asarray(lut, dtype=np.float64)
    R, top = atm["radius"], atm["top"]
    H = np.sqrt(top ** 2 - R ** 2)
    rho = np.sqrt(np.maximum(0.0, r * r - R * R))
    d = np.maximum(0.0, -r * mu + np.sqrt(np.maximum(0.0, top * top - r * r * (1 - mu * mu))))
    x_mu = np.clip((d - (top - r)) / np.maximum(rho + H - (top - r), 1e-30), 0.0, 1.0)
    n_r, n_mu = lut.shape[:2]
    fx = np.clip((1.0 - np.sqrt(1.0 - x_mu)) * (n_mu - 1), 0, n_mu - 1)
    fy = np.clip(rho / H * (n_r - 1), 0, n_r - 1)
    x0, y0 = np.floor(fx).astype(int), np.floor(fy).astype(int)
    x1, y1 = np.minimum(x0 + 1, n_mu - 1), np.minimum(y0 + 1, n_r - 1)
    ax, ay = (fx - x0)[:, None], (fy - y0)[:, None]
    c = lut[..., :2]
    return (c[y0, x0] * (1 - ax) + c[y0, x1] * ax) * (1 - ay) + (c[y1, x0] * (1 - ax) + c[y1, x1] * ax) * ay


def _lit(x, sun, R):
    """True where the ray from x toward the Sun misses the planet."""
    r = np.linalg.norm(x, axis=-1)
    mu = (x @ sun) / r
    return ~((mu < 0) & (r * np.sqrt(np.maximum(0.0, 1 - mu * mu)) < R))


def march(o, d, sun, atm, samples, lut):
    """The shader's estimate, (n, 3), for rows of o, d (sun: (3,) or (n, 3)); lut: the table."""
    o, d = np.atleast_2d(o).astype(float), np.atleast_2d(d).astype(float)
    sun = np.broadcast_to(np.atleast_2d(sun).astype(float), o.shape)
    bR = np.asarray(atm["rayleigh"], dtype=np.float64)
    out = np.zeros((o.shape[0], 3))
    for k in range(o.shape[0]):
        seg = _segment(o[k], d[k], atm)
        if seg is None:
            continue
        h = (seg[1] - seg[0]) / samples
        t = seg[0] + (np.arange(samples) + 0.5) * h
        x = o[k] + t[:, None] * d[k]
        r = np.linalg.norm(x, axis=1)
        rhoR = np.exp(-(r - atm["radius"]) / atm["rayleigh_height"])
        rhoM = np.exp(-(r - atm["radius"]) / atm["mie_height"])
        dtau = (bR[None] * rhoR[:, None] + atm["mie_extinction"] * rhoM[:, None]) * h
        tau_before = np.cumsum(dtau, axis=0) - dtau
        # exp(-tau) integrated over the step with the step's extinction held constant
        through = np.where(dtau > 1e-4, -np.expm1(-dtau) / np.where(dtau > 1e-4, dtau, 1.0), 1.0 - 0.5 * dtau)
        mu = (x @ sun[k]) / r
        col = lut_columns(lut, r, mu, atm)
        tau_sun = bR[None] * col[:, :1] + atm["mie_extinction"] * col[:, 1:2]
        pr, pm = _phases(d[k] @ sun[k], atm["mie_g"])
        lit = _lit(x, sun[k], atm["radius"])
        f = (bR[None] * rhoR[:, None] * pr + atm["mie_scattering"] * rhoM[:, None] * pm) * \
            np.exp(-(tau_before + np.where(lit[:, None], tau_sun, 0.0))) * through
        out[k] = np.pi * np.sum(f[lit], axis=0) * h
    return out


_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)


def _exact_column(x, sun, atm):
    """Optical depth (m, 3) from points x (m, 3) toward the Sun to the top of the shell: Gauss-
    Legendre (16 nodes) on geometric panels from the start and, for rays going down, on both sides
    of the ray's lowest point."""
    bR = np.asarray(atm["rayleigh"], dtype=np.float64)
    b = x @ sun
    c = np.einsum("ij,ij->i", x, x) - atm["top"] ** 2
    s_max = -b + np.sqrt(np.maximum(0.0, b * b - c))
    s_low = np.clip(-b, 0.0, s_max)
    grade = np.concatenate([[0.0], np.geomspace(1e-6, 1.0, 30)])
    tau = np.zeros((x.shape[0], 3))
    for start, length in ((s_low, -s_low), (s_low, s_max - s_low)):
        for lo, hi in zip(grade[:-1], grade[1:]):
            s = start[:, None] + length[:, None] * (lo + (hi - lo) * (_GL_X + 1) / 2)[None, :]
            w = np.abs(length)[:, None] * ((hi - lo) / 2 * _GL_W)[None, :]
            p = x[:, None, :] + s[..., None] * sun
            h = np.linalg.norm(p, axis=-1) - atm["radius"]
            tau += (np.sum(w * np.exp(-h / atm["rayleigh_height"]), axis=1)[:, None] * bR[None]
                    + atm["mie_extinction"] * np.sum(w * np.exp(-h / atm["mie_height"]), axis=1)[:, None])
    return tau


def exact(o, d, sun, atm, steps=8000):
    """The integral by fine quadrature, (n, 3): composite Simpson with `steps` (even) intervals."""
    o, d = np.atleast_2d(o).astype(float), np.atleast_2d(d).astype(float)
    sun = np.broadcast_to(np.atleast_2d(sun).astype(float), o.shape)
    bR = np.asarray(atm["rayleigh"], dtype=np.float64)
    steps += steps % 2
    out = np.zeros((o.shape[0], 3))
    weights = np.ones(steps + 1)
    weights[1:-1:2], weights[2:-1:2] = 4.0, 2.0
    for k in range(o.shape[0]):
        seg = _segment(o[k], d[k], atm)
        if seg is None:
            continue
        t = np.linspace(seg[0], seg[1], steps + 1)
        h = (seg[1] - seg[0]) / steps
        x = o[k] + t[:, None] * d[k]
        r = np.linalg.norm(x, axis=1)
        rhoR = np.exp(-(r - atm["radius"]) / atm["rayleigh_height"])
        rhoM = np.exp(-(r - atm["radius"]) / atm["mie_height"])
        ext = bR[None] * rhoR[:, None] + atm["mie_extinction"] * rhoM[:, None]
        # optical depth from the eye: cumulative Simpson on pairs of intervals, trapezoid-corrected
        # at odd nodes (smooth on a grid of ~0.25 km, error O(h^4))
        tau_eye = np.zeros_like(ext)
        pair = h / 3.0 * (ext[0:-2:2] + 4 * ext[1:-1:2] + ext[2::2])
        tau_eye[2::2] = np.cumsum(pair, axis=0)
        half = h / 12.0 * (5 * ext[0:-2:2] + 8 * ext[1:-1:2] - ext[2::2])
        tau_eye[1::2] = tau_eye[0:-2:2] + half
        lit = _lit(x, sun[k], atm["radius"])
        tau_sun = np.zeros_like(ext)
        if np.any(lit):
            tau_sun[lit] = _exact_column(x[lit], sun[k], atm)
        pr, pm = _phases(d[k] @ sun[k], atm["mie_g"])
        f = (bR[None] * rhoR[:, None] * pr + atm["mie_scattering"] * rhoM[:, None] * pm) * \
            np.exp(-(tau_eye + tau_sun))
        f[~lit] = 0.0
        out[k] = np.pi * h / 3.0 * np.sum(weights[:, None] * f, axis=0)
    return out
