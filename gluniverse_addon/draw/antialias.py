"""Jittered supersampling: the frame drawn `samples` times with sub-pixel offsets, averaged.

Offsets are a stratified pattern in the pixel: for n samples, a ceil(sqrt n)-square grid, one
sample per cell at the cell centre shifted by a fixed (seeded) jitter inside the cell, so the
result is deterministic.  One sample is the plain, unshifted frame.  The caller adds
`jitter_ndc_xy` to its projection (`jitter_projection`), which moves the whole image by that
many NDC units; every pass sees the same scene.
"""
from __future__ import annotations

import math

import numpy as np

MAX_SAMPLES = 64


def check_samples(samples):
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or not 1 <= samples <= MAX_SAMPLES:
        raise ValueError(f"samples: must be an integer within [1, {MAX_SAMPLES}], got {samples!r}")
    return int(samples)


def offsets_px(samples):
    """(samples, 2) sub-pixel offsets in pixels, each within (-0.5, 0.5); zero for one sample."""
    n = check_samples(samples)
    if n == 1:
        return np.zeros((1, 2))
    k = math.ceil(math.sqrt(n))
    rng = np.random.default_rng(n)
    cells = rng.permutation(k * k)[:n]
    cx, cy = cells % k, cells // k
    jitter = rng.uniform(-0.35, 0.35, size=(n, 2))
    out = np.stack([(cx + 0.5 + jitter[:, 0]) / k - 0.5, (cy + 0.5 + jitter[:, 1]) / k - 0.5], axis=-1)
    return out - out.mean(axis=0)          # no net shift of the image


def jitter_projection(projection, jitter_ndc_xy):
    """The projection with the image moved by jitter_ndc_xy (NDC units): clip.xy += j * clip.w."""
    p = np.array(projection, dtype=np.float64)
    p[0] += jitter_ndc_xy[0] * p[3]
    p[1] += jitter_ndc_xy[1] * p[3]
    return p


def render_supersampled(draw_once, width, height, samples):
    """Average of draw_once(jitter_ndc_xy) over `samples` jittered passes, float32 (h, w, 4).

    draw_once(jitter) must draw the frame with its projection offset by `jitter` (NDC x, y) and
    return its float (h, w, 4) pixels; for one sample the jitter is (0, 0).
    """
    if width < 1 or height < 1:
        raise ValueError(f"width, height: must be >= 1, got {width!r} x {height!r}")
    offs = offsets_px(samples)
    acc = np.zeros((height, width, 4), dtype=np.float64)
    for dx, dy in offs:
        px = np.asarray(draw_once((2.0 * dx / width, 2.0 * dy / height)), dtype=np.float64)
        if px.shape != acc.shape:
            raise ValueError(f"draw_once: returned shape {px.shape}, expected {acc.shape}")
        acc += px
    return (acc / len(offs)).astype(np.float32)
