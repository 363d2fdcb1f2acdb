"""Where the bodies and the camera are at a frame, float64.

Blender keeps transforms and keys in float32 (512 km steps at 30 AU in true scale), so true-scale
solar_system scenes take body positions from the core model instead.  The ephemeris is evaluated once
for a window of frames (heliocentric(): one vectorised pass per body over WINDOW_FRAMES frames, whose
cost hardly differs from one frame's), cached by (build, frame), so redrawing a frame costs no
ephemeris work and playing frames one after another costs one pass per window.  Windows are aligned on
multiples of WINDOW_FRAMES, so a frame's positions never depend on which frames were drawn before it.
The eclipse pre-pass (draw.shadow_state) and the rings' Sun distance (draw.terms) read the same snapshot.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..core import bodies, ephemeris, positions
from ..scene.build import frame_to_jd
from ..scene.ownership import is_owned
from .cache import CACHE
from .matrices import ops as M

WINDOW_FRAMES = 64
_CACHE_FRAMES = 4 * WINDOW_FRAMES


class Snapshot(NamedTuple):
    """The compact ("auto") ephemeris at one frame: heliocentric (3,) km of every body but the Sun
    (the Moon included), J2000 ecliptic, and the Moon's geocentric (3,) km.  window: what the frame's
    window shares ("jds" (w,), "helio" {body: (w, 3)}, and whatever a consumer computes for the whole
    window at once, e.g. draw.shadow_state's candidates); index: the frame's row in it."""
    jd: float
    helio: dict
    moon_geo: np.ndarray
    window: dict
    index: int


def heliocentric(scene, frame):
    """The Snapshot of a solar_system scene at `frame` (ephemeris.position(..., model="auto") at
    frame_to_jd(scene, frame)), computed with the other frames of its window."""
    g = scene.gl_universe
    frame = float(frame)
    key = (g.build_id, frame)
    hit = CACHE.snapshots.get(key)
    if hit is not None:
        return hit
    base = math.floor(frame)
    frac = frame - base                       # exact, so base + frac is frame again
    first = base - base % WINDOW_FRAMES
    frames = [float(first + i) + frac for i in range(WINDOW_FRAMES)]
    jds = np.array([frame_to_jd(scene, f) for f in frames], dtype=np.float64)
    lo, hi = ephemeris.TABLE2_RANGE
    inside = (jds >= lo) & (jds <= hi)
    if not inside.all():                      # near the model's ends: the window's dates it covers
        frames = [f for f, ok in zip(frames, inside) if ok or f == frame]
        jds = np.array([frame_to_jd(scene, f) for f in frames], dtype=np.float64)
    names = [n for n in bodies.BODY_NAMES if n != "Sun"]
    helio = {n: ephemeris.position(n, jds) for n in names}
    moon_geo = ephemeris.position("Moon", jds, center="earth")
    if len(CACHE.snapshots) + len(frames) > _CACHE_FRAMES:
        CACHE.snapshots.clear()
    window = {"jds": jds, "helio": helio}
    for i, f in enumerate(frames):
        CACHE.snapshots[(g.build_id, f)] = Snapshot(float(jds[i]), {n: helio[n][i] for n in names}, moon_geo[i],
                                               window, i)
    return CACHE.snapshots[key]


def exact_positions(scene, frame):
    """{body: (3,) float64 world position} for true-scale solar_system scenes, else None."""
    g = scene.gl_universe
    if g.preset != "solar_system" or g.scale != "true":
        return None
    key = (g.build_id, float(frame))
    hit = CACHE.exact_positions.get(key)
    if hit is None:
        if len(CACHE.exact_positions) >= _CACHE_FRAMES:
            CACHE.exact_positions.clear()
        snap = heliocentric(scene, frame)
        hit = CACHE.exact_positions[key] = positions.world_positions_from(snap.helio, snap.moon_geo, g.scale, g.focus)
    return hit


def world_matrices(scene, depsgraph, objs, frame):
    """{name: float64 world matrix (draw.matrices backend)} of `objs` at `frame`, with exact
    translations where known."""
    worlds = {name: M.from_blender(ob.evaluated_get(depsgraph).matrix_world) for name, ob in objs.items()}
    exact = exact_positions(scene, frame)
    if exact:
        for name in worlds:
            if name in exact:
                worlds[name] = M.with_translation(worlds[name], exact[name])
    return worlds


def camera_world(scene, depsgraph, frame):
    """The scene camera's 4x4 float64 world matrix at `frame`; a camera riding a body's System
    empty (as glu.focus_body sets it up) is placed from the exact position in true scale."""
    cam = scene.camera
    world = np.array(cam.evaluated_get(depsgraph).matrix_world, dtype=np.float64)
    exact = exact_positions(scene, frame)
    parent = cam.parent
    if exact and parent is not None and parent.gl_universe.role == "SYSTEM" and parent.gl_universe.body in exact \
            and is_owned(scene, parent):
        world = np.array(cam.matrix_parent_inverse @ cam.matrix_basis, dtype=np.float64)
        world[:3, 3] += exact[parent.gl_universe.body]
    return world
