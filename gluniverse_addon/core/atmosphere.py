"""A thin single-scattering atmosphere: constants with sources, the optical-depth table, packing.

In-scattered light along a view ray, per unit solar irradiance, as I/F (the lighting model's unit:
a white Lambert surface facing the Sun gives 1):

    I/F = pi * integral over the ray of [bR rhoR(h) PR(c) + bMs rhoM(h) PM(c)] exp(-tau_v - tau_s) ds

rho(h) = exp(-h/H); tau_v from the eye to the point; tau_s from the point toward the Sun
(infinite where the planet blocks the Sun: the night side gets nothing); c = cos(angle between
the view direction and the Sun direction).  PR = 3/(16 pi) (1 + c^2); PM the Cornette-Shanks
phase function with asymmetry g.  The medium ends at the top of the shell.  The shader
(shaders/atmosphere.glsl) marches `samples` midpoints (each step's source times exp(-tau) integrated
across the step: exp(-tau_before) (1 - exp(-dtau))/dtau, as in Hillaire 2015, "Towards Unified and
Physically-Based Volumetric Lighting in Frostbite") and takes tau_s from a 256 x 128 table of
column densities built once here (transmittance_lut, Bruneton 2017's parameterisation), read with
bilinear interpolation (texel i at i/(n - 1)).
glsl_reference/atmosphere.py integrates the same equation finely and measures the difference.
"""
from __future__ import annotations

import math
import struct

import numpy as np

from . import floats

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


_valid = {}


def _checked(params):
    """check(params), remembered for the same values (the draw routine packs the same medium every frame);
    the dict it returns is shared: read it, do not change it."""
    try:
        key = tuple(sorted((k, tuple(v) if isinstance(v, (list, tuple, np.ndarray)) else v)
                           for k, v in params.items()))
        hash(key)
    except (AttributeError, TypeError):
        return check(params)
    hit = _valid.get(key)
    if hit is None:
        if len(_valid) > 16:
            _valid.clear()
        hit = _valid[key] = check(params)
    return hit


LUT_SIZE = (256, 128)         # (v, x_r) texels: twice the rows of the 256 x 64 transmittance LUT of Hillaire 2020 ports
_GL_X, _GL_W = np.polynomial.legendre.leggauss(12)


def lut_coordinates(r, mu, radius, top):
    """Table coordinates (v, x_r) in [0, 1] of a ray from radius r toward cos(zenith) mu that reaches
    the top of the shell without meeting the ground: Bruneton's (2017) x_mu (distance to the top,
    0 at the zenith, 1 grazing the ground) and x_r, with v = 1 - sqrt(1 - x_mu), because the column
    grows like sqrt(1 - x_mu) toward the grazing ray and is smooth in v."""
    H = np.sqrt(top * top - radius * radius)
    rho = np.sqrt(np.maximum(0.0, (r - radius) * (r + radius)))
    d = np.maximum(0.0, -r * mu + np.sqrt(np.maximum(0.0, r * r * (mu * mu - 1.0) + top * top)))
    d_min, d_max = top - r, rho + H
    x_mu = np.clip((d - d_min) / np.maximum(d_max - d_min, 1e-30), 0.0, 1.0)
    return 1.0 - np.sqrt(1.0 - x_mu), rho / H


def _ray_from_coordinates(v, x_r, radius, top):
    """The inverse of lut_coordinates: (r, mu, d = distance to the top)."""
    x_mu = 1.0 - (1.0 - v) ** 2
    H = np.sqrt(top * top - radius * radius)
    rho = H * x_r
    r = np.sqrt(rho * rho + radius * radius)
    d_min, d_max = top - r, rho + H
    d = d_min + x_mu * (d_max - d_min)
    mu = np.where(d > 0, (H * H - rho * rho - d * d) / np.maximum(2.0 * r * d, 1e-30), 1.0)
    return r, np.clip(mu, -1.0, 1.0), d


