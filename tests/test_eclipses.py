"""Eclipses against NASA's published predictions (F. Espenak, NASA/GSFC).

Sources (values as published; TD = TT):
- Total solar eclipse 2024 Apr 08: eclipse.gsfc.nasa.gov/SEbeselm/SEbeselm2001/SE2024Apr08Tbeselm.html
  and SEgoogle/SEgoogle2001/SE2024Apr08Tgoogle.html: greatest eclipse 18:18:29 TD
  (JD 2460409.262835), 25 deg 17.2' N, 104 deg 08.3' W, gamma 0.3431, magnitude 1.0566,
  path width 197.5 km, duration 4m28s.  Catalogue row: "Five Millennium Canon of Solar Eclipses"
  (Espenak & Meeus, NASA/TP-2006-214141), no. 09561.
- Annular solar eclipse 2023 Oct 14: .../SE2023Oct14Abeselm.html: greatest eclipse 18:00:41 TD
  (JD 2460232.250462), 11 deg 22.2' N, 83 deg 06.1' W, gamma 0.3753, magnitude 0.9520 (ratio of
  the apparent diameters), path width 187 km, duration 5m17s.
- Total lunar eclipse 2025 Mar 14: eclipse.gsfc.nasa.gov/LEplot/LEplot2001/LE2025Mar14T.pdf and
  science.nasa.gov "What you need to know about the March 2025 total lunar eclipse": partial
  (umbral) eclipse begins U1 05:09 UT, totality 06:26-07:31 UT, greatest 06:58:43 UT.
NASA enlarges the Earth's umbra by ~2 % for the atmosphere (Danjon); ours is geometric, so
the lunar checks use instants where the margin is many minutes.
"""
import numpy as np
import pytest

from gluniverse_addon.core import shadows, timescale

DE421, COMPACT = "de421", "kepler_rates"
ECL_2024 = dict(jd=2460409.262835, lat=25 + 17.2 / 60, lon=-(104 + 8.3 / 60), width=197.5, gamma=0.3431)
ECL_2023 = dict(jd=2460232.250462, lat=11 + 22.2 / 60, lon=-(83 + 6.1 / 60), width=187.0, gamma=0.3753,
                magnitude=0.9520)
EARTH_RADIUS = 6378.137


def local_grid(lat0, lon0, half=160.0, step=2.0):
    """(east km, north km, lat, lon) of a square grid on the ellipsoid around (lat0, lon0)."""
    a, c = 6378.1366, 6356.7519
    e2 = 1 - (c / a) ** 2
    phi = np.radians(lat0)
    m = a * (1 - e2) / (1 - e2 * np.sin(phi) ** 2) ** 1.5
    n = a / np.sqrt(1 - e2 * np.sin(phi) ** 2)
    x = np.arange(-half, half + step / 2, step)
    east, north = np.meshgrid(x, x)
    return east, north, lat0 + np.degrees(north / m), lon0 + np.degrees(east / (n * np.cos(phi)))


def central_region(ecl, model, jd=None, annular=False):
    """(east, north) km of the umbra (sunlight == 0) or of the annular zone (Moon inside the Sun)."""
    east, north, lat, lon = local_grid(ecl["lat"], ecl["lon"])
    jd = ecl["jd"] if jd is None else jd
    if annular:
        R, r, d = shadows.discs("Earth", lat, lon, jd, "Moon", model=model)
        inside = d <= R - r
    else:
        inside = shadows.sunlight("Earth", lat, lon, jd, model=model) == 0.0
    assert inside.sum() > 100
    return east[inside], north[inside]


def track_width(ecl, model, annular=False):
    """Extent of the central region across the direction the shadow moves (+-30 s)."""
    e, n = central_region(ecl, model, annular=annular)
    before = [v.mean() for v in central_region(ecl, model, ecl["jd"] - 30 / 86400, annular)]
    after = [v.mean() for v in central_region(ecl, model, ecl["jd"] + 30 / 86400, annular)]
    v = np.subtract(after, before)
    across = np.array([-v[1], v[0]]) / np.hypot(*v)
    return np.ptp(e * across[0] + n * across[1])


@pytest.mark.parametrize("model, km", [(DE421, 10.0), (COMPACT, 100.0)])
def test_2024_umbra_centre_at_nasas_greatest_eclipse(model, km):
    e, n = central_region(ECL_2024, model)
    assert np.hypot(e.mean(), n.mean()) < km


def test_2024_umbra_width_matches_the_published_path_width():
    assert track_width(ECL_2024, DE421) == pytest.approx(ECL_2024["width"], rel=0.10)


@pytest.mark.parametrize("model, km", [(DE421, 10.0), (COMPACT, 100.0)])
def test_2023_antumbra_centre_and_uncovered_sun(model, km):
    e, n = central_region(ECL_2023, model, annular=True)
    assert np.hypot(e.mean(), n.mean()) < km
    east, north, lat, lon = local_grid(ECL_2023["lat"], ECL_2023["lon"], half=4.0, step=1.0)
    f = shadows.sunlight("Earth", lat, lon, ECL_2023["jd"], model=model)
    # Published: magnitude 0.9520 = diameter ratio, so 1 - 0.952^2 = 9.37 % of the Sun is left; the
    # Moon/Sun radius conventions (NASA k = 0.272281 and 959.63" vs IAU 1737.4 and 695700 km) move it 0.002.
    assert f.min() == pytest.approx(1 - ECL_2023["magnitude"] ** 2, abs=0.003)
    assert track_width(ECL_2023, DE421, annular=True) == pytest.approx(ECL_2023["width"], rel=0.10)


