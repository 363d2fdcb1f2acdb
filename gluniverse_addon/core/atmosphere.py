"""A thin single-scattering atmosphere: constants with sources, the Chapman approximation, packing.

In-scattered light along a view ray, per unit solar irradiance, as I/F (the lighting model's unit:
a white Lambert surface facing the Sun gives 1):

    I/F = pi * integral over the ray of [bR rhoR(h) PR(c) + bMs rhoM(h) PM(c)] exp(-tau_v - tau_s) ds

rho(h) = exp(-h/H); tau_v from the eye to the point; tau_s from the point toward the Sun
(infinite where the planet blocks the Sun: the night side gets nothing); c = cos(angle between
the view direction and the Sun direction).  PR = 3/(16 pi) (1 + c^2); PM the Cornette-Shanks
phase function with asymmetry g.  The shader (shaders/atmosphere.glsl) marches `samples` midpoints
and takes tau_s from Schueler's Chapman approximation (GPU Pro 3, 2012):
    Ch(X, mu) ~ C / ((C - 1) mu + 1), C = sqrt(pi X / 2), X = r/H, for mu >= 0;
    Ch(X, mu < 0) = 2 Ch(X sin z, 0) exp(X (1 - sin z)) - Ch(X, -mu).
glsl_reference/atmosphere.py integrates the same equation finely and measures the difference.
"""
from __future__ import annotations

import numpy as np

# Earth (km, 1/km).  Rayleigh scattering at 680 / 550 / 440 nm, H_R = 8 km; Mie scattering 3.996e-3,
# extinction 4.44e-3 (single-scattering albedo 0.9), H_M = 1.2 km, g = 0.8: Bruneton 2017,
# ebruneton/precomputed_atmospheric_scattering atmosphere/demo/demo.cc, the same medium as Hillaire
# 2020 (sebh/UnrealEngineSkyAtmosphere).  Top of the shell 70 km above the surface (OpenSpace
# planets/earth/atmosphere.asset), where the Rayleigh density is exp(-70/8) = 1.6e-4 of the ground's.
EARTH = {
    "radius": 6371.0,                    # IAU mean radius (the body's own mesh radius is used in scenes)
    "top": 6371.0 + 70.0,
    "rayleigh": (5.802e-3, 13.558e-3, 33.1e-3),
    "rayleigh_height": 8.0,
    "mie_scattering": 3.996e-3,
    "mie_extinction": 4.44e-3,
    "mie_height": 1.2,
    "mie_g": 0.8,
}
DEFAULT_SAMPLES = 16
MAX_SAMPLES = 64


def check(params):
    """A validated copy of an atmosphere dict; ValueError names the bad field."""
    out = {}
    for key in ("radius", "top", "rayleigh_height", "mie_scattering", "mie_extinction", "mie_height", "mie_g"):
        try:
            out[key] = float(params[key])
        except KeyError:
            raise ValueError(f"atmosphere.{key}: missing") from None
        except (TypeError, ValueError):
            raise ValueError(f"atmosphere.{key}: expected a number, got {params[key]!r}") from None
        if not np.isfinite(out[key]):
            raise ValueError(f"atmosphere.{key}: must be finite")
    rayleigh = np.asarray(params.get("rayleigh"), dtype=np.float64)
    if rayleigh.shape != (3,) or not np.all(np.isfinite(rayleigh)) or np.any(rayleigh < 0):
        raise ValueError(f"atmosphere.rayleigh: expected 3 finite numbers >= 0, got {params.get('rayleigh')!r}")
    out["rayleigh"] = tuple(rayleigh)
    if not (out["radius"] > 0 and out["top"] > out["radius"]):
        raise ValueError(f"atmosphere.top: must exceed radius > 0, got radius={out['radius']}, top={out['top']}")
    for key in ("rayleigh_height", "mie_height"):
        if not out[key] > 0:
            raise ValueError(f"atmosphere.{key}: must be > 0, got {out[key]}")
    if not (0 <= out["mie_scattering"] <= out["mie_extinction"]):
        raise ValueError("atmosphere.mie_scattering: must be in [0, mie_extinction]")
    if not (-1 < out["mie_g"] < 1):
        raise ValueError(f"atmosphere.mie_g: must be in (-1, 1), got {out['mie_g']}")
    return out


def chapman(X, mu):
    """Schueler's Chapman-function approximation Ch(X, mu), mu = cos(zenith angle), vectorised."""
    X, mu = np.broadcast_arrays(np.asarray(X, dtype=np.float64), np.asarray(mu, dtype=np.float64))

    def up(x, m):
        c = np.sqrt(0.5 * np.pi * x)
        return c / ((c - 1.0) * m + 1.0)

    sin_z = np.sqrt(np.maximum(0.0, 1.0 - mu * mu))
    with np.errstate(over="ignore", invalid="ignore"):
        down = 2.0 * up(X * sin_z, 0.0) * np.exp(X * (1.0 - sin_z)) - up(X, -mu)
    return np.where(mu >= 0, up(X, np.maximum(mu, 0.0)), down)


def pack(params, samples=DEFAULT_SAMPLES, scale=1.0):
    """The GluAtmosphere uniform block (shaders/atmosphere.glsl), float32 (4, 4).

    scale: shading-space units per km (origins passed to the shader are in km after dividing by it)."""
    p = check(params)
    if not (isinstance(samples, (int, np.integer)) and 1 <= samples <= MAX_SAMPLES):
        raise ValueError(f"samples: must be an integer in [1, {MAX_SAMPLES}], got {samples!r}")
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"scale: must be a finite number > 0, got {scale!r}")
    block = np.zeros((4, 4), dtype=np.float32)
    block[0] = (p["radius"], p["top"], p["rayleigh_height"], p["mie_height"])
    block[1, :3], block[1, 3] = p["rayleigh"], samples
    block[2] = (p["mie_scattering"], p["mie_extinction"], p["mie_g"], 0.0)
    block[3, 0] = 1.0 / scale
    return block
