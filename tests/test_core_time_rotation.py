"""Time scales, IAU orientation, and body-data validation, against hand-checked values."""
import copy
import math
import tomllib

import numpy as np
import pytest

from gluniverse_addon.core import bodies, rotation, timescale
from gluniverse_addon.core.frames import OBLIQUITY_J2000


@pytest.mark.parametrize("text, jd", [
    ("2000-01-01T12:00:00Z", 2451545.0),          # J2000 (as UTC)
    ("1999-01-01T00:00:00Z", 2451179.5),          # Meeus example 7.a-style calendar check
    ("1957-10-04T19:26:24Z", 2436116.31),         # Sputnik launch, Meeus example 7.a
    ("2024-04-08T18:00:00+02:00", 2460409.1666666665),
    ("-4712-01-01T12:00:00Z", 38.0),               # proleptic Gregorian: JD 0 is -4713-11-24
])
def test_calendar(text, jd):
    assert timescale.parse_utc(text) == pytest.approx(jd, abs=1e-6)


def test_round_trip_and_no_float32():
    for text in ["2024-04-08T18:17:23.250Z", "1900-01-01T00:00:00.000Z", "-2999-03-01T06:00:00.000Z"]:
        jd = timescale.iso_to_jd_tdb(text)
        assert isinstance(jd, float)
        assert timescale.jd_tdb_to_iso(jd) == text


@pytest.mark.parametrize("year, dt, tol", [(1900, -2.79, 1.0), (1950, 29.07, 0.5), (1700, 8.8, 2.0),
                                           (0, 10583.6, 10.0), (-500, 17190, 50.0)])
def test_delta_t_against_espenak_meeus(year, dt, tol):
    """Espenak & Meeus (2006), NASA/TP-2006-214141, table 1 and the polynomials' stated values."""
    assert timescale.delta_t(year) == pytest.approx(dt, abs=tol)


@pytest.mark.parametrize("year, dt", [(1998.0, 62.966), (2003.0, 64.473), (2012.0, 66.603), (2017.0, 68.593),
                                      (2019.0, 69.220)])
def test_delta_t_between_the_tables_nodes(year, dt):
    """USNO's annual Delta-T (Jan 1 values from the IERS Rapid Service, maia.usno.navy.mil deltat.data),
    at dates between the code's 5-year nodes: the linear interpolation stays within 0.4 s (measured worst
    0.36 s at 1998.0), which turns the Earth by 0.17 km at the equator and moves the Moon by 0.2"."""
    assert timescale.delta_t(year) == pytest.approx(dt, abs=0.4)


def test_tdb_offset_at_j2000():
    jd = timescale.utc_to_tdb(2451545.0)
    assert (jd - 2451545.0) * 86400 == pytest.approx(63.83 + 0.0, abs=0.1)


@pytest.mark.parametrize("text, field", [("2024-13-01", "month"), ("2024-02-30", "day"),
                                         ("yesterday", "ISO 8601"), ("2024-01-01T25:00", "time")])
def test_bad_dates(text, field):
    with pytest.raises(ValueError, match=field):
        timescale.parse_utc(text)


def test_earth_pole_is_the_celestial_pole():
    z = rotation.orientation("Earth", 2451545.0)[:, 2]
    np.testing.assert_allclose(z, [0, math.sin(OBLIQUITY_J2000), math.cos(OBLIQUITY_J2000)], atol=1e-12)


def test_earth_prime_meridian_follows_sidereal_time():
    """Greenwich's right ascension is the Greenwich sidereal time (IAU 1982 GMST)."""
    for jd_ut in [2451545.0, 2455197.5, 2460000.25]:
        jd_tdb = timescale.utc_to_tdb(jd_ut)
        x_ecl = rotation.orientation("Earth", jd_tdb)[:, 0]
        c, s = math.cos(OBLIQUITY_J2000), math.sin(OBLIQUITY_J2000)
        x_eq = np.array([x_ecl[0], c * x_ecl[1] - s * x_ecl[2], s * x_ecl[1] + c * x_ecl[2]])
        ra = math.degrees(math.atan2(x_eq[1], x_eq[0])) % 360
        T = (jd_ut - 2451545.0) / 36525
        gmst = (280.46061837 + 360.98564736629 * (jd_ut - 2451545.0) + 0.000387933 * T * T) % 360
        assert abs((ra - gmst + 180) % 360 - 180) < 0.5   # precession since J2000 stays below 0.4 deg


