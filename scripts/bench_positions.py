"""The position models against JPL DE421 (1900-2050): error and cost per position."""
from __future__ import annotations

import numpy as np

from benchkit import median_time


def bench_positions(rep, quick, plot):
    from glsl_reference import de421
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
