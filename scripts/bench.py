"""Speed against error, measured on this machine: one command, one report.

    python scripts/bench.py --write-docs          # full run: docs/benchmarks.md, docs/bench_*.png, README numbers
    python scripts/bench.py --quick               # a few minutes on 2 cores, into a scratch directory
    python scripts/bench.py --quick --out DIR     # the smoke test's form

Every benchmark is a ratio against a baseline measured in the same run, the median of several
repetitions.  Only a full run with --write-docs rewrites the README's numbers block (between
<!-- bench:start --> and <!-- bench:end -->); nothing touches docs/ without --write-docs.
"""
from __future__ import annotations

import argparse
import datetime
import os
import platform
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


class Report:
    def __init__(self):
        self.sections, self.plots, self.headline = [], [], {}

    def figure(self, file_name, xlabel, ylabel):
        """A new 5 x 3 inch plot saved as docs/<file_name> with the report."""
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 3))
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        self.plots.append((file_name, fig))
        return ax

    def table(self, title, intro, header, rows, choice):
        lines = [f"## {title}", "", intro, "", "| " + " | ".join(header) + " |",
                 "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
        lines += ["", f"**Default and why:** {choice}", ""]
        self.sections.append("\n".join(lines))


# ----------------------------------------------------------------------------- lighting

def bench_lighting(rep, quick, plot):
    from glsl_reference import colour, lighting as ref
    from glsl_reference.gpu import lighting as gpu_lighting
    from support.lighting_cases import GLOBAL_AMBIENT, border_allowance, light, material, random_samples, tolerance
    n = 100_000 if quick else 1_000_000
    repeat = 3 if quick else 5
    rows, series = [], {}
    for model in ("blinn", "phong"):
        for alpha in ((1.0, 50.0, 4096.0) if quick else (1.0, 10.0, 50.0, 200.0, 1000.0, 4096.0)):
            P, N, T = random_samples(n, 1.0, seed=int(alpha))
            kw = dict(eye=[0.5, -0.5, 4.0], light=light((6.0, 4.0, 2.0)), material=material(alpha),
                      global_ambient=GLOBAL_AMBIENT, model=model)
            g = gpu_lighting.shade(P, N, T, **kw)
            r = ref.shade(P, N, T, **kw)
            _, _, s = ref.terms(P, N, T, **kw)
            _, near = border_allowance(P, N, T, kw["eye"], kw["light"], kw["material"], model)
            err = np.abs(g - r)[~near]
            ratio = float((err / tolerance(r, s, alpha)[~near]).max())
            lvl = np.abs(colour.to_8bit(g).astype(int) - colour.to_8bit(r).astype(int)).max(axis=1)
            t_ref = median_time(lambda: ref.shade(P, N, T, **kw), repeat)
            t_gpu = median_time(lambda: gpu_lighting.shade(P, N, T, **kw), repeat)
            rows.append((model, f"{alpha:g}", f"{n / t_ref / 1e6:.2f}", f"{n / t_gpu / 1e6:.2f}",
                         f"{t_ref / t_gpu:.1f}x", f"{err.max():.1e}", f"{ratio:.3f}",
                         f"{100 * np.mean(lvl > 0):.4f} % (max {lvl.max()})"))
            series.setdefault(model, []).append((alpha, ratio))
    rep.headline["lighting_worst_ratio"] = max(float(r[6]) for r in rows)
    rep.headline["lighting_speedup"] = statistics.median(float(r[4][:-1]) for r in rows)
    rep.table("Lighting: NumPy float64 reference against the GPU path",
              f"{n:,} random samples per row; GPU = upload, draw, RGBA32F readback (glsl_reference.gpu.lighting). "
              "Error over samples away from the N.L = 0 and x = 0 borders; tolerance "
              "1e-5 + 4 eps |ref| + 16 max(alpha, 1) eps |specular|.",
              ["model", "shininess", "reference Msamples/s", "GPU Msamples/s", "GPU / reference", "max |error|",
               "worst error / tolerance", "8-bit pixels differing"], rows,
              "the GPU path for drawing (it is what users see); the reference only for checking. The error stays "
              "a fraction of the tolerance for every shininess, so no precision mode is needed.")
    if plot:
        ax = rep.figure("bench_lighting.png", "shininess alpha", "worst error / tolerance")
        for model, pts in series.items():
            ax.semilogx(*zip(*pts), marker="o", label=model)
        ax.legend()


# ----------------------------------------------------------------------------- Kepler

def _mp_kepler(M, e):
    import mpmath as mp
    mp.mp.dps = 40
    M, e = mp.mpf(M), mp.mpf(e)
    s, a = (1 if M >= 0 else -1), abs(M)
    lo, hi = mp.mpf(0), mp.pi
    for _ in range(140):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if mid - e * mp.sin(mid) > a else (mid, hi)
    return s * (lo + hi) / 2


def bench_kepler(rep, quick, plot):
    from gluniverse_addon.core.kepler import solve

    def newton_naive(M, e, tol=1e-15, max_iter=50):
        E = M.copy()
        for _ in range(max_iter):
            d = (E - e * np.sin(E) - M) / (1 - e * np.cos(E))
            E = E - d
            if np.all(np.abs(d) < tol):
                break
        return E

    def fixed_five(M, e):
        E = M + e * np.sin(M)
        for _ in range(5):
            E = E - (E - e * np.sin(E) - M) / (1 - e * np.cos(E))
        return E

    rng = np.random.default_rng(1)
    n_err = 150 if quick else 600
    rows, pts = [], []
    for label, emax in (("typical, e <= 0.3", 0.3), ("hard corner, e in [0.99, 1 - 1e-9], |M| < 0.01", None)):
        if emax is None:
            e = 1 - 10 ** rng.uniform(-9, -2, n_err)
            M = rng.uniform(-0.01, 0.01, n_err)
        else:
            e = rng.uniform(0, emax, n_err)
            M = rng.uniform(-np.pi, np.pi, n_err)
        truth = np.array([float(_mp_kepler(m, ee)) for m, ee in zip(M, e)])
        big_M = np.tile(M, 2000 // 1 if not quick else 300)
        big_e = np.tile(e, 2000 // 1 if not quick else 300)
        base = None
        for name, fn in (("naive Newton from E0 = M (baseline)", newton_naive), ("5 fixed Newton steps", fixed_five),
                         ("Markley + careful Newton (project)", solve)):
            with np.errstate(all="ignore"):
                err = np.abs(fn(M, e) - truth)
                t = median_time(lambda: fn(big_M, big_e), 3)
            ns = t / big_M.size * 1e9
            base = base or ns
            worst = np.nanmax(np.where(np.isfinite(err), err, np.inf))
            rows.append((label, name, f"{ns:.0f}", f"{ns / base:.2f}", f"{worst:.1e}"))
            pts.append((name, label, ns, worst))
    rep.headline["kepler_worst"] = max(p[3] for p in pts if "project" in p[0])
    rep.table("Kepler solvers", f"Error against 40-digit mpmath on {n_err} cases per regime; time vectorised over "
              f"{(300 if quick else 2000) * n_err:,} solves.",
              ["regime", "solver", "ns / solve", "time vs baseline", "max error (rad)"], rows,
              "Markley + one careful Newton step: the only one that meets 1e-15 rad in the corner "
              "e -> 1, M -> 0 (naive Newton stalls or overshoots there) at a fixed cost.")
    if plot:
        ax = rep.figure("bench_kepler.png", "ns per solve", "max error (rad)")
        for name, label, ns, worst in pts:
            ax.loglog(ns, max(worst, 1e-17), "o" if "typical" in label else "s", label=f"{name[:22]} / {label[:8]}")
        ax.legend(fontsize=6)


# ----------------------------------------------------------------------------- positions

def bench_positions(rep, quick, plot):
    from support import de421
    from gluniverse_addon.core import ephemeris
    jd = np.linspace(de421.DE421_RANGE[0], de421.DE421_RANGE[1], 1500 if quick else 5479)

    def ang(a, b):
        c = np.sum(a * b, 1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        return np.degrees(np.arccos(np.clip(c, -1, 1))) * 3600

    rows, pts = [], []
    planets = ["Mercury", "Venus", "Earth", "Mars", "Jupiter", "Saturn", "Uranus", "Neptune", "Pluto"]
    refs = {b: de421.position(b, jd) for b in planets}
    base = None
    for model in ("circular", "kepler", "kepler_rates"):
        t = median_time(lambda: [ephemeris.position(b, jd, model=model) for b in planets], 3)
        us = t / (len(jd) * len(planets)) * 1e6
        base = base or us
        worst_ang = max(ang(ephemeris.position(b, jd, model=model), refs[b]).max() for b in planets)
        worst_km = max(np.linalg.norm(ephemeris.position(b, jd, model=model) - refs[b], axis=1).max() for b in planets)
        rows.append(("planets", model, f"{us:.2f}", f"{us / base:.1f}", f"{worst_ang:.0f}", f"{worst_km:,.0f}"))
        pts.append((model, us, worst_ang))
    ref_moon = de421.position("Moon", jd, center="earth")
    base = None
    for model in ("circular", "kepler", "meeus47"):
        t = median_time(lambda: ephemeris.position("Moon", jd, center="earth", model=model), 3)
        us = t / len(jd) * 1e6
        base = base or us
        p = ephemeris.position("Moon", jd, center="earth", model=model)
        a = ang(p, ref_moon)
        rows.append(("Moon (geocentric)", model, f"{us:.2f}", f"{us / base:.1f}", f"{a.max():.1f}",
                     f"{np.linalg.norm(p - ref_moon, axis=1).max():,.0f}"))
        pts.append(("Moon " + model, us, a.max()))
    rep.headline["moon_max_arcsec"] = float(rows[-1][4])
    rep.table("Positions against JPL DE421 (1900-2050)",
              f"{len(jd)} dates; planets: worst over all nine (heliocentric direction); cost per position, "
              "vectorised over the dates.",
              ["bodies", "model", "us / position", "cost vs cheapest", "max error (arcsec)", "max error (km)"], rows,
              "Kepler with rates (JPL Table 1) for the planets and the Meeus ch. 47 series for the Moon: "
              "the cheapest models whose error is below a pixel for the compressed scene's default camera "
              "(0.5 px = about 0.05 degrees = 180 arcsec), and the Moon within 30 arcsec so eclipses happen on the "
              "right day; a Kepler Moon is off by degrees.")
    if plot:
        ax = rep.figure("bench_positions.png", "us per position", "max error (arcsec)")
        for name, us, err in pts:
            ax.loglog(us, err, "o")
            ax.annotate(name, (us, err), fontsize=6)


# ----------------------------------------------------------------------------- keyframes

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
    frames = 1000 if quick else 10_000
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


# ----------------------------------------------------------------------------- tessellation + rendering

def bench_tessellation(rep, quick, plot):
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.core import sphere
    from gluniverse_addon.draw import engine
    rows, pts = [], []
    base = None
    for seg in ((32, 64, 128) if quick else (32, 48, 64, 96, 128, 192, 256)):
        dev = sphere.silhouette_error(seg, max(32, seg // 2))
        scene = build_scene("heliocentric", textures=False, segments=seg, rings=max(32, seg // 2))
        dg = scene.view_layers[0].depsgraph
        engine.render_pixels(scene, dg, 640, 360)
        t = median_time(lambda: engine.render_pixels(scene, dg, 640, 360), 3 if quick else 5)
        base = base or t
        rows.append((f"{seg} x {max(32, seg // 2)}", f"{dev:.1e}", f"{100 * dev:.2f}", f"{500 * dev:.2f}",
                     f"{t * 1000:.1f}", f"{t / base:.2f}"))
        pts.append((seg, dev))
    rep.table("Tessellation: UV-sphere size against silhouette error and frame time",
              "Silhouette error = worst radial gap between the sphere and its facets, in pixels for a body of "
              "on-screen radius 100 px and 500 px; frame time of the heliocentric scene at 640 x 360 "
              "(GL_UNIVERSE, offscreen + readback).",
              ["segments x rings", "error (x radius)", "px at R = 100 px", "px at R = 500 px", "ms / frame",
               "time vs 32 x 32"], rows,
              "the smallest mesh whose error is under 0.5 px for the largest body at the default camera "
              "(S >= pi sqrt(2 R)), never below the 2016 32 x 32: 60 x 32 for the heliocentric scene; the frame "
              "time barely moves with the mesh on llvmpipe, the error falls as 1/S^2.")
    if plot:
        ax = rep.figure("bench_tessellation.png", "segments", "silhouette error (px)")
        ax.loglog([p[0] for p in pts], [100 * p[1] for p in pts], "o-", label="R = 100 px")
        ax.loglog([p[0] for p in pts], [500 * p[1] for p in pts], "s-", label="R = 500 px")
        ax.axhline(0.5, color="grey", lw=0.8)
        ax.legend()


def bench_rendering(rep, quick, plot):
    import bpy
    from gluniverse_addon import registration
    from gluniverse_addon.scene import build_scene
    registration.register()
    scene = build_scene("heliocentric")
    bpy.context.window.scene = scene
    scene.render.resolution_x, scene.render.resolution_y = (320, 180) if quick else (640, 360)
    scene.render.resolution_percentage = 100
    eevee = "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in bpy.types.RenderSettings.bl_rna.properties[
        "engine"].enum_items.keys() else "BLENDER_EEVEE"
    rows, fps = [], {}
    for label, engine_id in (("Workbench (baseline)", "BLENDER_WORKBENCH"), ("GL_UNIVERSE", "GL_UNIVERSE"),
                             ("EEVEE", eevee)):
        scene.render.engine = engine_id
        if engine_id == eevee:
            scene.eevee.taa_render_samples = 1
        bpy.ops.render.render(scene=scene.name)                  # warm-up: shader compilation
        frames = iter(range(2, 100))
        t = median_time(lambda: (scene.frame_set(next(frames)), bpy.ops.render.render(scene=scene.name)),
                        2 if quick else 5)
        fps[label] = 1 / t
    for label, f in fps.items():
        rows.append((label, f"{f:.1f}", f"{f / fps['Workbench (baseline)']:.2f}"))
    rep.headline["gl_fps"] = fps["GL_UNIVERSE"]
    rep.headline["render_res"] = f"{scene.render.resolution_x}x{scene.render.resolution_y}"
    rep.table("Rendering: frames per second, same scene and resolution",
              f"heliocentric scene, {scene.render.resolution_x} x {scene.render.resolution_y}, bpy.ops.render.render "
              "per frame after one warm-up frame (EEVEE at 1 sample).",
              ["engine", "frames / s", "vs Workbench"], rows,
              "GL_UNIVERSE for the report's lighting; EEVEE and Cycles remain available through the node "
              "materials the builder also makes.")
    if plot:
        ax = rep.figure("bench_rendering.png", "engine", "frames / s")
        ax.bar(list(fps), list(fps.values()))


# ----------------------------------------------------------------------------- engine breakdown

_RESULT_TIMES = {}


def _result_engine():
    """A bench-only render engine: writes given pixels into the render result both ways, timed."""
    import bpy

    class GLU_BENCH_result(bpy.types.RenderEngine):
        bl_idname = "GLU_BENCH_RESULT"
        bl_label = "GL-Universe bench"
        bl_use_preview = False

        def render(self, depsgraph):
            scene = depsgraph.scene
            w, h = scene.render.resolution_x, scene.render.resolution_y
            px = _RESULT_TIMES.get("pixels")
            if px is None or px.shape[:2] != (h, w):
                px = np.random.default_rng(0).random((h, w, 4), dtype=np.float32)
            result = self.begin_result(0, 0, w, h)
            rect = result.layers[0].passes["Combined"].rect
            t0 = time.perf_counter()
            rect.foreach_set(px.ravel())
            t1 = time.perf_counter()
            if _RESULT_TIMES.get("assign", True):
                result.layers[0].passes["Combined"].rect = px.reshape(-1, 4)
            t2 = time.perf_counter()
            _RESULT_TIMES.setdefault("foreach_set", []).append(t1 - t0)
            _RESULT_TIMES.setdefault("assign_ndarray", []).append(t2 - t1)
            self.end_result(result)
    return GLU_BENCH_result


def _camera(scene, depsgraph, w, h, frame):
    cam = scene.camera.evaluated_get(depsgraph)
    proj = np.array(cam.calc_matrix_camera(depsgraph, x=w, y=h, scale_x=1.0, scale_y=1.0), dtype=np.float64)
    try:
        from gluniverse_addon.draw import frame_state
        world = frame_state.camera_world(scene, depsgraph, frame)
    except (ImportError, AttributeError):
        world = np.array(cam.matrix_world, dtype=np.float64)
    return np.linalg.inv(world), proj


def _draw_kwargs(frame):
    import inspect
    from gluniverse_addon.draw.scene_draw import draw_scene
    return {"frame": frame} if "frame" in inspect.signature(draw_scene).parameters else {}


def _gl_steps(scene, w, h, repeat):
    """Median seconds of the GL frame's parts: draw (until the GPU is done), float readback."""
    import gpu
    from gluniverse_addon.draw.scene_draw import draw_scene
    dg = scene.view_layers[0].depsgraph
    frame = scene.frame_current
    view, proj = _camera(scene, dg, w, h, frame)
    kw = _draw_kwargs(frame)
    cpu, draw, read, conv = [], [], [], []
    for _ in range(repeat + 1):
        off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            t0 = time.perf_counter()
            draw_scene(scene, dg, view, proj, encode_srgb=False, **kw)
            tc = time.perf_counter()
            fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")               # waits for the draw
            t1 = time.perf_counter()
            buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
            t2 = time.perf_counter()
            buf.dimensions = w * h * 4
            px = np.asarray(buf, dtype=np.float32).reshape(h, w, 4).copy()
            t3 = time.perf_counter()
        off.free()
        cpu.append(tc - t0)
        draw.append(t1 - t0)
        read.append(t2 - t1)
        conv.append(t3 - t2)
    med = lambda v: statistics.median(v[1:])      # noqa: E731  (the first is a warm-up)
    return med(cpu), med(draw), med(read), med(conv), px


def _edge_passes(scene, w, h, repeat):
    """(seconds per edge pass, share of pixels in the edge mask) of the GL frame at the default samples."""
    from gluniverse_addon.draw import engine, supersample
    dg = scene.view_layers[0].depsgraph
    n = scene.gl_universe.aa_samples
    engine.render_pixels(scene, dg, w, h, samples=n)
    t1 = median_time(lambda: engine.render_pixels(scene, dg, w, h, samples=1), repeat)
    tn = median_time(lambda: engine.render_pixels(scene, dg, w, h, samples=n), repeat)
    frame = scene.frame_current
    view, proj = _camera(scene, dg, w, h, frame)
    mask = supersample.mask_pixels(supersample.scene_quads(scene, dg, view, proj, w, h, frame), w, h)
    return max(tn - t1, 0.0) / n, float(mask.mean())


def bench_engine(rep, quick, plot):
    import bpy
    from gluniverse_addon import registration
    from gluniverse_addon.scene import build_scene
    registration.register()
    w, h = (640, 360) if quick else (1280, 720)
    repeat = 2 if quick else 5
    scene = build_scene("heliocentric")
    bpy.context.window.scene = scene
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    eevee = "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in bpy.types.RenderSettings.bl_rna.properties[
        "engine"].enum_items.keys() else "BLENDER_EEVEE"
    t_cpu, t_draw, t_read, t_conv, px = _gl_steps(scene, w, h, repeat)
    t_edge, mask_share = _edge_passes(scene, w, h, repeat)
    # Result write, both ways, inside a real RenderEngine.render() of the same size.
    cls = _result_engine()
    bpy.utils.register_class(cls)
    try:
        _RESULT_TIMES.clear()
        _RESULT_TIMES["pixels"] = px
        scene.render.engine = cls.bl_idname
        for _ in range(2 if quick else 3):
            bpy.ops.render.render(scene=scene.name)
    finally:
        scene.render.engine = "GL_UNIVERSE"
        bpy.utils.unregister_class(cls)
    t_fe = statistics.median(_RESULT_TIMES["foreach_set"])
    t_as = statistics.median(_RESULT_TIMES["assign_ndarray"])
    tmp = Path(tempfile.mkdtemp(prefix="glu-bench-"))
    g = scene.gl_universe
    gl_default = getattr(g, "aa_samples", 1)
    wb_default = scene.display.render_aa

    def gl_samples(n):
        if hasattr(g, "aa_samples"):
            g.aa_samples = n

    def wb_aa(mode):
        scene.display.render_aa = mode

    configs = [(f"GL_UNIVERSE, {gl_default} samples (default)", "GL_UNIVERSE", lambda: gl_samples(gl_default)),
               ("GL_UNIVERSE, 1 sample", "GL_UNIVERSE", lambda: gl_samples(1)),
               (f"Workbench, render_aa {wb_default} (default)", "BLENDER_WORKBENCH", lambda: wb_aa(wb_default)),
               ("Workbench, no antialiasing", "BLENDER_WORKBENCH", lambda: wb_aa("OFF")),
               ("EEVEE, 1 sample", eevee, lambda: setattr(scene.eevee, "taa_render_samples", 1))]
    whole, save = {}, {}
    for label, engine_id, setup in configs:
        scene.render.engine = engine_id
        setup()
        bpy.ops.render.render(scene=scene.name)                  # warm-up: shader compilation
        frames = iter(range(2, 100))
        n = (1 if quick else 3) if engine_id == eevee else repeat
        whole[label] = median_time(lambda: (scene.frame_set(next(frames)), bpy.ops.render.render(scene=scene.name)), n)
        image = bpy.data.images["Render Result"]
        save[label] = median_time(lambda: image.save_render(str(tmp / "frame.png"), scene=scene), 2)
    gl_samples(gl_default)
    wb_aa(wb_default)
    shutil.rmtree(tmp, ignore_errors=True)
    labels = [c[0] for c in configs]
    gl, gl1, wb, wb1, ee = (whole[k] for k in labels)
    ms = lambda t: f"{t * 1000:.1f}"      # noqa: E731
    rows = [(labels[0], f"{ms(t_draw)} + {gl_default} edge passes of {ms(t_edge)} ({100 * mask_share:.1f} % of "
             "the pixels)", f"{ms(t_read + t_conv)}",
             f"{ms(t_fe)} (rect = ndarray: {ms(t_as)})", ms(save[labels[0]]), ms(gl), "1.00"),
            (labels[1], f"{ms(t_draw)} (CPU {ms(t_cpu)})", ms(t_read + t_conv), ms(t_fe), ms(save[labels[1]]), ms(gl1),
             f"{gl1 / gl:.2f}")]
    for label in labels[2:]:
        rows.append((label, "inside Blender", "inside Blender", "inside Blender", ms(save[label]), ms(whole[label]),
                     f"{whole[label] / gl:.1f}"))
    r_wb, r_ee, r_wb1, r_ee1 = wb / gl, ee / gl, wb1 / gl1, ee / gl1
    rep.headline.update(gl_render_ms=gl * 1000, gl_vs_workbench=r_wb, gl_vs_eevee=r_ee, engine_res=f"{w}x{h}",
                        gl1_vs_workbench1=r_wb1, gl1_vs_eevee=r_ee1, gl_samples=gl_default)
    verdict = lambda r, goal: "met" if r >= goal else "not met"     # noqa: E731
    rep.table(f"Render engines: where a frame's time goes ({w} x {h})",
              f"heliocentric scene; ms, medians. GL_UNIVERSE parts measured apart: draw = draw_scene() into an "
              "RGBA32F offscreen until the GPU is done (CPU = until draw_scene returns), and with antialiasing "
              "one edge pass per sample (draw/supersample.py: (render_pixels at n samples - at 1 sample) / n, "
              "mask, resolve and the first pass's split from the sky included) at the pixels the edge mask holds; "
              f"readback = read_color FLOAT + ndarray ({ms(t_read)} + {ms(t_conv)}); result write = the pixels into "
              "the render result inside a RenderEngine.render() with rect.foreach_set (the engine's way) against "
              "assigning an ndarray to rect; file write = Render Result save_render as PNG. Whole = "
              "bpy.ops.render.render() (with a frame change) after one warm-up. Each engine with its default "
              "antialiasing and with none (EEVEE at 1 sample).",
              ["engine", "draw", "readback", "result write", "file write (PNG)", "whole render()",
               "time vs GL_UNIVERSE default"], rows,
              f"defaults against defaults: GL_UNIVERSE is {r_wb:.1f}x faster than Workbench (goal >= 6x, aim 10x: "
              f"{verdict(r_wb, 6)}) and {r_ee:.1f}x faster than EEVEE at 1 sample (goal >= 20x, aim 30x: "
              f"{verdict(r_ee, 20)}); without antialiasing on either side {r_wb1:.1f}x Workbench "
              f"({verdict(r_wb1, 6)}) and {r_ee1:.1f}x EEVEE ({verdict(r_ee1, 20)}). rect.foreach_set writes the "
              f"result {t_as / max(t_fe, 1e-9):.0f}x faster than assigning the ndarray.")
    if plot:
        ax = rep.figure("bench_engine.png", "engine", "ms per frame")
        ax.bar(range(len(whole)), [v * 1000 for v in whole.values()])
        ax.set_xticks(range(len(whole)), [k.split(" (")[0] for k in whole], rotation=30, fontsize=6)
        ax.set_yscale("log")


# ----------------------------------------------------------------------------- draw_scene CPU, matrices

class _TimedBatch:
    """A batch whose draw() and draw_range() calls are timed (the bodies', the rings' annulus and the atmosphere
    shell's, the overlays' lines and markers, the sky's background sphere and stars): on llvmpipe the driver's
    work runs inside them, on the CPU, where a GPU would do it - the vertex work, and the wait for the queued
    draws before it when a new vertex buffer is drawn; the benchmark reports the routine's CPU cost without it."""
    spent = {"body": 0.0, "term": 0.0, "other": 0.0, "sky": 0.0}
    _wrapped = {}

    def __init__(self, batch, kind):
        self.batch, self.kind = batch, kind

    @classmethod
    def of(cls, batch, kind):
        """One wrapper per batch (the draw routine checks its cached batches by identity)."""
        if batch is None:
            return None
        hit = cls._wrapped.get(id(batch))
        if hit is None or hit[0] is not batch:
            hit = cls._wrapped[id(batch)] = (batch, cls(batch, kind))
        return hit[1]

    def draw(self, shader):
        t0 = time.perf_counter()
        self.batch.draw(shader)
        _TimedBatch.spent[self.kind] += time.perf_counter() - t0

    def draw_range(self, shader, **kwargs):
        t0 = time.perf_counter()
        self.batch.draw_range(shader, **kwargs)
        _TimedBatch.spent[self.kind] += time.perf_counter() - t0

    def __getattr__(self, name):
        return getattr(self.batch, name)


def bench_draw_cpu(rep, quick, plot):
    import gpu
    from gluniverse_addon.draw import batches, overlays, sky
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.draw.scene_draw import draw_scene
    real = {"body": batches.body_batch, "term": batches.term_batch, "geometry": overlays._overlay_geometry,
            "sphere": sky._sphere_batch, "stars": sky._star_batch, "markers": overlays._marker_batch}
    batches.body_batch = lambda shader, me: _TimedBatch.of(real["body"](shader, me), "body")
    # the rings' annulus and the atmosphere shell: 1k and 16k triangles
    batches.term_batch = lambda shader, key, make: _TimedBatch.of(real["term"](shader, key, make), "term")

    def timed_geometry(*args, **kwargs):         # the overlays' one batch of lines and markers
        projected, batch, layout = real["geometry"](*args, **kwargs)
        return projected, _TimedBatch.of(batch, "other"), layout

    def timed_stars(*args, **kwargs):            # 45k star quads at the default limiting magnitude
        batch, starts, moving = real["stars"](*args, **kwargs)
        return _TimedBatch.of(batch, "sky"), starts, _TimedBatch.of(moving, "sky")
    overlays._overlay_geometry = timed_geometry
    overlays._marker_batch = lambda shader: _TimedBatch.of(real["markers"](shader), "other")   # the markers' quads
    sky._sphere_batch = lambda *args, **kwargs: _TimedBatch.of(real["sphere"](*args, **kwargs), "sky")
    sky._star_batch = timed_stars
    try:
        _draw_cpu(rep, quick, draw_scene, build_scene, gpu)
    finally:
        batches.body_batch, batches.term_batch = real["body"], real["term"]
        overlays._overlay_geometry, overlays._marker_batch = real["geometry"], real["markers"]
        sky._sphere_batch, sky._star_batch = real["sphere"], real["stars"]


def _timed_draw(draw_scene, scene, dg, view, proj, frame):
    """(seconds less every timed draw, seconds inside the terms', overlays' and sky's draws) of one draw_scene
    call."""
    _TimedBatch.spent.update(body=0.0, term=0.0, other=0.0, sky=0.0)
    t0 = time.perf_counter()
    draw_scene(scene, dg, view, proj, frame=frame)
    t = time.perf_counter() - t0
    spent = _TimedBatch.spent
    return t - sum(spent.values()), spent["term"] + spent["other"] + spent["sky"]


def _machine_speed():
    """(ms for 100,000 NumPy adds of 3-vectors, ms for a 200,000-step Python loop), the least of 5: how fast
    this machine runs small-object Python right now (it moved by 1.6x during one session here)."""
    a = np.ones(3)
    adds, loops = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(100_000):
            a + a
        adds.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        total = 0
        for i in range(200_000):
            total += i * i
        loops.append(time.perf_counter() - t0)
    return min(adds) * 1000, min(loops) * 1000


def _draw_cpu(rep, quick, draw_scene, build_scene, gpu):
    from gluniverse_addon.draw.frame_state import WINDOW_FRAMES as window
    speed_before = _machine_speed()
    calls = 20 if quick else 100
    rounds = 1 if quick else 8                   # noise on a shared machine only adds time: the least median
    scenes = [(textures, label, opts) for textures in (True, False)
              for label, opts in (("compressed", {}), ("true, focus Sun", {"scale": "true"}),
                                  ("true, focus Earth", {"scale": "true", "focus": "Earth"}))]
    same_medians, new_medians, moving, terms, n_bodies = ({i: [] for i in range(len(scenes))} for _ in range(5))
    # Round by round over the scenes (each scene built again for its round): a slow spell of this machine,
    # seconds long, then spoils one round of several scenes, not every round of one.
    for r in range(rounds):
        for i, (textures, label, opts) in enumerate(scenes):
            # Frames to 450: every round's window of new frames lies inside the animation (past its end the
            # keys hold still and a frame would repeat the last one's positions).
            scene = build_scene("solar_system", textures=textures, frame_end=450, **opts)
            n_bodies[i] = sum(1 for ob in scene.objects if ob.type == "MESH")
            off = gpu.types.GPUOffScreen(16, 16, format="RGBA32F")      # 256 pixels: the GPU part is negligible
            with off.bind():
                fb = gpu.state.active_framebuffer_get()
                scene.frame_set(scene.frame_start)
                dg = scene.view_layers[0].depsgraph
                same = []
                for k in range(calls + 1):
                    frame = scene.frame_current
                    view, proj = _camera(scene, dg, 16, 16, frame)
                    t, t_terms = _timed_draw(draw_scene, scene, dg, view, proj, frame)
                    fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")
                    if k:
                        same.append(t)
                        terms[i].append(t_terms)
                fresh = []
                for k in range(2 * window):               # two whole windows of the per-frame ephemeris
                    frame = window * (scene.frame_start // window + 1 + 2 * (r % 3)) + k
                    scene.frame_set(frame)
                    dg = scene.view_layers[0].depsgraph
                    view, proj = _camera(scene, dg, 16, 16, frame)
                    fresh.append(_timed_draw(draw_scene, scene, dg, view, proj, frame)[0])
                    fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")
            off.free()
            same_medians[i].append(statistics.median(same) * 1000)
            new_medians[i].append(statistics.median(fresh) * 1000)
            moving[i] += fresh
    rows, cpu = [], {}
    for i, (textures, label, opts) in enumerate(scenes):
        a, b = min(same_medians[i]), min(new_medians[i])
        mean, worst = statistics.mean(moving[i]) * 1000, max(moving[i]) * 1000
        name = f"{label}, {'textures (default)' if textures else 'no textures'}"
        cpu[name] = max(a, b)
        spread = f" ({max(new_medians[i]):.2f})" if rounds > 1 else ""
        rows.append((name, n_bodies[i], f"{a:.2f}", f"{b:.2f}{spread}", f"{mean:.2f} (worst {worst:.1f})",
                     f"{statistics.median(terms[i]) * 1000:.2f}", "met" if max(a, b) <= 1.5 else "not met"))
    rep.headline["draw_cpu_ms"] = max(cpu.values())
    speed_after = _machine_speed()
    rep.table("draw_scene(): CPU cost per call",
              f"solar_system with its textures (the default: the catalogue sky is drawn) and without (the Stars "
              f"sphere's flat colour), draw_scene() into a 16 x 16 offscreen, timed until it returns, less the time "
              f"inside the draw calls of the bodies, of the rings' and the atmosphere's meshes, of the overlays' "
              f"lines and markers and of the sky's background sphere and stars (llvmpipe does the vertex work there, "
              f"on the CPU, where a GPU would, and the first draw of a new vertex buffer waits there for the draws "
              f"queued before it; the GPU is synchronised outside the timing; the terms', overlays' and sky's draws "
              f"are shown apart). {rounds} round(s) per scene, taken in turn over the scenes (a scene is built "
              f"again for each), each the median of {calls} calls on one frame (viewport redraws) and of {2 * window} calls each on a new frame (playback over two {window}-frame "
              f"windows of the per-frame ephemeris, a round's windows new to it, so the mean carries their share "
              f"of the windows' cost and the worst call is a window's first); the table gives the least of the "
              f"rounds' medians (in brackets the greatest): on this shared 2-core machine the same code's median "
              f"moves by up to 1.8x between runs, and noise only adds time. The machine's speed at the start and "
              f"the end of this section: 100,000 NumPy adds of 3-vectors {speed_before[0]:.0f} and "
              f"{speed_after[0]:.0f} ms, a 200,000-step Python loop {speed_before[1]:.1f} and {speed_after[1]:.1f} ms "
              f"(68 and 18 ms when it ran fastest, 2026-12-17). Goal: at most 1.5 ms per call in every scale "
              f"(medians).",
              ["scene", "bodies", "ms, same frame", "ms, new frame each call", "new frame: mean ms",
               "terms', overlays' and sky's draws (excluded), ms", "goal"], rows,
              f"worst median {max(cpu.values()):.2f} ms per call; a 60 Hz viewport has 16 ms per frame.")


def bench_matrices(rep, quick, plot):
    """pyglm (glm.dmat4) against NumPy for the draw routine's per-frame float64 4x4 work."""
    import glm
    rng = np.random.default_rng(3)
    n = 13
    worlds = []
    for _ in range(n):
        q = np.linalg.qr(rng.normal(size=(3, 3)))[0] * rng.uniform(0.5, 2.0, 3)
        m = np.eye(4)
        m[:3, :3] = q
        m[:3, 3] = rng.normal(size=3) * 1e3
        worlds.append(m)
    cam = np.eye(4)
    cam[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    cam[:3, 3] = (5.0, -40.0, 20.0)
    batch = np.stack(worlds)

    def numpy_loop():
        view = np.linalg.inv(cam)
        out = []
        for m in worlds:
            mv = view @ m
            out.append((mv, np.linalg.inv(mv[:3, :3]).T))
        return out

    def numpy_batched():
        view = np.linalg.inv(cam)
        mv = view[None] @ batch
        return mv, np.linalg.inv(mv[:, :3, :3]).transpose(0, 2, 1)

    g_worlds = [glm.dmat4(*m.T.ravel()) for m in worlds]          # glm is column-major
    g_cam = glm.dmat4(*cam.T.ravel())

    def pyglm():
        view = glm.inverse(g_cam)
        out = []
        for m in g_worlds:
            mv = view * m
            out.append((mv, glm.transpose(glm.inverse(glm.dmat3(mv)))))
        return out

    def pyglm_with_conversion():
        view = glm.inverse(glm.dmat4(*cam.T.ravel()))
        out = []
        for m in worlds:
            mv = view * glm.dmat4(*m.T.ravel())
            nm = glm.transpose(glm.inverse(glm.dmat3(mv)))
            out.append((np.array(mv, dtype=np.float64), np.array(nm, dtype=np.float64)))
        return out

    ref = numpy_loop()
    g = pyglm()
    err_mv = max(np.abs(np.array(a[0], dtype=np.float64) - b[0]).max() for a, b in zip(g, ref))
    err_n = max(np.abs(np.array(a[1], dtype=np.float64) - b[1]).max() for a, b in zip(g, ref))
    reps = 200 if quick else 2000
    timings = {}
    for label, fn in (("NumPy, per body (baseline)", numpy_loop), ("NumPy, batched (13, 4, 4)", numpy_batched),
                      ("pyglm dmat4, per body", pyglm),
                      ("pyglm dmat4, incl. conversion from/to NumPy", pyglm_with_conversion)):
        t = median_time(lambda: [fn() for _ in range(reps)], 3) / reps
        timings[label] = t
    base = timings["NumPy, per body (baseline)"]
    rows = [(k, f"{v * 1e6:.1f}", f"{base / v:.1f}x") for k, v in timings.items()]
    best = min(timings, key=timings.get)
    rep.headline["glm_speedup"] = base / timings["pyglm dmat4, per body"]
    rep.table("Per-frame matrices: pyglm against NumPy",
              f"The draw routine's float64 work for {n} bodies per frame: the camera inverse, view @ world per body, "
              "and the inverse-transpose of each model-view 3x3 (normal matrix). Agreement pyglm vs NumPy: "
              f"model-view {err_mv:.1e}, normal matrix {err_n:.1e} (max abs).",
              ["implementation", "us per frame", "speed vs NumPy per body"], rows,
              f"{best} is fastest; pyglm is {base / timings['pyglm dmat4, per body']:.1f}x NumPy per body on "
              "these 4x4 products and inverses (NumPy's per-call overhead dominates at this size); converting "
              "each matrix from and to NumPy gives part of that back, so the gain holds only where the matrices "
              "stay in glm between Blender's matrix_world and the uniform upload.")


# ----------------------------------------------------------------------------- render.py

def bench_render_cli(rep, quick, plot):
    """scripts/render.py --engine gl frames/s against the floor draw + readback + PNG encoding."""
    import importlib.util
    import subprocess
    import bpy
    from gluniverse_addon.draw import engine
    from gluniverse_addon.scene import build_scene
    spec = importlib.util.spec_from_file_location("glu_render_cli", ROOT / "scripts" / "render.py")
    cli = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cli)
    w, h = (640, 360) if quick else (1280, 720)
    scene = build_scene("heliocentric")
    dg = scene.view_layers[0].depsgraph
    engine.render_pixels(scene, dg, w, h)
    t_px = median_time(lambda: engine.render_pixels(scene, dg, w, h), 3 if quick else 7)
    px = engine.render_pixels(scene, dg, w, h)
    t_srgb = median_time(lambda: cli.linear_to_srgb8(px), 5)
    b8 = cli.linear_to_srgb8(px)
    t_png = median_time(lambda: cli.encode_png(b8), 5)
    floor = t_px + t_srgb + t_png
    short, long = (2, 8) if quick else (4, 40)
    walls = {}
    for n in (short, long):
        out = Path(tempfile.mkdtemp(prefix="glu-bench-render-"))
        cmd = [sys.executable, str(ROOT / "scripts" / "render.py"), "--preset", "heliocentric", "--engine", "gl",
               "--resolution", f"{w}x{h}", "--frames", f"1-{n}", "--out", str(out)]
        t0 = time.perf_counter()
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        walls[n] = time.perf_counter() - t0
        written = len(list(out.glob("frame_*.png")))
        shutil.rmtree(out, ignore_errors=True)
        if run.returncode != 0 or written != n:
            raise RuntimeError(f"render.py failed ({run.returncode}, {written} frames): {run.stderr[-2000:]}")
    per_frame = (walls[long] - walls[short]) / (long - short)
    ratio = per_frame / floor
    rep.headline.update(cli_fps=1 / per_frame, cli_ratio=ratio, cli_res=f"{w}x{h}")
    ms = lambda t: f"{t * 1000:.1f}"      # noqa: E731
    rep.table(f"render.py --engine gl: frames per second against the floor ({w} x {h})",
              f"heliocentric scene. Floor, measured in this process: render_pixels (draw + float readback) "
              f"{ms(t_px)} ms + linear -> sRGB 8-bit {ms(t_srgb)} ms + PNG encoding (render.py's encoder) "
              f"{ms(t_png)} ms. render.py per frame = (wall of {long} frames - wall of {short} frames) / "
              f"{long - short}, so start-up and the build cancel.",
              ["what", "ms per frame", "frames / s", "vs floor"],
              [("floor: draw + readback + sRGB + PNG", ms(floor), f"{1 / floor:.1f}", "1.00"),
               ("render.py --engine gl (as it is now)", ms(per_frame), f"{1 / per_frame:.1f}", f"{ratio:.2f}")],
              f"goal: within 1.5x of the floor ({'met' if ratio <= 1.5 else 'not met'}: {ratio:.2f}x); "
              "encoding and the atomic write can overlap the next frame's draw.")
    return bpy


# ----------------------------------------------------------------------------- report

def machine():
    import bpy
    import gpu
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"- Date: {datetime.date.today().isoformat()}\n- CPU: {cpu}, {os.cpu_count()} cores\n"
            f"- OpenGL: {gpu.platform.renderer_get()}, {gpu.platform.version_get()}\n"
            f"- Blender: {bpy.app.version_string} (bpy module), Python {platform.python_version()}, "
            f"NumPy {np.__version__}\n")


def readme_block(rep):
    h = rep.headline
    lines = [f"- GPU lighting vs float64 reference: worst error/tolerance {h['lighting_worst_ratio']:.3f}; "
             f"GPU path {h['lighting_speedup']:.1f}x the NumPy reference's samples/s.",
             f"- Kepler solver: worst {h['kepler_worst']:.1e} rad against 40-digit mpmath, up to e = 1 - 1e-9.",
             f"- Moon against DE421 (1900-2050): {h['moon_max_arcsec']:.1f} arcsec max.",
             f"- `solar_system`, {h['build_frames']:,} frames: built in {h['build_seconds']:.2f} s, "
             f"{h['build_speedup']:.0f}x faster than keyframe_insert on every frame; true scale (focus Earth) "
             f"{h['true_build_ratio']:.1f}x the compressed build time.",
             f"- Keys for {h['keys_frames']:,} frames: {h['keys_hermite']:,} Hermite key values against "
             f"{h['keys_linear']:,} LINEAR, worst position {h['keys_worst']:.2f} of the budget as Blender evaluates it.",
             f"- GL_UNIVERSE `render()` at {h['engine_res']} ({h['gl_samples']} antialiasing samples): "
             f"{h['gl_render_ms']:.0f} ms, {h['gl_vs_workbench']:.1f}x faster than Workbench and "
             f"{h['gl_vs_eevee']:.1f}x faster than EEVEE (1 sample); with no antialiasing on either side "
             f"{h['gl1_vs_workbench1']:.1f}x Workbench and {h['gl1_vs_eevee']:.1f}x EEVEE; "
             f"`draw_scene()` at most {h['draw_cpu_ms']:.2f} ms of CPU per call.",
             f"- `render.py --engine gl` at {h['cli_res']}: {h['cli_fps']:.1f} frames/s, {h['cli_ratio']:.2f}x the "
             "draw + readback + PNG floor.",
             f"- GL_UNIVERSE renders the heliocentric scene at {h['gl_fps']:.1f} frames/s ({h['render_res']})."]
    return "\n".join(lines) + "\n"


def update_readme(rep, readme):
    """Rewrite README's block between the bench markers (the only README edit the benchmark makes)."""
    text = readme.read_text()
    start, end = "<!-- bench:start -->", "<!-- bench:end -->"
    if start in text and end in text:
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        readme.write_text(f"{head}{start}\n{readme_block(rep)}{end}{tail}")


BENCHES = ("bench_lighting", "bench_kepler", "bench_positions", "bench_keys_per_orbit", "bench_keys_solar",
           "bench_build", "bench_tessellation", "bench_rendering", "bench_engine", "bench_draw_cpu",
           "bench_matrices", "bench_render_cli")


def _extra_benches():
    """Sections other modules contribute to the report (scripts/bench_phenomena.py): name -> function."""
    import importlib.util
    path = ROOT / "scripts" / "bench_phenomena.py"
    if not path.exists():
        return {}
    spec = importlib.util.spec_from_file_location("glu_bench_phenomena", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return {n: getattr(mod, n) for n in ("bench_shadows", "bench_sky", "bench_antialias", "bench_terms")
            if hasattr(mod, n)}


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="smaller sizes, fewer repetitions (a few minutes)")
    p.add_argument("--write-docs", action="store_true",
                   help="write docs/benchmarks.md and docs/bench_*.png; with a full run also README's numbers")
    p.add_argument("--out", type=Path, default=None,
                   help="where benchmarks.md and the plots go (default: docs/ with --write-docs, "
                        "else a new scratch directory)")
    p.add_argument("--no-readme", action="store_true", help="never rewrite the README's numbers block")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--only", default=None, help="comma list of benchmarks to run (names from BENCHES)")
    return p.parse_args(argv)


def output_plan(args):
    """(output directory, whether README's block is rewritten): docs/ and README only on request,
    README only from a full run."""
    if args.out is not None:
        out = args.out
    elif args.write_docs:
        out = ROOT / "docs"
    else:
        out = Path(tempfile.mkdtemp(prefix="gl-universe-bench-"))
    readme = args.write_docs and not args.quick and not args.no_readme and args.only is None
    return out, readme


def main(argv=None):
    args = parse_args(argv)
    out, readme = output_plan(args)
    import bpy  # noqa: F401
    import matplotlib
    matplotlib.use("Agg")
    from gluniverse_addon.draw import gpu_context
    gpu_context.ensure()
    rep = Report()
    t0 = time.perf_counter()
    extra = _extra_benches()
    names = BENCHES + tuple(extra) if args.only is None else tuple(args.only.split(","))
    for name in names:
        t = time.perf_counter()
        if name in extra:
            try:                          # another module's section: report its failure, keep the rest
                extra[name](rep, args.quick, not args.no_plots)
            except Exception as exc:      # noqa: BLE001
                rep.sections.append(f"## {name}\n\nnot measured: {type(exc).__name__}: {exc}\n")
        else:
            globals()[name](rep, args.quick, not args.no_plots)
        print(f"{name}: {time.perf_counter() - t:.1f} s", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    for name, fig in rep.plots:
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
    plots = "\n".join(f"![{n}]({n})" for n, _ in rep.plots)
    mode = "quick" if args.quick else "full"
    doc = (f"# Benchmarks: speed against error\n\nWritten by `python scripts/bench.py{' --quick' if args.quick else ''}"
           f"{' --write-docs' if args.write_docs else ''}` ({mode} run, {time.perf_counter() - t0:.0f} s). Ratios are "
           "against a baseline measured in the same run; times are medians. The machine is shared (2 cores, "
           "other work running), so absolute times move between runs; the ratios within one run are the result."
           f"\n\n{machine()}\n" + "\n".join(rep.sections) + f"\n## Plots\n\n{plots}\n")
    (out / "benchmarks.md").write_text(doc)
    if readme:
        update_readme(rep, ROOT / "README.md")
    print(f"wrote {out / 'benchmarks.md'}{' and README.md' if readme else ''} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
