"""Keyframe planning: key times and values such that Blender's interpolation stays in budget.

Interpolation: LINEAR throughout.  Blender evaluates a LINEAR F-curve exactly as
np.interp does, so the error a plan reports is the error Blender will show (up to the
float32 storage of key times and values, which the plan includes by rounding like Blender).
- Uniform rotation (spin, circular orbits): two keys and a Cycles modifier (REPEAT), exact.
- Elliptic orbits: keys uniform in eccentric anomaly E (times from Kepler's equation in the
  forward direction, no solver), where a uniform-in-time plan would crowd aphelion and
  starve perihelion; the count grows until dense resampling meets the budget.
- Any other trajectory: keys uniform in time, same refinement.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kepler import solve

SAMPLES_PER_SEGMENT = 5   # the error of a LINEAR segment on a smooth arc peaks mid-segment
MAX_KEYS = 1_000_000


@dataclass(frozen=True)
class KeyPlan:
    frames: np.ndarray     # (k,) key times in frames
    values: np.ndarray     # (k, dims) key values, rounded to float32 as Blender stores them
    cyclic: bool           # True: a Cycles modifier (REPEAT) repeats the keys forever
    max_error: float       # measured worst |interpolated - exact|, in the trajectory's units

    @property
    def count(self):
        return len(self.frames)


def _f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def linear_cycle(frame0, period_frames, value0, value1) -> KeyPlan:
    """Two keys (frame0, value0) and (frame0 + period, value1), repeated by a Cycles modifier."""
    if not np.isfinite(period_frames) or period_frames == 0:
        raise ValueError(f"period_frames: must be finite and non-zero, got {period_frames}")
    if period_frames < 0:                    # keep key times increasing; swap the values
        frame0, period_frames = frame0 + period_frames, -period_frames
        value0, value1 = value1, value0
    frames = _f32([frame0, frame0 + period_frames])
    values = _f32(np.array([[value0], [value1]], dtype=np.float64))
    exact_rate = (value1 - value0) / period_frames
    stored_rate = (values[1, 0] - values[0, 0]) / (frames[1] - frames[0])
    error = abs(stored_rate - exact_rate) * period_frames + abs(values[0, 0] - value0)
    return KeyPlan(frames, values, True, float(error))


def interpolate(plan: KeyPlan, frames):
    """What Blender shows at `frames` for a LINEAR plan (no extrapolation past the ends)."""
    f = np.asarray(frames, dtype=np.float64)
    if plan.cyclic:
        f0, f1 = plan.frames[0], plan.frames[-1]
        f = f0 + np.mod(f - f0, f1 - f0)
    return np.stack([np.interp(f, plan.frames, plan.values[:, i]) for i in range(plan.values.shape[1])],
                    axis=-1)


def _times_uniform_in_e(frame0, frame1, count, e, mean_anomaly0, rate):
    """`count` + 1 key times uniform in eccentric anomaly between frame0 and frame1."""
    E0 = solve(mean_anomaly0, e)
    E1 = solve(mean_anomaly0 + rate * (frame1 - frame0), e)
    E = np.linspace(E0, E1, count + 1)
    t = frame0 + (E - e * np.sin(E) - mean_anomaly0) / rate
    t[0], t[-1] = frame0, frame1
    return np.maximum.accumulate(t)


def plan(trajectory, frame_start, frame_end, budget, *, eccentricity=None, mean_anomaly0=None,
         rate=None, initial_segments=8) -> KeyPlan:
    """Keys for `trajectory(frames) -> (n, dims)` on [frame_start, frame_end] within `budget`.

    With eccentricity, mean_anomaly0 (rad at frame_start) and rate (rad per frame) the keys
    are uniform in eccentric anomaly; otherwise uniform in time.
    """
    if not (np.isfinite(budget) and budget > 0):
        raise ValueError(f"budget: must be a finite number > 0, got {budget}")
    if not frame_end > frame_start:
        raise ValueError(f"frame_end: must be greater than frame_start ({frame_start}), got {frame_end}")
    elliptic = eccentricity is not None and rate
    segments = max(1, int(initial_segments))
    previous = np.inf
    for _ in range(40):
        if elliptic:
            t = _times_uniform_in_e(frame_start, frame_end, segments, eccentricity, mean_anomaly0, rate)
        else:
            t = np.linspace(frame_start, frame_end, segments + 1)
        candidate = KeyPlan(_f32(t), _f32(trajectory(t)), False, 0.0)
        frac = (np.arange(SAMPLES_PER_SEGMENT) + 0.5) / SAMPLES_PER_SEGMENT
        dense = (candidate.frames[:-1, None] + np.diff(candidate.frames)[:, None] * frac[None, :]).ravel()
        err = float(np.max(np.linalg.norm(interpolate(candidate, dense) - trajectory(dense), axis=-1)))
        # Stop at the budget, or where more keys stop helping (the float32 floor of the values).
        if err <= budget or segments >= MAX_KEYS or err > 0.8 * previous:
            return KeyPlan(candidate.frames, candidate.values, False, err)
        previous = err
        # Linear interpolation error falls as 1/N^2: aim for the budget with 10 % margin.
        growth = min(8.0, max(1.25, 1.1 * np.sqrt(err / budget)))
        segments = min(MAX_KEYS, int(np.ceil(segments * growth)))
    raise RuntimeError(f"keyframes: could not reach the budget {budget} (last error {err})")
