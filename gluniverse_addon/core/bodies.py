"""Loads and validates bodies.toml: radii, IAU rotation elements, orbits, textures, materials."""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from .constants import MATERIAL_COLOURS

DATA_FILE = Path(__file__).with_name("bodies.toml")
BODY_NAMES = ("Sun", "Mercury", "Venus", "Earth", "Moon", "Mars", "Jupiter", "Saturn",
              "Uranus", "Neptune", "Pluto")
PLANETS = ("Mercury", "Venus", "Earth", "Mars", "Jupiter", "Saturn", "Uranus", "Neptune", "Pluto")
EARTH_MOON_MASS_RATIO = 81.30056  # DE421 EMRAT (Folkner et al. 2008)


@dataclass(frozen=True)
class Rotation:
    ra0: float
    ra_rate: float
    dec0: float
    dec_rate: float
    w0: float
    w_rate: float
    w_quad: float = 0.0
    periodic: dict | None = None   # arg_unit, arg_deg, arg_rate, ra_sin, dec_cos, w_sin


@dataclass(frozen=True)
class Body:
    name: str
    radius_equatorial_km: float
    radius_polar_km: float
    texture: str
    flat_color: tuple
    rotation: Rotation
    orbit: dict | None
    material: dict

    @property
    def flattening(self) -> float:
        return 1.0 - self.radius_polar_km / self.radius_equatorial_km


class BodyDataError(ValueError):
    """A value in the body data is missing or out of range; the message names body and field."""


def _num(body, field, value, lo=-math.inf, hi=math.inf):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BodyDataError(f"{body}.{field}: expected a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x) or not lo <= x <= hi:
        raise BodyDataError(f"{body}.{field}: must be finite and in [{lo}, {hi}], got {value!r}")
    return x


def _vector(body, field, value, length, lo=-math.inf, hi=math.inf):
    if not isinstance(value, list) or len(value) != length:
        raise BodyDataError(f"{body}.{field}: expected a list of {length} numbers, got {value!r}")
    return tuple(_num(body, f"{field}[{i}]", v, lo, hi) for i, v in enumerate(value))


def _rotation(name, r):
    if not isinstance(r, dict):
        raise BodyDataError(f"{name}.rotation: missing")
    get = lambda k, lo=-math.inf, hi=math.inf: _num(name, f"rotation.{k}", r.get(k, 0.0), lo, hi)  # noqa: E731
    periodic = r.get("periodic")
    if periodic is not None:
        unit = periodic.get("arg_unit")
        if unit not in ("day", "century"):
            raise BodyDataError(f"{name}.rotation.periodic.arg_unit: must be 'day' or 'century', got {unit!r}")
        n = len(periodic.get("arg_deg", []))
        periodic = {"arg_unit": unit, **{k: _vector(name, f"rotation.periodic.{k}", periodic.get(k), n)
                                        for k in ("arg_deg", "arg_rate", "ra_sin", "dec_cos", "w_sin")}}
    for required in ("ra0", "dec0", "w0", "w_rate"):
        if required not in r:
            raise BodyDataError(f"{name}.rotation.{required}: missing")
    return Rotation(ra0=get("ra0", 0, 360), ra_rate=get("ra_rate"), dec0=get("dec0", -90, 90),
                    dec_rate=get("dec_rate"), w0=get("w0", -360, 360), w_rate=get("w_rate"),
                    w_quad=get("w_quad"), periodic=periodic)


def _orbit(name, o):
    if o is None:
        return None
    if o.get("model") == "meeus47":
        return {"model": "meeus47"}
    frame = o.get("frame", "heliocentric")
    if frame not in ("heliocentric", "barycentric"):
        raise BodyDataError(f"{name}.orbit.frame: must be 'heliocentric' or 'barycentric', got {frame!r}")
    out = {"model": "kepler", "barycentre": bool(o.get("barycentre", False)), "frame": frame}
    for key in ("t1", "t1_rates", "t2", "t2_rates"):
        out[key] = _vector(name, f"orbit.{key}", o.get(key), 6)
    for key in ("t1", "t2"):
        a, e = out[key][0], out[key][1]
        if not 0 < a < 1000:
            raise BodyDataError(f"{name}.orbit.{key}[0] (a): must be in (0, 1000) AU, got {a}")
        if not 0 <= e < 1:
            raise BodyDataError(f"{name}.orbit.{key}[1] (e): must be in [0, 1), got {e}")
    out["t2_extra"] = _vector(name, "orbit.t2_extra", o.get("t2_extra", [0.0] * 4), 4)
    return out


def _body(name, raw):
    if not isinstance(raw, dict):
        raise BodyDataError(f"{name}: missing from {DATA_FILE.name}")
    req = _num(name, "radius_equatorial_km", raw.get("radius_equatorial_km"), 1.0, 1e7)
    rpol = _num(name, "radius_polar_km", raw.get("radius_polar_km"), 0.5 * req, req)
    texture = raw.get("texture")
    if not isinstance(texture, str) or not texture:
        raise BodyDataError(f"{name}.texture: expected a file name, got {texture!r}")
    mat = raw.get("material")
    if not isinstance(mat, dict):
        raise BodyDataError(f"{name}.material: missing")
    material = {k: _vector(name, f"material.{k}", mat.get(k), 3, 0.0, 100.0) for k in MATERIAL_COLOURS}
    material["shininess"] = _num(name, "material.shininess", mat.get("shininess"), 0.0, 4096.0)
    return Body(name=name, radius_equatorial_km=req, radius_polar_km=rpol, texture=texture,
                flat_color=_vector(name, "flat_color", raw.get("flat_color"), 3, 0.0, 1.0),
                rotation=_rotation(name, raw.get("rotation")), orbit=_orbit(name, raw.get("orbit")),
                material=material)


def parse(data: dict) -> dict[str, Body]:
    """Validate a parsed bodies table; BodyDataError names the body and field at fault."""
    unknown = sorted(set(data) - set(BODY_NAMES))
    if unknown:
        raise BodyDataError(f"{unknown[0]}: unknown body (known: {', '.join(BODY_NAMES)})")
    return {name: _body(name, data.get(name)) for name in BODY_NAMES}


@cache
def _table() -> dict:
    with DATA_FILE.open("rb") as f:
        return tomllib.load(f)


@cache
def load() -> dict[str, Body]:
    return parse(_table())


def photometry_table(name: str) -> dict | None:
    """The body's [photometry] table as written (core.photometry parses it), None where it has none."""
    raw = _table().get(canonical(name))
    return raw.get("photometry") if isinstance(raw, dict) else None


def get(name: str) -> Body:
    bodies = load()
    if name not in bodies:
        raise ValueError(f"body: unknown body {name!r} (known: {', '.join(BODY_NAMES)})")
    return bodies[name]


def canonical(name: str, field: str = "body", names=BODY_NAMES) -> str:
    """The canonical spelling of a body name given in any case ('mars' -> 'Mars')."""
    if isinstance(name, str):
        for known in names:
            if known.lower() == name.strip().lower():
                return known
    raise ValueError(f"{field}: unknown body {name!r} (known: {', '.join(names)})")