def test_2025_lunar_eclipse_earth_facing_side_in_umbra_then_penumbra_at_u1():
    from gluniverse_addon.core import bodies, rotation
    greatest = timescale.iso_to_jd_tdb("2025-03-14T06:58:43Z")
    u1 = timescale.iso_to_jd_tdb("2025-03-14T05:09:00Z")

    def earth_facing(jd, cone_deg):
        to_earth, _ = shadows.apparent("Earth", "Moon", jd, DE421)
        local = rotation.orientation("Moon", jd).T @ to_earth[0]
        sub = np.degrees([np.arcsin(local[2] / np.linalg.norm(local)), np.arctan2(local[1], local[0])])
        rng = np.random.default_rng(5)
        v = rng.normal(size=(4000, 3))
        v /= np.linalg.norm(v, axis=1, keepdims=True)
        axis = local / np.linalg.norm(local)
        v = v[v @ axis >= np.cos(np.radians(cone_deg))]
        return sub, np.degrees(np.arcsin(v[:, 2])), np.degrees(np.arctan2(v[:, 1], v[:, 0]))

    assert bodies.get("Moon").flattening == 0.0           # planetographic = planetocentric here
    _, lat, lon = earth_facing(greatest, 89.0)
    assert np.all(shadows.sunlight("Moon", lat, lon, greatest, model=DE421) == 0.0)
    (sub_lat, sub_lon), _, _ = earth_facing(u1, 0.0)
    f = float(shadows.sunlight("Moon", sub_lat, sub_lon, u1, model=DE421))
    assert 0.0 < f < 1.0
    # First umbral contact: no umbra on the Earth-facing side 5 min before NASA's U1, some 5 min after
    # (NASA's umbra is ~2 % larger: our geometric U1 comes ~1.5 min later).
    for minutes, has_umbra in ((-5, False), (5, True)):
        jd = u1 + minutes / 1440
        _, lat, lon = earth_facing(jd, 89.0)
        assert bool(np.any(shadows.sunlight("Moon", lat, lon, jd, model=DE421) == 0.0)) == has_umbra


@pytest.mark.parametrize("date, kind, nasa_td, gamma", [
    ("2024-03-20", "solar", "2024-04-08T18:18:29", 0.3431),
    ("2023-11-01", "solar", "2023-10-14T18:00:41", 0.3753),
    ("2025-02-20", "lunar", "2025-03-14T06:58:43", None)])
def test_nearest_eclipse_finds_nasas_greatest_eclipse(date, kind, nasa_td, gamma):
    ecl = shadows.nearest_eclipse(date, kind, model=DE421)
    if kind == "lunar":     # published in UT: add our Delta-T
        want = timescale.iso_to_jd_tdb(nasa_td + "Z")
    else:
        want = timescale.parse_utc(nasa_td + "Z") + timescale.tdb_minus_tt(2460000.0) / 86400
    assert abs(ecl.jd_tdb - want) * 86400 < 5.0
    if kind == "solar":
        assert ecl.axis_distance_km / EARTH_RADIUS == pytest.approx(gamma, abs=0.0005)
        ref = ECL_2024 if ecl.jd_tdb > 2460300 else ECL_2023
        d = shadows.separation(shadows.surface_points("Earth", ecl.lat_deg, ecl.lon_deg),
                               shadows.surface_points("Earth", ref["lat"], ref["lon"])) * EARTH_RADIUS
        assert d < 10.0
    else:
        assert ecl.lat_deg is None and ecl.lon_deg is None


def test_nearest_eclipse_compact_model_and_input():
    ecl = shadows.nearest_eclipse(2460400.0, "solar", model=COMPACT)
    assert abs(ecl.jd_tdb - ECL_2024["jd"]) * 86400 < 60.0
    d = shadows.separation(shadows.surface_points("Earth", ecl.lat_deg, ecl.lon_deg),
                           shadows.surface_points("Earth", ECL_2024["lat"], ECL_2024["lon"])) * EARTH_RADIUS
    assert d < 100.0
    with pytest.raises(ValueError, match="^kind"):
        shadows.nearest_eclipse(2460400.0, "annular")
    with pytest.raises(ValueError, match="^date_or_jd"):
        shadows.nearest_eclipse(float("nan"))
    with pytest.raises(ValueError, match="^date"):
        shadows.nearest_eclipse("April 8th")


def test_transit_of_venus_2012_dims_the_sun_by_venus_disc():
    """Transit of Venus 2012 Jun 05-06 (F. Espenak, NASA/GSFC, "2012 Transit of Venus"): from
    22:09 to 04:49 UT, mid-transit near 01:29 UT, Venus about 58" across.  Wholly inside the
    Sun's disc it hides (r/R)^2 of it, about 0.1 %, at the sub-solar point."""
    from gluniverse_addon.core import earth
    jd = timescale.iso_to_jd_tdb("2012-06-06T01:29:36Z")
    sun, _ = shadows.apparent("Sun", "Earth", jd, DE421)
    local = earth.orientation(jd).T @ sun[0]
    lat, lon = np.degrees(np.arcsin(local[2] / np.linalg.norm(local))), np.degrees(np.arctan2(local[1], local[0]))
    R, r, d = (float(x) for x in shadows.discs("Earth", lat, lon, jd, "Venus", model=DE421))
    assert d < R - r                                            # Venus wholly on the disc
    assert 2 * np.degrees(r) * 3600 == pytest.approx(57.8, abs=0.3)
    f = float(shadows.sunlight("Earth", lat, lon, jd, model=DE421))
    assert f == pytest.approx(1 - (r / R) ** 2, abs=1e-12) and 0.998 < f < 0.9995
