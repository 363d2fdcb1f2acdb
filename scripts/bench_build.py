"""Building the solar_system scene against keyframe_insert, and true scale against compressed."""
from __future__ import annotations

import time

import numpy as np

from benchkit import median_time, smoking


def _insert_loop(plans):
    """Baseline: the same keys written with obj.keyframe_insert, one call per key and channel."""
    import bpy
    for ob, path, plan in plans:
        for f, v in zip(plan.frames, plan.values):
            if path == "location":
                ob.location = v
            else:
                ob.rotation_euler[2] = v[0]
            ob.keyframe_insert(path, index=-1 if path == "location" else 2, frame=float(f))
    return bpy


def _read_back(scene):
    """[(data_path, KeyPlan of co values)] of every owned action's F-curves (values only)."""
    from gluniverse_addon.core import keyframes
    plans, key_count = [], 0
    for ob in list(scene.objects):
        ad = ob.animation_data
        if not (ad and ad.action):
            continue
        action = ad.action
        if hasattr(action, "layers") and len(action.layers):
            curves = action.layers[0].strips[0].channelbag(ad.action_slot).fcurves
        else:
            curves = action.fcurves
        by_path = {}
        for fc in curves:
            co = np.empty(len(fc.keyframe_points) * 2, dtype=np.float32)
            fc.keyframe_points.foreach_get("co", co)
            by_path.setdefault(fc.data_path, []).append(co.reshape(-1, 2))
            key_count += len(fc.keyframe_points)
        for path, chans in by_path.items():
            n = min(len(c) for c in chans)
            values = np.stack([c[:n, 1] for c in chans], axis=-1)
            plans.append((path, keyframes.KeyPlan(chans[0][:n, 0].astype(np.float64), values.astype(np.float64),
                                                  False, 0.0)))
    return plans, key_count


def bench_build(rep, quick, plot):
    import bpy
    from gluniverse_addon.scene import build_scene, fcurves
    from gluniverse_addon.core import keyframes
    frames = 100 if smoking() else 1000 if quick else 10_000
    t_build = median_time(lambda: build_scene("solar_system", frame_end=frames, textures=False), 3)
    scene = build_scene("solar_system", frame_end=frames, textures=False)
    plans, key_count = _read_back(scene)

    def dummies():
        out = []
        for i, (path, plan) in enumerate(plans):
            d = bpy.data.objects.new(f"bench {i}", None)
            scene.collection.objects.link(d)
            out.append((d, path, plan))
        return out

    def cleanup(targets):
        for d, _, _ in targets:
            bpy.data.objects.remove(d)

    targets = dummies()
    t0 = time.perf_counter()
    for d, path, plan in targets:
        fcurves.write_plan(d, path, plan, 2 if path == "rotation_euler" else 0)
    t_bulk = time.perf_counter() - t0
    cleanup(targets)
    targets = dummies()
    t0 = time.perf_counter()
    _insert_loop(targets)
    t_same = time.perf_counter() - t0
    cleanup(targets)
    per_frame = [(path, keyframes.KeyPlan(np.arange(1, frames + 1, dtype=np.float64),
                                          np.zeros((frames, 3 if path == "location" else 1)), False, 0.0))
                 for path, _ in plans]
    saved, plans[:] = list(plans), per_frame
    targets = dummies()
    t0 = time.perf_counter()
    _insert_loop(targets)
    t_naive = time.perf_counter() - t0
    cleanup(targets)
    plans[:] = saved
    # True scale against compressed, default frames and the long range (issue 14: within 2x).
    scale_rows = []
    ratios = []
    reps = 1 if quick else 3
    for n_frames in ((250,) if quick else (250, frames)):
        t_c = median_time(lambda: build_scene("solar_system", frame_end=n_frames, textures=False), reps)
        try:
            t_t = median_time(lambda: build_scene("solar_system", frame_end=n_frames, textures=False, scale="true",
                                                  focus="Earth"), reps)
            t_s = median_time(lambda: build_scene("solar_system", frame_end=n_frames, textures=False,
                                                  scale="true"), reps)
        except ValueError as exc:                # the builder's own key cap refused this range
            scale_rows.append((f"true scale, {n_frames:,} frames", f"refused: {exc}", ""))
            continue
        ratios.append(t_t / t_c)
        scale_rows += [(f"compressed, {n_frames:,} frames (baseline)", f"{t_c:.3f}", "1.00"),
                       (f"true scale, focus Sun, {n_frames:,} frames", f"{t_s:.3f}", f"{t_s / t_c:.2f}"),
                       (f"true scale, focus Earth, {n_frames:,} frames", f"{t_t:.3f}", f"{t_t / t_c:.2f}")]
    rep.headline["build_seconds"] = t_build
    rep.headline["build_speedup"] = t_naive / t_build
    rep.headline["build_frames"] = frames
    rep.headline["true_build_ratio"] = max(ratios) if ratios else float("nan")
    rep.table("Building the solar_system scene",
              f"{frames:,} frames; build_scene wrote {key_count:,} keys (sum over F-curves) with whatever planner the "
              "builder uses now.  Baselines in the same run: the same keys written with obj.keyframe_insert, and "
              "the naive way (keyframe_insert on every frame of every animated channel).",
              ["what", "seconds", "vs build_scene"],
              [("build_scene (planner + bulk keyframe_points.add/foreach_set, meshes, materials)", f"{t_build:.3f}", "1"),
               ("only writing its keys in bulk", f"{t_bulk:.3f}", f"{t_bulk / t_build:.2f}"),
               ("the same keys with keyframe_insert", f"{t_same:.3f}", f"{t_same / t_build:.2f}"),
               (f"keyframe_insert on every frame ({len(plans)} channels x {frames:,} frames)", f"{t_naive:.3f}",
                f"{t_naive / t_build:.0f}x")],
              "planned keys written in bulk: keyframe_insert costs per call, and keying every frame multiplies "
              f"the calls; bulk writes of planned keys are {t_same / max(t_bulk, 1e-9):.0f}x faster than "
              "keyframe_insert for the same keys.")
    rep.table("Building: true scale against compressed",
              f"build_scene('solar_system', textures=False) with the default and the long frame range; median of {reps}.",
              ["build", "seconds", "vs compressed"], scale_rows,
              f"goal: true-scale builds within 2x of the compressed build; worst ratio here "
              f"{max(ratios, default=float('nan')):.2f}x ({'met' if ratios and max(ratios) <= 2 else 'not met'}).")
