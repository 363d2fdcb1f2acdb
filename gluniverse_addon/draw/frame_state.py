"""Where the bodies and the camera are at a frame, float64.

Blender keeps transforms and keys in float32 (512 km steps at 30 AU in true scale), so true-scale
solar_system scenes take body positions from the core model instead: one vectorised ephemeris pass
per frame, cached by (build, frame), so redrawing a frame costs no ephemeris work.
"""
from __future__ import annotations

import numpy as np

from ..core import positions
from ..scene.build import frame_to_jd
from ..scene.ownership import is_owned
from .matrices import ops as M

_cache = {}
_CACHE_FRAMES = 64


def exact_positions(scene, frame):
    """{body: (3,) float64 world position} for true-scale solar_system scenes, else None."""
    g = scene.gl_universe
    if g.preset != "solar_system" or g.scale != "true":
        return None
    key = (g.build_id, float(frame))
    hit = _cache.get(key)
    if hit is None:
        if len(_cache) >= _CACHE_FRAMES:
            _cache.clear()
        hit = _cache[key] = positions.world_positions(frame_to_jd(scene, frame), g.scale, g.focus)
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
