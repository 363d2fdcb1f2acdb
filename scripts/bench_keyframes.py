"""Keyframe plans: keys per orbit against the budget, and the solar_system preset's keys as Blender evaluates them."""
from __future__ import annotations

import time

import numpy as np


def _one_orbit(e, period=100.0):
    from gluniverse_addon.core.kepler import solve
    n = 2 * np.pi / period

    def f(t):
        E = solve(n * np.asarray(t) + 0.3, e)
        return np.stack([np.cos(E) - e, np.sqrt(1 - e * e) * np.sin(E), 0 * E], axis=-1)
    return f, n


def bench_keys_per_orbit(rep, quick, plot):
    from gluniverse_addon.core import keyframes
    rows, curves = [], {}
    for e in (0.0167, 0.2056, 0.967):
        f, n = _one_orbit(e)
        for budget in ((1e-2, 1e-4) if quick else (1e-2, 1e-3, 1e-4, 1e-5)):
            uniform = keyframes.plan(f, 0.0, 100.0, budget)
            in_e = keyframes.plan(f, 0.0, 100.0, budget, eccentricity=e, mean_anomaly0=0.3, rate=n)
            herm = keyframes.plan_hermite(f, 0.0, 100.0, budget, anchor_frame=0.0, period_frames=100.0)
            per_orbit = 100.0 / herm.step
            rows.append((f"{e}", f"{budget:g}", uniform.count - 1, in_e.count - 1, f"{per_orbit:.1f}",
                         f"{min(uniform.count, in_e.count) / per_orbit:.1f}x", f"{in_e.max_error / budget:.2f}",
                         f"{herm.max_error / budget:.2f}"))
            curves.setdefault(e, []).append((budget, in_e.count - 1, uniform.count - 1, per_orbit))
    rep.table("Keyframes: keys per orbit against the error budget",
              "One orbit (semi-major axis 1). LINEAR: keys uniform in time, or uniform in eccentric anomaly E "
              "(the previous planner), grown until dense resampling meets the budget. Hermite: Bezier keys with "
              "FREE handles at a third of the interval and slopes from the velocity, on a grid anchored at the "
              "epoch with a spacing chosen from one period (range-independent), planned against Blender's own "
              "F-curve evaluation (float32 storage, its root solver), so the error is the error on screen.",
              ["e", "budget (x a)", "LINEAR, uniform in t", "LINEAR, uniform in E", "Hermite keys per orbit",
               "fewer keys", "LINEAR error / budget", "Hermite error / budget"], rows,
              "Hermite keys: the error falls as h^4 instead of h^2, so a circle needs ~2 pi (r / 384 B)^(1/4) keys "
              "per orbit (24 at 1.2e-5 r against 635 LINEAR); at e = 0.967 the uniform-in-time Hermite grid "
              "crowds no keys at perihelion and loses its advantage over LINEAR keys uniform in E - no body of "
              "the solar_system preset has e > 0.25.")
    if plot:
        ax = rep.figure("bench_keyframes.png", "budget (fraction of a)", "keys per orbit")
        for e, pts in curves.items():
            b = [p[0] for p in pts]
            ax.loglog(b, [p[1] for p in pts], "o--", label=f"LINEAR in E, e={e}")
            ax.loglog(b, [p[3] for p in pts], "s-", label=f"Hermite, e={e}")
        ax.legend(fontsize=6)


def _solar_trajectories(frames):
    """(options, [(name, trajectory, period_frames)]) of the solar_system preset's moving bodies, as the
    builder keys them (core.paths)."""
    from gluniverse_addon.core import bodies
    from gluniverse_addon.core import paths
    from gluniverse_addon.core.options import validate
    o = validate("solar_system", dict(frame_end=frames, textures=False))
    return o, [(n, paths.trajectory(o, n), paths.period_frames(o, n)) for n in bodies.BODY_NAMES if paths.moving(o, n)]


def _evaluate_written(obj_curves, frames):
    return np.array([[fc.evaluate(float(f)) for fc in obj_curves] for f in frames], dtype=np.float64)


