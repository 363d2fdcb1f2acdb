"""Lighting parameters: validation and packing into the shader's uniform blocks.

The layout matches shaders/lighting_types.glsl (std140, every member a vec4).
Validation errors name the field and the allowed range.
"""
from __future__ import annotations

import math
import struct

import numpy as np

MODELS = ("blinn", "phong")
LIGHT_FLOATS = 24      # 6 x vec4
MATERIAL_FLOATS = 16   # 4 x vec4


def _number(field, value, *, minimum=0.0):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected a number, got {value!r}") from None
    if not np.isfinite(x) or x < minimum:
        raise ValueError(f"{field}: must be a finite number >= {minimum}, got {value!r}")
    return x


def _triple(field, value, *, colour):
    a = np.asarray(value, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"{field}: expected 3 numbers, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{field}: every component must be finite")
    if colour and np.any(a < 0):
        raise ValueError(f"{field}: colour components must be in [0, inf), got {a.tolist()}")
    return a


def _field(mapping, owner, key):
    try:
        return mapping[key]
    except (KeyError, TypeError):
        raise ValueError(f"{owner}.{key}: missing") from None


def check_samples(P, N, T):
    """Per-sample inputs as float64 (n, 3) arrays: finite, matching rows, texture colours >= 0."""
    out = []
    n = None
    for name, value in (("P", P), ("N", N), ("T", T)):
        a = np.asarray(value, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"{name}: expected an array of shape (n, 3), got {a.shape}")
        if n is not None and a.shape[0] != n:
            raise ValueError(f"{name}: has {a.shape[0]} rows but P has {n}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name}: every value must be finite")
        n = a.shape[0]
        out.append(a)
    if np.any(out[2] < 0):
        raise ValueError("T: texture colours must be in [0, inf)")
    return out


def check_light(light):
    """Validated copy of a light dict (position, ambient, color, kc, kl, kq, directional)."""
    out = {
        "position": _triple("light.position", _field(light, "light", "position"), colour=False),
        "ambient": _triple("light.ambient", _field(light, "light", "ambient"), colour=True),
        "color": _triple("light.color", _field(light, "light", "color"), colour=True),
        "kc": _number("light.kc", _field(light, "light", "kc")),
        "kl": _number("light.kl", _field(light, "light", "kl")),
        "kq": _number("light.kq", _field(light, "light", "kq")),
        "directional": bool(_field(light, "light", "directional")),
    }
    if out["kc"] == 0 and out["kl"] == 0 and out["kq"] == 0:
        raise ValueError("light.kc, light.kl, light.kq: each must be >= 0 and not all 0")
    if out["directional"]:
        length = np.linalg.norm(out["position"])
        if length == 0:
            raise ValueError("light.position: a directional light needs a non-zero direction")
        out["position"] = out["position"] / length
    return out


def check_material(material):
    """Validated copy of a material dict (emissive, ambient, diffuse, specular, shininess)."""
    out = {k: _triple(f"material.{k}", _field(material, "material", k), colour=True)
           for k in ("emissive", "ambient", "diffuse", "specular")}
    out["shininess"] = _number("material.shininess", _field(material, "material", "shininess"))
    return out


def check_model(model):
    if model not in MODELS:
        raise ValueError(f"model: must be one of {MODELS}, got {model!r}")
    return model


_LIGHT = struct.Struct("=24f")   # GluLight: vec4 position, ambient, color, attenuation, global_ambient, model


def light_rows(light, global_ambient, model):
    """GluLight's rows after the position (ambient, color, attenuation, global_ambient, model), checked, as 20
    floats for light_block(): the draw makes them once per set of light settings."""
    light = check_light(light)
    ga = _triple("global_ambient", global_ambient, colour=True)
    a, c = light["ambient"], light["color"]
    return (float(a[0]), float(a[1]), float(a[2]), 0.0, float(c[0]), float(c[1]), float(c[2]), 0.0,
            float(light["kc"]), float(light["kl"]), float(light["kq"]), 0.0, float(ga[0]), float(ga[1]), float(ga[2]),
            0.0, 1.0 if check_model(model) == "phong" else 0.0, 0.0, 0.0, 0.0)


def light_block(position, directional, rows):
    """The GluLight uniform block as float32 bytes: position (a point light's made eye-relative by the caller,
    in float64) with w = 1 for a directional light, then light_rows()."""
    if len(position) != 3 or not (math.isfinite(position[0]) and math.isfinite(position[1])
                                  and math.isfinite(position[2])):
        raise ValueError("light.position: every component must be finite")
    return _LIGHT.pack(position[0], position[1], position[2], 1.0 if directional else 0.0, *rows)


def pack_light(light, global_ambient, model, eye):
    """The light block as float32 bytes, with a point light's position made eye-relative in float64."""
    light = check_light(light)
    rows = light_rows(light, global_ambient, model)
    eye = _triple("eye", eye, colour=False)
    position = light["position"] if light["directional"] else light["position"] - eye
    return light_block(tuple(float(v) for v in position), light["directional"], rows)


_MATERIAL = struct.Struct("=16f")   # GluMaterial: vec4 emissive, ambient, diffuse, specular (w: shininess)


def material_block(emissive, ambient, diffuse, specular, shininess):
    """The GluMaterial uniform block as float32 bytes, of values already in range (check_material's, or the
    draw's PropertyGroup values, which their own limits keep in range)."""
    e, a, d, s = emissive, ambient, diffuse, specular
    return _MATERIAL.pack(e[0], e[1], e[2], 0.0, a[0], a[1], a[2], 0.0, d[0], d[1], d[2], 0.0, s[0], s[1], s[2],
                          shininess)


def pack_material(material):
    """The GluMaterial block of a material dict, checked."""
    m = check_material(material)
    return material_block(*(tuple(float(v) for v in m[k]) for k in ("emissive", "ambient", "diffuse", "specular")),
                          m["shininess"])
