"""Eclipse shadow blocks per body and frame for the lit shader (core.shadows.shadow_block).

Shadows come from true geometry at the frame's date, whatever the display scale: each body's block
holds the Sun and its possible occluders in the body's own frame (km), and the fragment maps its
object-space point to true km.  A cheap first pass on the compact heliocentric positions picks, for
each body, the spheres that can touch the Sun's disc as seen from it (the Moon for the Earth in an
eclipse season, the Earth for the Moon); only those get the full light-time computation.  Blocks
are cached by (build, frame); the pre-pass and the light-time positions are computed for a whole
window of frames at once (draw.frame_state).  The 2016 scenes have no date and no shadows.
"""
from __future__ import annotations

import numpy as np

from ..core import bodies, ephemeris, shadows
from . import frame_state
from .cache import CACHE

NO_SHADOW = np.zeros((6, 4), dtype=np.float32)
NO_SHADOW.setflags(write=False)
_CACHE_FRAMES = 16
_MARGIN = 1.5                     # slack on the reach test: keeps bodies whose shadow might just touch


def candidates(jd, helio=None):
    """{body: [occluder, ...]} of the spheres that may eclipse the Sun for some point of the body.

    helio: {body: (3,) km} heliocentric positions at jd (every body but the Sun), default the compact
    ephemeris'."""
    names = [n for n in bodies.BODY_NAMES if n != "Sun"]
    if helio is None:
        helio = {n: ephemeris.position(n, jd) for n in names}
    return candidates_many({n: np.asarray(helio[n], dtype=np.float64).reshape(1, 3) for n in names})[0]


def candidates_many(helio):
    """candidates() on w dates at once, every pair of bodies on every date in one NumPy pass:
    helio {body: (w, 3) km} (every body but the Sun) -> [{body: [occluder, ...]}] * w."""
    names = [n for n in bodies.BODY_NAMES if n != "Sun"]
    p = np.stack([np.asarray(helio[n], dtype=np.float64) for n in names], axis=1)     # (w, n, 3)
    radii = np.array([_radius(n) for n in names])
    sun_r = bodies.get("Sun").radius_equatorial_km
    d_sun = np.sqrt(np.einsum("wij,wij->wi", p, p))[:, :, None]           # (w, n, 1): body -> Sun
    rel = p[:, None, :, :] - p[:, :, None, :]                              # [w, body, occ]: body -> occluder
    dist = np.sqrt(np.einsum("wijk,wijk->wij", rel, rel))
    body_r, r = radii[:, None], radii[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        reach = (sun_r / d_sun + (r + body_r) / np.maximum(dist - body_r, r)) * _MARGIN
    sep = shadows.separation(-p[:, :, None, :], rel)
    hit = (dist < d_sun) & (sep < reach)
    hit[:, np.arange(len(names)), np.arange(len(names))] = False
    out = [{} for _ in range(len(p))]
    for w, i, j in zip(*np.nonzero(hit)):                                 # in body, then occluder order
        out[w].setdefault(names[i], []).append(names[j])
    return out


def _radius(name):
    r = CACHE.sphere_radii.get(name)
    if r is None:
        r = CACHE.sphere_radii[name] = shadows.sphere_radius(name)
    return r


def blocks(scene, frame, axes_of, shown):
    """{body: (6, 4) float32 GluShadows block} of the bodies in `shown` (names of the bodies drawn);
    `axes_of(body)` gives the body's (3, 3) world axes.  A hidden body casts no shadow and gets no
    block, as a hidden object in Cycles and EEVEE (the Sun's light stays: it is the scene's light)."""
    g = scene.gl_universe
    if g.preset != "solar_system":
        return {}
    shown = frozenset(shown)
    key = (g.build_id, float(frame), shown)
    hit = CACHE.shadow_blocks.get(key)
    if hit is None:
        if len(CACHE.shadow_blocks) >= _CACHE_FRAMES:
            CACHE.shadow_blocks.clear()
        snap = frame_state.heliocentric(scene, frame)
        found = snap.window.get("candidates")
        if found is None:                     # the pre-pass of the frame's whole window at once
            found = snap.window["candidates"] = candidates_many(snap.window["helio"])
            _prefetch(snap.window["jds"], found)
        visible = {body: [o for o in occ if o in shown] for body, occ in found[snap.index].items() if body in shown}
        hit = CACHE.shadow_blocks[key] = {body: shadows.shadow_block(body, snap.jd, occluders=occ, axes=axes_of(body))
                                          for body, occ in visible.items() if occ}
    return hit


def _prefetch(jds, found):
    """The light-time positions of every frame of the window that has candidates, in one ephemeris call
    per body (core.shadows.prefetch): the frames' shadow_block() calls then find them."""
    frames = [i for i, occ in enumerate(found) if occ]
    if not frames:
        return
    names = {"Sun"}
    for i in frames:
        for body, occ in found[i].items():
            names.add(body)
            names.update(occ)
    try:
        shadows.prefetch(sorted(names), [float(jds[i]) for i in frames])
    except ValueError:                        # a date the model cannot give: each frame on its own
        pass
