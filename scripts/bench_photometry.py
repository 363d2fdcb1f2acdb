"""Disc-integrated brightness of every body against its reference curve: the GL frames (each body alone,
true scale, 128 x 128 px, four spins averaged; Venus toward inferior conjunction, 165-179 deg, from a 384-segment
mesh at 1024 x 1024 px, its crescent thinner than the 96-segment limb; the Earth at 160-170 deg at 512 x 512 px)
and the float64 quadrature of its law,
one constant for all (the GL frames': that of the 128 px views);
writes docs/bench_photometry.png and prints the markdown table of docs/benchmarks.md's photometry section.
Run: .venv/bin/python scripts/bench_photometry.py"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

PHASES_DEG = (2.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0)
VENUS_CONJUNCTION_DEG = (165.0, 170.0, 175.0, 177.0, 179.0)
EARTH_CRESCENT_DEG = (160.0, 165.0, 170.0)


def main():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from gluniverse_addon.core import photometry
    from support import magnitudes
    from support import photometry_frames as pf
    gl = pf.residuals(pf.build(), PHASES_DEG)
    c_gl = np.mean(list(gl.values()))
    gl.update(pf.residuals(pf.build(segments=384), VENUS_CONJUNCTION_DEG, bodies=("Venus",), size=1024))
    gl.update(pf.residuals(pf.build(), EARTH_CRESCENT_DEG, bodies=("Earth",), size=512))
    quad = {}
    for name, (lo, hi) in magnitudes.RANGES_DEG.items():
        a = np.linspace(lo, hi, 90)
        quad[name] = (a, magnitudes.model(name, a) - magnitudes.absolute(name, a)
                      - (magnitudes.h_magnitude(name) - magnitudes._H[name]))
    c_q = np.mean(np.concatenate([r for _, r in quad.values()]))
    fig, axes = plt.subplots(3, 3, figsize=(11, 8), sharex=True, sharey=True)
    rows = []
    for ax, name in zip(axes.ravel(), magnitudes.RANGES_DEG):
        a, r = quad[name]
        ax.plot(a, r - c_q, "-", color="tab:blue", label="quadrature of the law")
        ga = [k[1] for k in gl if k[0] == name]
        gr = np.array([gl[(name, x)] - c_gl for x in ga])
        ax.plot(ga, gr, "o", color="tab:red", label="GL frames")
        ax.axhline(0, color="grey", lw=0.5)
        ax.set_title(name)
        ax.set_ylim(-0.4, 0.4)
        law = photometry.law(name)
        dq = r - c_q
        rows.append(f"| {name} | {law.geometric_albedo} | L {law.lommel_seeliger:g}, k {law.minnaert_k:g} | "
                    f"{a[0]:g}-{a[-1]:g} | {np.sqrt(np.mean(dq ** 2)):.3f} / {np.abs(dq).max():.3f} | "
                    f"{np.sqrt(np.mean(gr ** 2)):.3f} / {np.abs(gr).max():.3f} |")
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("phase angle (deg)")
    for ax in axes[:, 0]:
        ax.set_ylabel("model - reference (mag)")
    fig.suptitle("Disc-integrated V against Mallama & Hilton 2018 (Allen 1973 for the Moon), one constant for all")
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "bench_photometry.png", dpi=90)
    v = np.array(list(gl.values())) - c_gl
    q = np.concatenate([r for _, r in quad.values()]) - c_q
    print("| body | p | disk function | phases (deg) | quadrature RMS / worst (mag) | GL frames RMS / worst (mag) |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rows))
    print(f"| all | | | | {np.sqrt(np.mean(q ** 2)):.3f} / {np.abs(q).max():.3f} (constant {c_q:.3f}) | "
          f"{np.sqrt(np.mean(v ** 2)):.3f} / {np.abs(v).max():.3f} |")


if __name__ == "__main__":
    main()
