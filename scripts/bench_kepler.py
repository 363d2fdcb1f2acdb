"""Kepler solvers against 40-digit mpmath: error and cost per solve, in the typical regime and the e -> 1 corner."""
from __future__ import annotations

import numpy as np

from benchkit import median_time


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