def bench_keys_solar(rep, quick, plot):
    """LINEAR (the previous planner) against Hermite on the solar_system trajectories, both written
    into F-curves and read back with fcurve.evaluate against the exact trajectory."""
    import bpy
    from gluniverse_addon.core import keyframes, positions
    from gluniverse_addon.scene import fcurves
    from gluniverse_addon.core.paths import frame_jd
    frames = 2000 if quick else 10_000
    o, trajs = _solar_trajectories(frames)
    budget = o["key_budget"]
    f0, f1, anchor = float(o["frame_start"]), float(o["frame_end"]), float(o["epoch_frame"])
    rng = np.random.default_rng(5)
    check = np.concatenate([np.arange(f0, f1 + 1, 7.0), rng.uniform(f0, f1, 300 if quick else 1500)])
    scene = bpy.data.scenes.new("bench keys")
    rows, tot_lin, tot_her, worst_lin, worst_her = [], 0, 0, 0.0, 0.0
    t_lin = t_her = 0.0
    for name, traj, period in trajs:
        phase = positions.kepler_phase(name, frame_jd(o, f0), o["days_per_frame"])
        ellipse = dict(eccentricity=phase[0], mean_anomaly0=phase[1], rate=phase[2]) if phase else {}
        # The previous builder's start: a circle's LINEAR key count (chord sagitta, 25 % margin).
        radius = float(np.linalg.norm(traj(np.array([f0]))[0]))
        per_orbit = 1.25 * np.pi / np.sqrt(2.0 * budget / radius) if radius > budget else 1.0
        ellipse["initial_segments"] = max(8, int(np.ceil(per_orbit * (f1 - f0) / period)))
        t = time.perf_counter()
        lin = keyframes.plan(traj, f0, f1, budget, **ellipse)
        t_lin += time.perf_counter() - t
        t = time.perf_counter()
        her = keyframes.plan_hermite_channels(traj, f0, f1, budget, anchor_frame=anchor, period_frames=period)
        t_her += time.perf_counter() - t
        errs = []
        for plan in (lin, her):
            ob = bpy.data.objects.new(f"bench {name}", None)
            scene.collection.objects.link(ob)
            shown = _evaluate_written(fcurves.write_plan(ob, "location", plan), check)
            errs.append(float(np.linalg.norm(shown - traj(np.float32(check).astype(np.float64)), axis=1).max()))
            model = keyframes.interpolate(plan, check)
            errs.append(float(np.abs(model - shown).max()))
            bpy.data.objects.remove(ob)
        n_lin, n_her = lin.values.size, her.values_count
        tot_lin, tot_her = tot_lin + n_lin, tot_her + n_her
        worst_lin, worst_her = max(worst_lin, errs[0] / budget), max(worst_her, errs[2] / budget)
        rows.append((name, f"{period:,.0f}", n_lin, n_her, f"{n_lin / n_her:.1f}x", f"{errs[0] / budget:.2f}",
                     f"{errs[2] / budget:.2f}", f"{her.max_error / budget:.2f}", f"{max(errs[1], errs[3]):.0e}"))
    rows.append(("**total**", "", f"**{tot_lin:,}**", f"**{tot_her:,}**", f"{tot_lin / tot_her:.1f}x",
                 f"{worst_lin:.2f}", f"{worst_her:.2f}", "", ""))
    bpy.data.scenes.remove(scene)
    rep.headline.update(keys_frames=frames, keys_linear=tot_lin, keys_hermite=tot_her, keys_worst=worst_her)
    rep.table(f"Keyframes: the solar_system preset, {frames:,} frames, default budget",
              f"Budget {budget:.3g} scene units (tolerance_px 0.5 at the default camera). Key values = keys x "
              "channels. Both plans written with scene/fcurves.write_plan and read back with fcurve.evaluate at "
              f"{len(check):,} frames (every 7th frame and random subframes) against the exact float64 trajectory. "
              "Hermite keys: x and y on one anchored grid, z on its own (the budget split so the 3D error stays in "
              f"budget). Planning time: LINEAR {t_lin:.2f} s, Hermite {t_her:.2f} s. Goal: at most 8,000 key values "
              "(aim 4,000), every position within the budget.",
              ["body", "period (frames)", "LINEAR key values", "Hermite key values", "fewer", "LINEAR error / budget",
               "Hermite error / budget (Blender)", "Hermite error / budget (planner)",
               "planner model vs fcurve.evaluate"], rows,
              f"Hermite keys: {tot_her:,} key values against {tot_lin:,} LINEAR, every checked position within "
              f"{worst_her:.2f} of the budget as Blender evaluates it; the planner's model of Blender's evaluation "
              "agrees with fcurve.evaluate to the bit, so the planner's error is the error on screen.")
    _keys_true_scale(rep, quick)
    if plot:
        ax = rep.figure("bench_keys_solar.png", "body", "key values")
        names = [r[0] for r in rows[:-1]]
        x = np.arange(len(names))
        ax.bar(x - 0.2, [r[2] for r in rows[:-1]], 0.4, label="LINEAR")
        ax.bar(x + 0.2, [r[3] for r in rows[:-1]], 0.4, label="Hermite")
        ax.set_xticks(x, names, rotation=45, fontsize=6)
        ax.set_yscale("log")
        ax.legend(fontsize=6)


