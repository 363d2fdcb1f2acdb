"""Eclipse shadow blocks per body and frame for the lit shader (core.shadows.shadow_block).

Shadows come from true geometry at the frame's date, whatever the display scale: each body's block
holds the Sun and its possible occluders in the body's own frame (km), and the fragment maps its
object-space point to true km.  A cheap first pass on the compact heliocentric positions picks, for
each body, the spheres that can touch the Sun's disc as seen from it (the Moon for the Earth in an
eclipse season, the Earth for the Moon); only those get the full light-time computation.  Blocks
are cached by (build, frame).  The 2016 scenes have no date and no shadows.
"""
from __future__ import annotations

import numpy as np

from ..core import bodies, ephemeris, shadows
from ..scene.build import frame_to_jd

NO_SHADOW = np.zeros((6, 4), dtype=np.float32)
_cache = {}
_CACHE_FRAMES = 16
_MARGIN = 1.5                     # slack on the reach test: keeps bodies whose shadow might just touch


def candidates(jd):
    """{body: [occluder, ...]} of the spheres that may eclipse the Sun for some point of the body."""
    helio = {n: ephemeris.position(n, jd) for n in bodies.BODY_NAMES if n != "Sun"}
    sun_r = bodies.get("Sun").radius_equatorial_km
    out = {}
    for body, p in helio.items():
        d_sun = np.linalg.norm(p)
        body_r = shadows.sphere_radius(body)
        found = []
        for occ, q in helio.items():
            if occ == body:
                continue
            rel = q - p
            dist = np.linalg.norm(rel)
            if dist >= d_sun:
                continue
            r = shadows.sphere_radius(occ)
            reach = (sun_r / d_sun + (r + body_r) / max(dist - body_r, r)) * _MARGIN
            if float(shadows.separation(-p, rel)) < reach:
                found.append(occ)
        if found:
            out[body] = found
    return out


def blocks(scene, frame, axes_of):
    """{body: (6, 4) float32 GluShadows block}; `axes_of(body)` gives the body's (3, 3) world axes."""
    g = scene.gl_universe
    if g.preset != "solar_system":
        return {}
    key = (g.build_id, float(frame))
    hit = _cache.get(key)
    if hit is None:
        if len(_cache) >= _CACHE_FRAMES:
            _cache.clear()
        jd = frame_to_jd(scene, frame)
        hit = _cache[key] = {body: shadows.shadow_block(body, jd, occluders=occ, axes=axes_of(body))
                             for body, occ in candidates(jd).items()}
    return hit


def clear():
    _cache.clear()