def columns(r, mu, d, radius, heights):
    """Column densities (n, len(heights)) in km x ground density along the ray from radius r toward
    cos(zenith) mu over length d: Gauss-Legendre on panels graded geometrically away from the ray's
    densest point (its start, or its lowest point for a ray going down)."""
    r, mu, d = (np.atleast_1d(np.asarray(a, dtype=np.float64)) for a in (r, mu, d))
    s_low = np.clip(-r * mu, 0.0, d)                         # where the ray is lowest
    grade = np.concatenate([[0.0], np.geomspace(1e-6, 1.0, 24)])
    out = np.zeros((r.size, len(heights)))
    for a, b in ((s_low, np.zeros_like(s_low)), (s_low, d)):
        span = b - a                                         # signed; panels from the low point outward
        for lo, hi in zip(grade[:-1], grade[1:]):
            u = lo + (hi - lo) * (_GL_X + 1) / 2
            s = a[:, None] + span[:, None] * u[None, :]
            w = np.abs(span)[:, None] * ((hi - lo) / 2 * _GL_W)[None, :]
            alt = np.sqrt(np.maximum(0.0, r[:, None] ** 2 + s * s + 2 * r[:, None] * mu[:, None] * s)) - radius
            for k, H in enumerate(heights):
                out[:, k] += np.sum(w * np.exp(-alt / H), axis=1)
    return out


def transmittance_lut(params, size=LUT_SIZE):
    """The optical-depth table (size[1], size[0], 4) float64, built once: per texel (v, x_r) = (i, j)/(n - 1)
    (Bruneton's unit-range mapping, so the zenith, the ground and the top are texels), the column densities to the top of the shell for the Rayleigh (channel 0) and Mie (channel 1)
    scale heights; the shader multiplies by the extinction coefficients."""
    p = check(params)
    nm, nr = size
    if not (8 <= nm <= 1024 and 4 <= nr <= 1024):
        raise ValueError(f"size: need 8..1024 x 4..1024 texels, got {size!r}")
    xm, xr = np.meshgrid(np.arange(nm) / (nm - 1), np.arange(nr) / (nr - 1))   # texel i at i/(n-1): ends exact
    r, mu, d = _ray_from_coordinates(xm.ravel(), xr.ravel(), p["radius"], p["top"])
    table = np.zeros((nr * nm, 4))
    table[:, :2] = columns(r, mu, d, p["radius"], (p["rayleigh_height"], p["mie_height"]))
    return table.reshape(nr, nm, 4)


_BLOCK = struct.Struct("=20f")   # GluAtmosphere: vec4 radii, rayleigh, mie, scale, eye (std140: 16 bytes each)


def medium(params, samples=DEFAULT_SAMPLES, scale=1.0, lut_size=LUT_SIZE):
    """GluAtmosphere's rows that do not move with the eye (radii, rayleigh, mie, scale), checked, as 16 floats
    for block(): the draw makes them once per medium, sample count and scale."""
    p = _checked(params)
    if not (isinstance(samples, (int, np.integer)) and 1 <= samples <= MAX_SAMPLES):
        raise ValueError(f"samples: must be an integer in [1, {MAX_SAMPLES}], got {samples!r}")
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"scale: must be a finite number > 0, got {scale!r}")
    r0, r1, r2 = (float(v) for v in p["rayleigh"])
    return (float(p["radius"]), float(p["top"]), float(p["rayleigh_height"]), float(p["mie_height"]),
            r0, r1, r2, float(samples), float(p["mie_scattering"]), float(p["mie_extinction"]), float(p["mie_g"]), 0.0,
            1.0 / scale, float(lut_size[0]), float(lut_size[1]), 0.0)