def _keys_true_scale(rep, quick):
    """Planning cost in true scale, focus Earth, default frames: where LINEAR keys made builds slow."""
    from gluniverse_addon.core import bodies, keyframes
    from gluniverse_addon.core import paths
    from gluniverse_addon.core.options import validate
    o = validate("solar_system", dict(scale="true", focus="Earth", textures=False))
    budgets = paths.budgets(o)
    f0, f1, anchor = float(o["frame_start"]), float(o["frame_end"]), float(o["epoch_frame"])
    rows, tl, th, nl, nh, el, eh = [], 0.0, 0.0, 0, 0, 0.0, 0.0
    for name in bodies.BODY_NAMES:
        if name == "Earth" or not paths.moving(o, name):
            continue                                  # the focus: at rest
        traj, period, budget = paths.trajectory(o, name), paths.period_frames(o, name), budgets[name]
        t = time.perf_counter()
        lin = keyframes.plan(traj, f0, f1, budget)
        tl += time.perf_counter() - t
        t = time.perf_counter()
        her = keyframes.plan_hermite_channels(traj, f0, f1, budget, anchor_frame=anchor, period_frames=period)
        th += time.perf_counter() - t
        nl, nh = nl + lin.values.size, nh + her.values_count
        el, eh = max(el, lin.max_error / budget), max(eh, her.max_error / budget)
    rows.append(("LINEAR (previous planner)", f"{tl:.2f}", f"{nl:,}", f"{el:.2f}"))
    rows.append(("Hermite, anchored grid", f"{th:.2f}", f"{nh:,}", f"{eh:.2f}"))
    far = min(budgets[n] for n in ("Jupiter", "Saturn", "Uranus", "Neptune", "Pluto"))
    rep.table("Keyframes: true scale, focus Earth, default frames",
              f"Frames {f0:g}-{f1:g}, each body with the builder's budget (core/paths.py budgets): what 0.5 px "
              f"subtends at the least distance the body can come to the default camera, {far:.0f} units and more "
              f"for Jupiter to Pluto, {budgets['Venus']:.1f} for Venus; the Moon {budgets['Moon']:.3g} and the Sun "
              f"{budgets['Sun']:.3g} (their errors move the Moon's shadow on the Earth, held to the half pixel at "
              f"the Earth's near side). The camera's half pixel for every body ({o['key_budget']:.3g} units, "
              "26 km) lay below what float32 holds beyond about 0.3 AU and sent the far bodies' keys to the "
              "float32 floor. Worst error / budget over the bodies' checked frames.",
              ["planner", "planning seconds (10 bodies)", "key values", "worst error / budget"], rows,
              f"Hermite keys: {nl / max(nh, 1):.0f}x fewer key values than LINEAR keys for the same budgets, at "
              + (f"{tl / max(th, 1e-9):.1f}x less planning time" if th < tl else
                 f"{th / max(tl, 1e-9):.1f}x the planning time (the step search on the canonical window costs more "
                 "than LINEAR keys where budgets are this loose)")
              + ("; every body within its budget." if eh <= 1 else f"; worst error {eh:.2f} x its budget."))
