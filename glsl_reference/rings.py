"""Saturn's rings in float64, written from docs/phenomena.md (not from the GLSL).

Lit side I/F = w P/4 mu0/(mu + mu0) (1 - exp(-tau (1/mu + 1/mu0))); unlit side
w P/4 mu0/(mu - mu0) (exp(-tau/mu) - exp(-tau/mu0)), its mu = mu0 limit w P/4 (tau/mu) exp(-tau/mu);
P = 8/(3 pi) (sin a + (pi - a) cos a), the Lambert sphere's phase function at phase angle a;
opacity 1 - exp(-tau/mu); mu = max(|n.V|, 1e-6), mu0 = |n.L| (1/mu0 floored the same way).
Planet shadow: overlap of the Sun's disc and the ellipsoid's disc in the space where the
ellipsoid is a unit sphere (MathWorld's circle-circle area).  Ring shadow: exp(-tau(r)/mu0) at the
radius where the ray toward the Sun crosses the ring plane.
Physical photometry (the block's optional "law" = (P0, B0, h)): P = P0 (1 - a/pi)^3.3 (1 + B0 / (1 + tan(a/2)/h))
instead of the Lambert sphere's (Dones et al. 1993's power law, Hapke's shadow-hiding surge).
The ring block is a dict: centre (3,), pole (3,), a, c, r_in, r_out, sun_radius, law (optional); table (n, 4).
"""
from __future__ import annotations

import numpy as np

MU_MIN = 1e-6


def _rows(x):
    return np.atleast_2d(np.asarray(x, dtype=np.float64))


def table_lookup(table, r, r_in, r_out):
    """rgb albedo and tau (n, 4) at radii r: linear between texel centres, zero outside [r_in, r_out]."""
    table = np.asarray(table, dtype=np.float64)
    n = table.shape[0]
    u = (np.asarray(r, dtype=np.float64) - r_in) / (r_out - r_in)
    x = np.clip(u * n - 0.5, 0.0, n - 1.0)
    i0 = np.floor(x).astype(int)
    i1 = np.minimum(i0 + 1, n - 1)
    f = (x - i0)[:, None]
    out = table[i0] * (1 - f) + table[i1] * f
    out[(u < 0) | (u > 1)] = 0.0
    return out


def reflectance(albedo, tau, mu_v, mu_s):
    """I/F (n, 3) of the layer from the two closed forms."""
    albedo, tau = _rows(albedo), np.asarray(tau, dtype=np.float64)
    mu = np.maximum(np.abs(mu_v), MU_MIN)
    mu0 = np.abs(mu_s)
    inv0 = 1.0 / np.maximum(mu0, MU_MIN)
    f = np.zeros(mu.shape)
    lit = (np.asarray(mu_v) * np.asarray(mu_s) >= 0) & (mu0 > 0)
    f[lit] = mu0[lit] / (mu[lit] + mu0[lit]) * (1.0 - np.exp(-tau[lit] * (1 / mu[lit] + inv0[lit])))
    back = ~lit & (mu0 > 0)
    m, m0, t, i0 = mu[back], np.maximum(mu0[back], MU_MIN), tau[back], inv0[back]
    with np.errstate(divide="ignore", invalid="ignore"):
        general = m0 / (m - m0) * (np.exp(-t / m) - np.exp(-t * i0))
    equal = np.abs(t / m - t * i0) < 1e-9 * np.maximum(1.0, t / m)
    f[back] = np.where(equal, t / m * np.exp(-t / m), general)
    # the closed form cancels badly when mu ~ mu0: use the series of (e^-x - e^-y)/(y - x) there
    x, y = t / m, t * i0
    near = np.abs(y - x) < 1e-4
    if np.any(near):
        d = (y - x)[near]
        f_idx = np.flatnonzero(back)[near]
        f[f_idx] = x[near] * np.exp(-x[near]) * (1 - d / 2 + d * d / 6)
    return 0.25 * albedo * f[:, None]


def lambert_sphere_phase(L, V):
    """8/(3 pi) (sin a + (pi - a) cos a), a the angle between L and V (rows)."""
    L, V = _rows(L), _rows(V)
    cos_a = np.einsum("ij,ij->i", L, V) / (np.linalg.norm(L, axis=1) * np.linalg.norm(V, axis=1))
    a = np.arctan2(np.linalg.norm(np.cross(L, V), axis=1), np.einsum("ij,ij->i", L, V))
    return 8.0 / (3.0 * np.pi) * (np.sin(a) + (np.pi - a) * cos_a)


def physical_phase(L, V, law):
    """P0 ((pi - a)/pi)^3.3 (1 + B0 / (1 + tan(a/2) / h)), a = acos(L.V) of unit rows."""
    p0, b0, h = law
    L, V = _rows(L), _rows(V)
    a = np.arccos(np.clip(np.einsum("ij,ij->i", L, V), -1.0, 1.0))
    surge = np.where(a < np.pi, b0 / (1.0 + np.tan(a / 2.0) / h), 0.0)
    return p0 * ((np.pi - a) / np.pi) ** 3.3 * (1.0 + surge)