def block(medium_rows, eye_km):
    """The GluAtmosphere uniform block as float32 bytes: medium()'s rows, then the eye relative to the planet's
    centre in km, in the shading space's axes (subtracted in float64 by the caller)."""
    e = floats.xyz(eye_km)
    if len(e) != 3 or not (math.isfinite(e[0]) and math.isfinite(e[1]) and math.isfinite(e[2])):
        raise ValueError(f"eye_km: expected 3 finite numbers, got {eye_km!r}")
    return _BLOCK.pack(*medium_rows, e[0], e[1], e[2], 0.0)


def pack(params, samples=DEFAULT_SAMPLES, scale=1.0, lut_size=LUT_SIZE, eye_km=(0.0, 0.0, 0.0)):
    """The GluAtmosphere uniform block (shaders/atmosphere.glsl), block(medium(...), eye_km).

    scale: shading-space units per km (origins passed to the shader are in km after dividing by it);
    lut_size: (x_mu, x_r) texels of the table from transmittance_lut()."""
    return block(medium(params, samples, scale, lut_size), eye_km)


def shell_constants(params):
    """What the EEVEE/Cycles shell material (scene/atmosphere_shell.py) needs, all dimensionless: the vertical
    optical depths tau_R (rgb), tau_Ms and tau_Me (Mie scattering, extinction) = coefficient x scale height,
    the asymmetry g, (top / radius)^2 and radius / H_R."""
    p = check(params)
    return {"tau_rayleigh": tuple(b * p["rayleigh_height"] for b in p["rayleigh"]),
            "tau_mie_scattering": p["mie_scattering"] * p["mie_height"],
            "tau_mie_extinction": p["mie_extinction"] * p["mie_height"],
            "mie_g": p["mie_g"], "top_squared": (p["top"] / p["radius"]) ** 2,
            "radius_over_height": p["radius"] / p["rayleigh_height"]}


def plane_parallel(params, mu_top, mu_sun, cos_theta):
    """The shell material's I/F (n, 3), the same arithmetic in float64: single scattering in a plane-parallel
    layer of the vertical optical depths of shell_constants, the scattering mixed in proportion to them,

        I/F = pi (tau_R PR(c) + tau_Ms PM(c)) / tau  mu0 / (mu + mu0)  (1 - exp(-tau (1/mu + 1/mu0))),

    mu0 = max(mu_sun, 0) (the Sun's zenith cosine under the shell's point, no twilight), mu the view ray's zenith
    cosine where it meets the ground, mu = sqrt(1 - (top/R)^2 (1 - mu_top^2)) from the cosine mu_top at the top
    of the shell; a ray that passes the ground takes mu = 0 and fades as exp(-h/H_R) with its tangent height h.
    c = cos(angle between the view ray's direction and the Sun)."""
    k = shell_constants(params)
    mu_top, mu_sun, c = (np.atleast_1d(np.asarray(a, dtype=np.float64)) for a in (mu_top, mu_sun, cos_theta))
    x = k["top_squared"] * (1.0 - mu_top * mu_top)
    mu = np.maximum(np.sqrt(np.maximum(1.0 - x, 0.0)), 1e-4)[:, None]
    limb = np.exp(-np.maximum(np.sqrt(x) - 1.0, 0.0) * k["radius_over_height"])[:, None]
    mu0 = np.maximum(mu_sun, 0.0)[:, None]
    g = k["mie_g"]
    pr = 3.0 / (16.0 * np.pi) * (1.0 + c * c)
    pm = 3.0 / (8.0 * np.pi) * (1 - g * g) * (1 + c * c) / ((2 + g * g) * (1 + g * g - 2 * g * c) ** 1.5)
    tau_r = np.asarray(k["tau_rayleigh"])[None, :]
    tau = tau_r + k["tau_mie_extinction"]
    source = np.pi * (tau_r * pr[:, None] + k["tau_mie_scattering"] * pm[:, None]) / tau
    slant = -np.expm1(-tau * (1.0 / mu + 1.0 / np.maximum(mu0, 1e-4)))
    return source * mu0 / (mu + mu0) * slant * limb
