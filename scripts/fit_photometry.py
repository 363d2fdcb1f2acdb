"""Fit each body's phase function f(alpha) to its reference curve and print the bodies.toml lines.

The law is glsl_reference.photometry's: I/F = A f(alpha) D(mu0, mu).  Its disc integral is
A f(alpha) J(alpha), so f = Phi_ref(alpha) J(0) / J(alpha) with Phi_ref the reference's phase curve
(Mallama & Hilton 2018 through Skyfield's magnitudelib, Allen 1973 for the Moon); -2.5 log10 f is
fitted by least squares with a polynomial sum_{i=1..8} c_i x^i, x = alpha / pi (f(0) = 1), over the
reference's range.  Run: .venv/bin/python scripts/fit_photometry.py [--write]  (--write puts
alpha_max_deg and phase_mag into gluniverse_addon/core/bodies.toml).
"""
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from glsl_reference import photometry as ref  # noqa: E402
from gluniverse_addon.core import photometry  # noqa: E402
from support import magnitudes  # noqa: E402

DEGREE = photometry.PHASE_TERMS


def fit(body):
    law = photometry.law(body)
    lo, hi = magnitudes.RANGES_DEG[body]
    a = np.linspace(lo, hi, 400)
    disk = lambda mu0, mu: ref.disk(mu0, mu, law.lommel_seeliger, law.minnaert_k)  # noqa: E731
    j = np.array([ref.disc_integral(disk, np.radians(x)) for x in a])
    target = magnitudes.phase_curve(body, a) + 2.5 * np.log10(j / ref.disc_integral(disk, 0.0))
    x = np.radians(a) / np.pi
    basis = np.stack([x ** i for i in range(1, DEGREE + 1)], axis=1)
    c = np.linalg.lstsq(basis, target, rcond=None)[0]
    res = basis @ c - target
    return c, float(np.sqrt(np.mean(res ** 2))), float(np.abs(res).max())


def main():
    toml = Path(photometry.bodies.DATA_FILE)
    text = toml.read_text()
    for body in magnitudes.RANGES_DEG:
        c, rms, worst = fit(body)
        lines = (f"alpha_max_deg = {magnitudes.RANGES_DEG[body][1]}\n"
                 "phase_mag = [" + ", ".join(f"{v:.7e}" for v in c) + "]\n")
        print(f"# {body}: fit rms {rms:.4f} mag, worst {worst:.4f} mag\n{lines}", end="")
        text = re.sub(rf"(\[{body}\.photometry\]\n(?:(?!alpha_max_deg)[^\n]*\n)*)alpha_max_deg = [^\n]*\n"
                      r"phase_mag = [^\n]*\n",
                      lambda m: m.group(1) + lines, text)
    if "--write" in sys.argv:
        toml.write_text(text)


if __name__ == "__main__":
    main()