def opacity(tau, mu_v):
    return 1.0 - np.exp(-np.asarray(tau, dtype=np.float64) / np.maximum(np.abs(mu_v), MU_MIN))


def overlap(R, r, d):
    """Hidden fraction of a disc of radius R by a disc of radius r at separation d (MathWorld form)."""
    R, r, d = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (R, r, d)))
    out = np.zeros(R.shape)
    for k in range(R.size):
        Rk, rk, dk = R.flat[k], r.flat[k], d.flat[k]
        if Rk <= 0:
            out.flat[k] = float(dk < rk)
        elif dk >= Rk + rk:
            out.flat[k] = 0.0
        elif dk <= abs(Rk - rk):
            out.flat[k] = min(1.0, (min(Rk, rk) / Rk) ** 2)
        else:
            c1 = np.clip((dk * dk + rk * rk - Rk * Rk) / (2 * dk * rk), -1, 1)
            c2 = np.clip((dk * dk + Rk * Rk - rk * rk) / (2 * dk * Rk), -1, 1)
            k4 = max(0.0, (-dk + rk + Rk) * (dk + rk - Rk) * (dk - rk + Rk) * (dk + rk + Rk))
            area = rk * rk * np.arccos(c1) + Rk * Rk * np.arccos(c2) - 0.5 * np.sqrt(k4)
            out.flat[k] = min(1.0, max(0.0, area / (np.pi * Rk * Rk)))
    return out


def _to_unit_sphere(v, pole, a, c):
    """Coordinates in a basis (e1, e2, pole) scaled by (1/a, 1/a, 1/c)."""
    pole = np.asarray(pole, dtype=np.float64)
    helper = np.array([1.0, 0.0, 0.0]) if abs(pole[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(pole, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(pole, e1)
    basis = np.stack([e1, e2, pole])
    return (_rows(v) @ basis.T) / np.array([a, a, c])


def planet_shadow(P, L, rg):
    """Visible fraction (n,) of the Sun from points P past the planet."""
    p = _to_unit_sphere(_rows(P) - rg["centre"], rg["pole"], rg["a"], rg["c"])
    d = _to_unit_sphere(L, rg["pole"], rg["a"], rg["c"])
    d = np.broadcast_to(d / np.linalg.norm(d, axis=1, keepdims=True), p.shape)
    dist = np.linalg.norm(p, axis=1)
    rho = np.arcsin(np.minimum(1.0, 1.0 / dist))
    cos_sep = np.clip(np.einsum("ij,ij->i", d, -p) / dist, -1, 1)
    # separation from the cross and dot products: acos loses everything below ~1e-8 rad
    sin_sep = np.linalg.norm(np.cross(d, -p), axis=1) / dist
    sep = np.arctan2(sin_sep, cos_sep)
    vis = 1.0 - overlap(np.full(dist.shape, rg["sun_radius"]), rho, sep)
    return np.where(dist > 1.0, vis, 0.0)


def ring_shadow(P, L, rg, table):
    """Sunlight fraction (n,) reaching P through the rings."""
    p = _rows(P) - rg["centre"]
    L = np.broadcast_to(_rows(L), p.shape)
    n = np.asarray(rg["pole"], dtype=np.float64)
    h, s = p @ n, L @ n
    ok = (h * s < 0) & (np.abs(h) < 4.0 * rg["r_out"] * np.abs(s))
    t = np.where(ok, -h / np.where(ok, s, 1.0), 0.0)
    hit = p + t[:, None] * L
    r = np.sqrt(np.maximum(0.0, np.einsum("ij,ij->i", hit, hit) - (hit @ n) ** 2))
    tau = table_lookup(table, r, rg["r_in"], rg["r_out"])[:, 3]
    return np.where(ok, np.exp(-tau / np.maximum(np.abs(s), MU_MIN)), 1.0)


def shade(P, V, L, rg, table):
    """(n, 4): rgb I/F (phase included) times the planet shadow, a opacity, for ring-plane points P."""
    P, V = _rows(P), _rows(V)
    L = np.broadcast_to(_rows(L), P.shape)
    n = np.asarray(rg["pole"], dtype=np.float64)
    p = P - rg["centre"]
    r = np.sqrt(np.maximum(0.0, np.einsum("ij,ij->i", p, p) - (p @ n) ** 2))
    s = table_lookup(table, r, rg["r_in"], rg["r_out"])
    mu_v, mu_s = V @ n, L @ n
    out = np.empty((P.shape[0], 4))
    law = rg.get("law")
    phase = lambert_sphere_phase(L, V) if law is None else physical_phase(L, V, law)
    out[:, :3] = reflectance(s[:, :3], s[:, 3], mu_v, mu_s) * (phase * planet_shadow(P, L, rg))[:, None]
    out[:, 3] = opacity(s[:, 3], mu_v)
    return out
