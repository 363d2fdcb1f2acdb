"""The GL-Universe lighting equations in float64, written from docs/lighting.md.

color = Me*T + Ga*Ma*T + att * (La*Ma*T + Md*T*Lc*max(N.L, 0) + Ms*Lc*spec)

All colours are linear RGB and nothing is clamped.  Hard cases follow the
conventions of the documentation: a degenerate normal (|n|^2 <= 1e-20) is the
zero vector, a light at the shaded point gives L = 0 and att = 1/kc, a viewer
exactly opposite the light (|L + V|^2 <= 1e-12) gives no Blinn-Phong highlight,
and spec = x**alpha only where N.L > 0 and x > 0.
"""
from __future__ import annotations

import numpy as np

NORMAL_EPS2 = 1e-20
HALF_EPS2 = 1e-12
MODELS = ("blinn", "phong")


def _finite(name, a):
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: every value must be finite")
    return a


def _vec3(name, value, *, colour=False):
    a = np.asarray(value, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"{name}: expected 3 numbers, got shape {a.shape}")
    _finite(name, a)
    if colour and np.any(a < 0):
        raise ValueError(f"{name}: colour components must be >= 0")
    return a


def _scalar(name, value, lo=0.0):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    if not np.isfinite(x):
        raise ValueError(f"{name}: must be finite")
    if x < lo:
        raise ValueError(f"{name}: must be >= {lo}, got {x}")
    return x


def _samples(name, value, n=None):
    a = np.asarray(value, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name}: expected an array of shape (n, 3), got {a.shape}")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{name}: has {a.shape[0]} rows, P has {n}")
    return _finite(name, a)


def _unit_rows(v, eps2=0.0):
    """Rows of v divided by their length; rows with |v|^2 <= eps2 become 0."""
    n2 = np.einsum("ij,ij->i", v, v)
    ok = n2 > eps2
    out = np.zeros_like(v)
    out[ok] = v[ok] / np.sqrt(n2[ok])[:, None]
    return out


def terms(P, N, T, *, eye, light, material, global_ambient, model="blinn"):
    """The three parts of the colour, each (n, 3): base (emissive and ambient), diffuse, specular."""
    P = _samples("P", P)
    n = P.shape[0]
    N = _samples("N", N, n)
    T = _samples("T", T, n)
    if np.any(T < 0):
        raise ValueError("T: texture colours must be >= 0")
    if model not in MODELS:
        raise ValueError(f"model: must be one of {MODELS}, got {model!r}")
    eye = _vec3("eye", eye)
    ga = _vec3("global_ambient", global_ambient, colour=True)
    try:
        lpos = _vec3("light.position", light["position"])
        la = _vec3("light.ambient", light["ambient"], colour=True)
        lc = _vec3("light.color", light["color"], colour=True)
        kc = _scalar("light.kc", light["kc"])
        kl = _scalar("light.kl", light["kl"])
        kq = _scalar("light.kq", light["kq"])
        directional = bool(light["directional"])
        me = _vec3("material.emissive", material["emissive"], colour=True)
        ma = _vec3("material.ambient", material["ambient"], colour=True)
        md = _vec3("material.diffuse", material["diffuse"], colour=True)
        ms = _vec3("material.specular", material["specular"], colour=True)
        alpha = _scalar("material.shininess", material["shininess"])
    except KeyError as missing:
        raise ValueError(f"missing field {missing.args[0]!r}") from None
    if kc == 0 and kl == 0 and kq == 0:
        raise ValueError("light.kc, light.kl, light.kq: at least one must be > 0")

    if directional:
        dlen = np.linalg.norm(lpos)
        if dlen == 0:
            raise ValueError("light.position: a directional light needs a non-zero direction")
        L = np.broadcast_to(lpos / dlen, P.shape)
        att = np.ones(n)
    else:
        to_light = lpos - P
        d = np.linalg.norm(to_light, axis=1)
        L = _unit_rows(to_light)
        att = 1.0 / (kc + kl * d + kq * d * d)
    V = _unit_rows(eye - P)
    Nu = _unit_rows(N, NORMAL_EPS2)

    ndl = np.einsum("ij,ij->i", Nu, L)
    if model == "phong":
        R = 2.0 * ndl[:, None] * Nu - L
        x = np.einsum("ij,ij->i", R, V)
    else:
        Hs = L + V
        h2 = np.einsum("ij,ij->i", Hs, Hs)
        x = np.zeros(n)
        ok = h2 > HALF_EPS2
        x[ok] = np.einsum("ij,ij->i", Nu[ok], Hs[ok]) / np.sqrt(h2[ok])
    lit = (ndl > 0) & (x > 0)
    spec = np.zeros(n)
    spec[lit] = x[lit] ** alpha

    base = me * T + ga * ma * T + att[:, None] * (la * ma * T)
    diffuse = att[:, None] * (md * T * lc * np.maximum(ndl, 0.0)[:, None])
    specular = att[:, None] * (ms * lc * spec[:, None])
    return base, diffuse, specular


def shade(P, N, T, *, eye, light, material, global_ambient, model="blinn"):
    """Colour of each sample, (n, 3) float64, linear RGB, unclamped."""
    base, diffuse, specular = terms(P, N, T, eye=eye, light=light, material=material,
                                    global_ambient=global_ambient, model=model)
    return base + diffuse + specular
