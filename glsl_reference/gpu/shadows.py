"""Runs shaders/shadows.glsl on arbitrary samples and returns what the GPU computed (float32).

covered_by() and disc_covered() have the meaning of glsl_reference.shadows.hidden_by() and
covered(); sunlight() evaluates glu_sunlight() on points with one GluShadows block (the
(6, 4) array of core.shadows.shadow_block()).  One sample per pixel of an RGBA32F offscreen
buffer, inputs from RGBA32F textures (harness.run_per_sample), as lighting.py does for the lighting model.
"""
from __future__ import annotations

from functools import cache

import numpy as np

from gluniverse_addon.draw.shadow_shaders import declare_shadow_block

from .harness import evaluator, run_per_sample

BLOCK_SHAPE = (6, 4)


def _rows(name, value, n=None, width=4):
    a = np.asarray(value, dtype=np.float64)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[1] > width or (n is not None and a.shape[0] != n):
        raise ValueError(f"{name}: expected {n if n is not None else 'n'} rows of at most {width} numbers, "
                         f"got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: every value must be finite")
    return a


def _block(block):
    b = np.zeros(BLOCK_SHAPE, dtype=np.float32) if block is None else np.asarray(block, dtype=np.float32)
    if b.shape != BLOCK_SHAPE or not np.all(np.isfinite(b)):
        raise ValueError(f"block: expected a finite {BLOCK_SHAPE} array (core.shadows.shadow_block)")
    return b


@cache
def eval_shader():
    """Evaluates the shadow functions (push constant `mode`) on per-sample inputs from three RGBA32F textures."""
    def declare(info):
        declare_shadow_block(info, 0)
        info.push_constant("INT", "mode")
    return evaluator("shadow_eval_frag.glsl", ("a_tex", "b_tex", "c_tex"), declare)


def covered_by(to_sun, sun_radius, to_occ, occ_radius):
    """GPU glu_covered_by() per sample: vectors (n, 3) point -> centres, radii (n,)."""
    to_sun = _rows("to_sun", to_sun, width=3)
    n = to_sun.shape[0]
    to_occ = _rows("to_occ", to_occ, n, width=3)
    a = np.zeros((n, 4)); a[:, :3] = to_sun
    b = np.zeros((n, 4)); b[:, 3] = np.broadcast_to(np.asarray(sun_radius, dtype=np.float64), (n,))
    c = np.zeros((n, 4)); c[:, :3] = to_occ
    c[:, 3] = np.broadcast_to(np.asarray(occ_radius, dtype=np.float64), (n,))
    return _evaluate(0, a, b, c, None)


def disc_covered(R, r, d):
    """GPU glu_disc_covered() per sample (radians, arrays that broadcast to (n,))."""
    R, r, d = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=np.float64)) for v in (R, r, d)))
    a = np.zeros((R.size, 4)); a[:, 0], a[:, 1], a[:, 2] = R.ravel(), r.ravel(), d.ravel()
    _rows("R, r, d", a)
    return _evaluate(1, a, np.zeros_like(a), np.zeros_like(a), None)


def sunlight(points_km, block):
    """GPU glu_sunlight() at points (n, 3) km in the block's frame."""
    p = _rows("points_km", points_km, width=3)
    a = np.zeros((p.shape[0], 4)); a[:, :3] = p
    return _evaluate(2, a, np.zeros_like(a), np.zeros_like(a), _block(block))


def _evaluate(mode, a, b, c, block):
    n = a.shape[0]
    if n == 0:
        return np.zeros(0)
    return run_per_sample(eval_shader(), {"a_tex": a, "b_tex": b, "c_tex": c},
                          blocks={"shadows": _block(block)}, ints={"mode": mode})[:, 0]
