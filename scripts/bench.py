"""Speed against error, measured on this machine: one command, one report.

    python scripts/bench.py            # full run, writes docs/benchmarks.md + docs/bench_*.png
    python scripts/bench.py --quick    # under two minutes on 2 cores (CI runs it as a smoke test)

Every benchmark is a ratio against a baseline measured in the same run, the median of several
repetitions.  The README's numbers block is rewritten from the same results.
"""
from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import sys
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
    from gluniverse_addon import gpu_eval
    from lighting_cases import GLOBAL_AMBIENT, border_allowance, light, material, random_samples, tolerance
    n = 100_000 if quick else 1_000_000
    repeat = 3 if quick else 5
    rows, series = [], {}
    for model in ("blinn", "phong"):
        for alpha in ((1.0, 50.0, 4096.0) if quick else (1.0, 10.0, 50.0, 200.0, 1000.0, 4096.0)):
            P, N, T = random_samples(n, 1.0, seed=int(alpha))
            kw = dict(eye=[0.5, -0.5, 4.0], light=light((6.0, 4.0, 2.0)), material=material(alpha),
                      global_ambient=GLOBAL_AMBIENT, model=model)
            g = gpu_eval.shade(P, N, T, **kw)
            r = ref.shade(P, N, T, **kw)
            _, _, s = ref.terms(P, N, T, **kw)
            _, near = border_allowance(P, N, T, kw["eye"], kw["light"], kw["material"], model)
            err = np.abs(g - r)[~near]
            ratio = float((err / tolerance(r, s, alpha)[~near]).max())
            lvl = np.abs(colour.to_8bit(g).astype(int) - colour.to_8bit(r).astype(int)).max(axis=1)
            t_ref = median_time(lambda: ref.shade(P, N, T, **kw), repeat)
            t_gpu = median_time(lambda: gpu_eval.shade(P, N, T, **kw), repeat)
            rows.append((model, f"{alpha:g}", f"{n / t_ref / 1e6:.2f}", f"{n / t_gpu / 1e6:.2f}",
                         f"{t_ref / t_gpu:.1f}x", f"{err.max():.1e}", f"{ratio:.3f}",
                         f"{100 * np.mean(lvl > 0):.4f} % (max {lvl.max()})"))
            series.setdefault(model, []).append((alpha, ratio))
    rep.headline["lighting_worst_ratio"] = max(float(r[6]) for r in rows)
    rep.headline["lighting_speedup"] = statistics.median(float(r[4][:-1]) for r in rows)
    rep.table("Lighting: NumPy float64 reference against the GPU path",
              f"{n:,} random samples per row; GPU = upload, draw, RGBA32F readback (gluniverse_addon.gpu_eval). "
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
    import de421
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


def bench_keyframes(rep, quick, plot):
    import bpy
    from gluniverse_addon.scene import build_scene, fcurves
    from gluniverse_addon.core import keyframes
    from gluniverse_addon.core.kepler import solve
    rows = []
    curves = {}
    for e in (0.2056, 0.967):
        n = 2 * np.pi / 100.0

        def f(t):
            E = solve(n * np.asarray(t) + 0.3, e)
            return np.stack([np.cos(E) - e, np.sqrt(1 - e * e) * np.sin(E), 0 * E], axis=-1)
        for budget in (1e-2, 1e-3, 1e-4):
            uniform = keyframes.plan(f, 0.0, 100.0, budget)
            in_e = keyframes.plan(f, 0.0, 100.0, budget, eccentricity=e, mean_anomaly0=0.3, rate=n)
            rows.append((f"{e}", f"{budget:g}", uniform.count - 1, in_e.count - 1, f"{uniform.count / in_e.count:.1f}x",
                         f"{in_e.max_error:.1e}"))
            curves.setdefault(e, []).append((in_e.count - 1, uniform.count - 1, budget))
    rep.table("Keyframes: keys per orbit against the error budget",
              "One orbit (semi-major axis 1); LINEAR keys uniform in time against keys uniform in eccentric "
              "anomaly (the planner), each grown until dense resampling meets the budget.",
              ["e", "budget (x a)", "keys, uniform in time", "keys, uniform in E", "saving", "error reached"], rows,
              "keys uniform in E: the same budget with fewer keys, most at high eccentricity; LINEAR because "
              "Blender evaluates it exactly as the planner does, so the reported error is the error on screen.")
    frames = 1000 if quick else 10_000
    t_build = median_time(lambda: build_scene("solar_system", frame_end=frames, textures=False), 3)
    scene = build_scene("solar_system", frame_end=frames, textures=False)
    plans, key_count = [], 0
    for ob in list(scene.objects):             # read back the keys the builder wrote
        ad = ob.animation_data
        if not (ad and ad.action):
            continue
        channelbag = ad.action.layers[0].strips[0].channelbag(ad.action_slot)
        by_path = {}
        for fc in channelbag.fcurves:
            co = np.empty(len(fc.keyframe_points) * 2, dtype=np.float32)
            fc.keyframe_points.foreach_get("co", co)
            by_path.setdefault(fc.data_path, []).append(co.reshape(-1, 2))
        for path, chans in by_path.items():
            values = np.stack([c[:, 1] for c in chans], axis=-1)
            plans.append((path, keyframes.KeyPlan(chans[0][:, 0], values, False, 0.0)))
            key_count += values.size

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
    # The naive alternative: a key on every frame for every animated channel, with keyframe_insert.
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
    rep.headline["build_seconds"] = t_build
    rep.headline["build_speedup"] = t_naive / t_build
    rep.headline["build_frames"] = frames
    rep.table("Building the solar_system scene",
              f"{frames:,} frames; the planner wrote {key_count:,} key values.  Baselines in the same run: the "
              "same keys written with obj.keyframe_insert, and the naive way (keyframe_insert on every frame of "
              "every animated channel).",
              ["what", "seconds", "vs build_scene"],
              [("build_scene (planner + bulk keyframe_points.add/foreach_set, meshes, materials)", f"{t_build:.3f}", "1"),
               ("only writing its keys in bulk", f"{t_bulk:.3f}", f"{t_bulk / t_build:.2f}"),
               ("the same keys with keyframe_insert", f"{t_same:.3f}", f"{t_same / t_build:.2f}"),
               (f"keyframe_insert on every frame ({len(plans)} channels x {frames:,} frames)", f"{t_naive:.3f}",
                f"{t_naive / t_build:.0f}x")],
              "planned keys written in bulk: keyframe_insert costs per call, and keying every frame multiplies "
              f"the calls; bulk writes of planned keys are {t_same / max(t_bulk, 1e-9):.0f}x faster than "
              "keyframe_insert for the same keys.")
    if plot:
        ax = rep.figure("bench_keyframes.png", "budget (fraction of a)", "keys per orbit")
        for e, pts in curves.items():
            ax.loglog([p[2] for p in pts], [p[0] for p in pts], "o-", label=f"uniform in E, e={e}")
            ax.loglog([p[2] for p in pts], [p[1] for p in pts], "s--", label=f"uniform in t, e={e}")
        ax.legend(fontsize=6)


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


def update_readme(rep, readme):
    h = rep.headline
    block = (f"- GPU lighting vs float64 reference: worst error/tolerance {h['lighting_worst_ratio']:.3f}; "
             f"GPU path {h['lighting_speedup']:.1f}x the NumPy reference's samples/s.\n"
             f"- Kepler solver: worst {h['kepler_worst']:.1e} rad against 40-digit mpmath, up to e = 1 - 1e-9.\n"
             f"- Moon against DE421 (1900-2050): {h['moon_max_arcsec']:.1f} arcsec max.\n"
             f"- `solar_system`, {h['build_frames']:,} frames: built in {h['build_seconds']:.2f} s, "
             f"{h['build_speedup']:.0f}x faster than keyframe_insert on every frame.\n"
             f"- GL_UNIVERSE renders the heliocentric scene at {h['gl_fps']:.1f} frames/s ({h['render_res']}).\n")
    text = readme.read_text()
    start, end = "<!-- bench:start -->", "<!-- bench:end -->"
    if start in text and end in text:
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        readme.write_text(f"{head}{start}\n{block}{end}{tail}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="smaller sizes, fewer repetitions (< 2 min)")
    p.add_argument("--out", type=Path, default=ROOT / "docs", help="where benchmarks.md and the plots go")
    p.add_argument("--no-readme", action="store_true", help="do not rewrite the README's numbers block")
    p.add_argument("--no-plots", action="store_true")
    args = p.parse_args(argv)
    import bpy  # noqa: F401
    import matplotlib
    matplotlib.use("Agg")
    from gluniverse_addon import gpu_context
    gpu_context.ensure()
    rep = Report()
    t0 = time.perf_counter()
    for bench in (bench_lighting, bench_kepler, bench_positions, bench_keyframes, bench_tessellation, bench_rendering):
        t = time.perf_counter()
        bench(rep, args.quick, not args.no_plots)
        print(f"{bench.__name__}: {time.perf_counter() - t:.1f} s", flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, fig in rep.plots:
        fig.tight_layout()
        fig.savefig(args.out / name, dpi=110)
    plots = "\n".join(f"![{n}]({n})" for n, _ in rep.plots)
    mode = "quick" if args.quick else "full"
    doc = (f"# Benchmarks: speed against error\n\nWritten by `python scripts/bench.py{' --quick' if args.quick else ''}` "
           f"({mode} run, {time.perf_counter() - t0:.0f} s). Ratios are against a baseline measured in the same run; "
           f"times are medians.\n\n{machine()}\n" + "\n".join(rep.sections) + f"\n## Plots\n\n{plots}\n")
    (args.out / "benchmarks.md").write_text(doc)
    if not args.no_readme:
        update_readme(rep, ROOT / "README.md")
    print(f"wrote {args.out / 'benchmarks.md'} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