# NASA NSSDC fact sheets: sidereal rotation period (hours, negative = retrograde), obliquity (deg).
# Neptune: Karkoschka (2011) 15.9663 h, the period the IAU adopted in 2015 (the fact sheet
# still quotes Voyager's 16.11 h radio period).  Pluto: obliquity 119.59 deg to its orbit (New
# Horizons-era value; NSSDC lists 122.53 to the ecliptic).  The IAU 2015 pole is the positive
# (right-hand) pole, so its W rate is positive while the fact sheet counts it retrograde.
FACT_SHEET = {"Mercury": (1407.6, 0.034), "Venus": (-5832.6, 177.4), "Earth": (23.9345, 23.44),
              "Mars": (24.6229, 25.19), "Jupiter": (9.9250, 3.13), "Saturn": (10.656, 26.73),
              "Uranus": (-17.24, 97.77), "Neptune": (15.9663, 28.32), "Pluto": (-153.2928, 119.59),
              "Moon": (655.720, 6.68)}


@pytest.mark.parametrize("body", sorted(FACT_SHEET))
def test_period_and_obliquity_match_fact_sheets(body):
    from gluniverse_addon.core import ephemeris
    hours, obliquity = FACT_SHEET[body]
    period = rotation.sidereal_period_days(body) * 24
    if body == "Pluto":
        period = -period
    assert period == pytest.approx(hours, rel=2e-3)
    jd = np.linspace(2451545.0 - 400, 2451545.0 + 400, 801)
    center = "earth" if body == "Moon" else "sun"
    p = ephemeris.position(body, jd, center=center)
    normal = np.cross(p[:-1], p[1:]).mean(axis=0)
    normal /= np.linalg.norm(normal)
    pole = rotation.orientation(body, 2451545.0)[:, 2]
    measured = math.degrees(math.acos(np.clip(pole @ normal, -1, 1)))
    if body in ("Venus", "Uranus", "Pluto"):
        # IAU poles follow the right-hand rule's positive pole; fact sheets quote the north pole.
        measured = min(measured, 180 - measured) if obliquity < 90 else measured
        assert min(abs(measured - obliquity), abs(180 - measured - obliquity)) < 1.0
    else:
        assert measured == pytest.approx(obliquity, abs=1.0 if body == "Moon" else 0.5)


def test_axes_are_orthonormal_and_right_handed():
    for body in bodies.BODY_NAMES:
        R = rotation.orientation(body, 2460000.5)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)


def _raw():
    with bodies.DATA_FILE.open("rb") as f:
        return tomllib.load(f)


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["Mars"].update(radius_equatorial_km=-5.0), "Mars.radius_equatorial_km"),
    (lambda d: d["Earth"]["material"].update(shininess=1e9), "Earth.material.shininess"),
    (lambda d: d["Venus"]["orbit"]["t1"].__setitem__(1, 1.2), r"Venus.orbit.t1\[1\]"),
    (lambda d: d["Moon"]["rotation"].update(dec0=float("nan")), "Moon.rotation.dec0"),
    (lambda d: d["Jupiter"].update(texture=""), "Jupiter.texture"),
    (lambda d: d.update(Vulcan={}), "Vulcan: unknown body"),
    (lambda d: d["Saturn"]["material"].update(diffuse=[1, 1]), "Saturn.material.diffuse"),
])
def test_body_data_errors_name_body_and_field(edit, message):
    data = copy.deepcopy(_raw())
    edit(data)
    with pytest.raises(bodies.BodyDataError, match=message):
        bodies.parse(data)


def test_every_body_loads():
    assert set(bodies.load()) == set(bodies.BODY_NAMES)
