"""The 2016 scenes (classic.toml): bodies, sizes, distances, rates and directions."""
from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

DATA_FILE = Path(__file__).with_name("classic.toml")
PRESETS = ("heliocentric", "geocentric")
_RATE = re.compile(r"^\s*(?P<sign>-)?\s*(?P<factor>\d+(?:\.\d+)?)?\s*(?P<name>r[1-5])\s*$")


@dataclass(frozen=True)
class ClassicBody:
    name: str
    radius: float
    orbit_radius: float       # 0: at its parent's origin
    orbit_rate: float         # deg/s about +Z (Blender), 0: no orbit
    spin_rate: float          # deg/s about +Z
    parent: str | None
    material: dict
    core_radius: float | None
    unlit_only: bool


def _rate(expr, rates, where):
    if expr is None:
        return 0.0
    m = _RATE.match(str(expr))
    if not m:
        raise ValueError(f"{where}: rate {expr!r} must look like '-1.3 r1'")
    value = float(m["factor"] or 1.0) * rates[m["name"]]
    return -value if m["sign"] else value


@cache
def load():
    with DATA_FILE.open("rb") as f:
        raw = tomllib.load(f)
    rates = raw["rates"]
    scenes = {}
    for preset in PRESETS:
        bodies = {}
        for name, b in raw[preset].items():
            where = f"classic.{preset}.{name}"
            radius = float(b["radius"])
            if not (math.isfinite(radius) and radius > 0):
                raise ValueError(f"{where}.radius: must be > 0")
            bodies[name] = ClassicBody(
                name=name, radius=radius, orbit_radius=float(b.get("orbit_radius", 0.0)),
                orbit_rate=_rate(b.get("orbit"), rates, where), spin_rate=_rate(b.get("spin"), rates, where),
                parent=b.get("parent"), material=dict(b["material"]),
                core_radius=b.get("core_radius"), unlit_only=bool(b.get("unlit_only", False)))
        scenes[preset] = bodies
    return {"rates": dict(rates), "scene": dict(raw["scene"]), **scenes}


def scene(preset):
    if preset not in PRESETS:
        raise ValueError(f"preset: classic scenes are {PRESETS}, got {preset!r}")
    return load()[preset]
