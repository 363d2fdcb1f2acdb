"""Fit the rings' physical phase law to Mallama & Hilton (2018) eq. 10 (Saturn with its rings).

The law is core/rings.py's: the single-scattering layer's I/F with the published optical depths and
albedos, Dones et al. (1993)'s power-law particle phase function times Hapke's shadow-hiding surge
1 + B0 / (1 + tan(alpha / 2) / h), the albedos times a scale s.  GL frames (tests/support/photometry_frames.py:
Saturn and its rings alone at four oppositions' dates, 0.3 to 5.5 deg of phase) give each view's flux without
the rings' light (s -> 0: the globe, the rings' shadow on it and the part they hide) and the rings' own
light at s = 1, B0 = 0; the rings' light is linear in s (1 + B0 ...) at one phase angle per frame, so
B0 and h are fitted (grid, least squares in magnitudes) against eq. 10 at s = --albedo-scale (default the
core's, 1: the published albedos), with the exposure constant of the other bodies' frames (--constant: the
mean residual tests/test_photometry_frames.py prints). Run: .venv/bin/python scripts/fit_rings.py --constant C
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from gluniverse_addon.core import rings  # noqa: E402
from support import photometry_frames as pf  # noqa: E402


def measure():
    """(rows of date, alpha, sun and eye latitudes; the flux without the rings' light; the rings' own light at
    s = 1, B0 = 0), fluxes linear (10^(-0.4 m))."""
    saved = rings.PHYSICAL_ALBEDO_SCALE, rings.SURGE_AMPLITUDE
    try:
        rings.SURGE_AMPLITUDE = 0.0
        rings.PHYSICAL_ALBEDO_SCALE = 1e-30
        dark = pf.saturn_ring_fluxes()
        rings.PHYSICAL_ALBEDO_SCALE = 1.0
        lit = pf.saturn_ring_fluxes()
    finally:
        rings.PHYSICAL_ALBEDO_SCALE, rings.SURGE_AMPLITUDE = saved
    globe = np.array([10 ** (-0.4 * r[-1]) for r in dark])
    ring = np.array([10 ** (-0.4 * r[-1]) for r in lit]) - globe
    return [r[:4] for r in dark], globe, ring


def fit(views, globe, ring, constant, albedo_scale=1.0):
    """(rms, B0, h) of the least-squares fit in magnitudes at the albedo scale given, and the residuals."""
    ref = np.array([pf.saturn_ring_reference(s, e, a) for _, a, s, e in views]) + constant
    alpha = np.radians([v[1] for v in views])

    def residuals(b0, h):
        return -2.5 * np.log10(globe + albedo_scale * ring * (1.0 + b0 / (1.0 + np.tan(alpha / 2) / h))) - ref

    best = min((float(np.sqrt(np.mean(residuals(b0, h) ** 2))), b0, h)
               for h in np.geomspace(1e-3, 0.1, 201) for b0 in np.linspace(0.0, 1.5, 301))
    return best, residuals(*best[1:])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--constant", type=float, required=True,
                        help="the other bodies' exposure constant (GL flux magnitude - reference, mean)")
    parser.add_argument("--albedo-scale", type=float, default=rings.PHYSICAL_ALBEDO_SCALE)
    args = parser.parse_args()
    import bpy  # noqa: F401
    from gluniverse_addon.draw import gpu_context
    gpu_context.ensure()
    views, globe, ring = measure()
    for v, g, r in zip(views, globe, ring):
        print(v, f"globe {-2.5 * math.log10(g):.3f} rings/globe {r / g:.3f}")
    (rms, b0, h), res = fit(views, globe, ring, args.constant, args.albedo_scale)
    print(f"SURGE_AMPLITUDE = {b0:.3f}\nSURGE_WIDTH = {h:.4f}\nrms {rms:.4f}")
    print("residuals", np.round(res, 3))


if __name__ == "__main__":
    main()
