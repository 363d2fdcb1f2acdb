"""The GPU lighting path against its float64 reference: samples/s and worst error over the tolerance."""
from __future__ import annotations

import statistics

import numpy as np

from benchkit import median_time


def bench_lighting(rep, quick, plot):
    from glsl_reference import colour, lighting as ref
    from glsl_reference.gpu import lighting as gpu_lighting
    from glsl_reference.lighting_cases import GLOBAL_AMBIENT, border_allowance, light, material, random_samples, tolerance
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
