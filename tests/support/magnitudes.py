"""Reference phase curves: V(1, 1, alpha) - H in magnitudes, alpha in degrees.

The planets from Mallama & Hilton (2018), "Computing apparent planetary magnitudes for The
Astronomical Almanac", Astronomy and Computing 25, 10-24, as Skyfield's magnitudelib implements
them (pinned in requirements.txt); the Moon from Allen, Astrophysical Quantities (3rd ed., 1973,
p. 144): V = -12.73 + 0.026 |alpha| + 4e-9 alpha^4.  H is each formula's value at alpha = 0 (the
small-phase branch), so a curve starts at 0.  Saturn is its globe alone (M&H eqs. 11-12), Uranus
at sub-latitude 0 and Neptune in 2024 (eq. 16's clipped -7.00).
"""
import math

import numpy as np

from glsl_reference import photometry as ref
from gluniverse_addon.core import photometry

# The phase angles each reference covers, degrees, as fitted and tested here (Venus to 179 with its forward lobe, the
# Earth to 170 with its shell and glint, which give nearly all its light beyond 150).
RANGES_DEG = {"Mercury": (2.0, 170.0), "Venus": (2.0, 179.0), "Earth": (0.0, 170.0), "Moon": (0.0, 150.0),
              "Mars": (0.0, 120.0), "Jupiter": (0.0, 130.0), "Saturn": (0.0, 150.0), "Uranus": (0.0, 154.0),
              "Neptune": (0.0, 133.0)}
_H = {"Mercury": -0.613, "Venus": -4.384, "Earth": -3.99, "Mars": -1.601, "Jupiter": -9.395, "Saturn": -8.95,
      "Uranus": -7.110, "Neptune": -7.00, "Moon": 0.0}


def absolute(body, alpha_deg):
    """V(1, 1, alpha) of the reference (the Moon: Allen's law less its distance term)."""
    from skyfield import magnitudelib as ml
    a = np.asarray(alpha_deg, dtype=np.float64)
    if body == "Moon":
        return 0.026 * np.abs(a) + 4e-9 * a ** 4 + _H["Moon"]
    if body == "Saturn":
        return ml._saturn_magnitude(1.0, 1.0, a, 0.0, 0.0, rings=False)
    if body == "Uranus":
        return ml._uranus_magnitude(1.0, 1.0, a, 0.0, 0.0)
    if body == "Neptune":
        return ml._neptune_magnitude(1.0, 1.0, a, 2024.0)
    fn = {"Mercury": ml._mercury_magnitude, "Venus": ml._venus_magnitude, "Earth": ml._earth_magnitude,
          "Mars": ml._mars_magnitude, "Jupiter": ml._jupiter_magnitude}[body]
    return fn(1.0, 1.0, a)


def phase_curve(body, alpha_deg):
    return absolute(body, alpha_deg) - _H[body]


def h_magnitude(body):
    """H of the reference (the Moon: Allen's -12.73 at 384,400 km moved to 1 AU)."""
    if body == "Moon":
        return -12.73 - 5.0 * np.log10(384_400.0 / 149_597_870.7)
    return _H[body]


RADIUS_KM = {"Mercury": 2440.53, "Venus": 6051.8, "Earth": 6371.0, "Moon": 1737.4, "Mars": 3389.5, "Jupiter": 69911.0,
             "Saturn": 58232.0, "Uranus": 25362.0, "Neptune": 24622.0}     # NSSDC volumetric mean radii


def model(name, alpha_deg):
    """-2.5 log10 of the law's disc-integrated flux at 1 AU from the Sun and the observer (plus a constant:
    the Sun's magnitude), from the reference's quadrature of the law with the core's coefficients, plus the
    Earth's atmosphere shell (its measured disc-integrated I/F)."""
    law = photometry.law(name)
    scale = law.surface_albedo / law.full_disc

    def surface(mu0, mu, a):
        return ref.reflectance(mu0, mu, a, scale=scale, L=law.lommel_seeliger, k=law.minnaert_k,
                               coefficients=law.phase_mag, alpha_max=math.radians(law.alpha_max_deg),
                               forward_g=law.forward_g, forward_weight=law.forward_weight)
    out = []
    for a in np.radians(alpha_deg):
        q = ref.disc_integral(lambda mu0, mu: surface(mu0, mu, a), a)
        if law.added_disc:
            q += np.interp(math.degrees(a), np.arange(0.0, 181.0, 10.0), law.added_disc)
        out.append(-2.5 * math.log10(q * (RADIUS_KM[name] / photometry.AU_KM) ** 2))
    return np.array(out)
