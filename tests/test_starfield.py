"""core/starfield.py: catalogue records -> star arrays, photometry and colour formulas, the
shipped star file (pure NumPy; no bpy)."""
import io
import zipfile

import numpy as np
import pytest

from gluniverse_addon.core import starfield as sf


def records(rows):
    return np.array(rows, dtype=sf.RECORD)


def test_ballesteros_temperatures():
    # The formula at B-V = 0.65 gives about 5,780 K (the Sun; Ballesteros 2012, EPL 97, 34008).
    assert sf.bv_temperature(0.65) == pytest.approx(5778.4, abs=1.0)
    assert sf.bv_temperature(0.0) == pytest.approx(4600 * (1 / 1.7 + 1 / 0.62), rel=1e-12)
    t = sf.bv_temperature(np.array([-0.3, 0.0, 0.6, 1.2, 1.9]))
    assert np.all(np.diff(t) < 0)


def test_blackbody_colours_run_from_blue_to_red_at_unit_luminance():
    rgb = sf.blackbody_rgb(np.array([30000.0, 9600.0, 6500.0, 4000.0, 3000.0]))
    np.testing.assert_allclose(rgb @ [0.2126, 0.7152, 0.0722], 1.0, rtol=1e-12)
    blue_over_red = rgb[:, 2] / rgb[:, 0]
    assert np.all(np.diff(blue_over_red) < 0)
    # A 6500 K blackbody lies near D65: within 6 % of white in every channel.
    np.testing.assert_allclose(rgb[2], 1.0, atol=0.06)


def test_gaia_colour_to_v_and_b_minus_v():
    # A solar-type star (BP-RP 0.82): G - V = -0.1525 by the Riello et al. (2021) polynomial.
    v, bv = sf.v_and_bv(np.array([5.0]), np.array([5.5]), np.array([4.68]))
    assert v[0] == pytest.approx(5.0 + 0.15247, abs=2e-4)
    assert bv[0] == pytest.approx(0.653, abs=0.002)
    # Saturated or missing colours are clamped / replaced, never NaN.
    v, bv = sf.v_and_bv(np.array([2.0, 2.0]), np.array([9.0, np.nan]), np.array([1.0, 1.0]))
    assert np.all(np.isfinite(v)) and np.all(bv <= 2.0)


def test_build_sorts_overrides_bright_stars_and_maps_faint_ones():
    rows = [(-32349, 101.2846, -16.7216, -1.11, 0.0, 0.0),            # Sirius (HIP 32349)
            (1, 10.0, 10.0, 5.0, 5.5, 4.68),
            (2, 200.0, -30.0, 9.5, 10.0, 9.18),                        # fainter than the points
            (3, 316.7485, 38.7639, 4.77, 5.44, 3.98)]                  # 61 Cyg A
    out = sf.build(records(rows))
    assert out["vmag"][0] == pytest.approx(-1.46) and out["bv"][0] == pytest.approx(0.0)
    assert np.all(np.diff(out["vmag"]) >= 0) and len(out["vmag"]) == 3
    # The faint star is on the map: its flux, divided by its pixel's solid angle.
    m = out["diffuse"]
    w, h = sf.DIFFUSE_SIZE[0], sf.DIFFUSE_SIZE[1]
    edges = np.pi / 2 - np.arange(h + 1) / h * np.pi
    solid = (2 * np.pi / w) * (np.sin(edges[:-1]) - np.sin(edges[1:]))
    assert (m * solid[:, None]).sum() == pytest.approx(10 ** (-0.4 * sf.v_and_bv(9.5, 10.0, 9.18)[0]), rel=1e-6)
    # Proper motion of the fast movers only.
    moving = np.nonzero(np.any(out["pm"] != 0, axis=1))[0]
    assert len(moving) == 2                                          # Sirius and 61 Cyg A
    cyg = moving[np.argmax(np.hypot(*out["pm"][moving].T))]
    assert np.hypot(*out["pm"][cyg]) == pytest.approx(np.hypot(4164.2, 3250.0), rel=1e-4)


def test_proper_motion_moves_stars_to_the_scene_epoch():
    rows = [(3, 316.7485, 38.7639, 4.77, 5.44, 3.98), (4, 30.0, 5.0, 7.0, 7.5, 6.7)]
    data = sf.build(records(rows))                 # 61 Cyg A (V 5.2) sorts first
    u16 = sf.directions(data, sf.CATALOGUE_EPOCH_JD)
    u2116 = sf.directions(data, sf.CATALOGUE_EPOCH_JD + 100 * 365.25)
    moved = np.degrees(np.arccos(np.clip(np.sum(u16 * u2116, axis=1), -1, 1))) * 3600
    assert moved[0] == pytest.approx(100 * np.hypot(4.1642, 3.2500), rel=1e-3)       # 528" a century
    assert moved[1] < 0.01                          # arccos rounding only
    with pytest.raises(ValueError, match="jd_tdb"):
        sf.directions(data, float("nan"))


def test_uniform_stars_make_a_uniform_map():
    rng = np.random.default_rng(1)
    u = rng.normal(size=(400_000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    m = sf.flux_map(u, np.ones(len(u)))
    expect = len(u) / (4 * np.pi)
    assert np.median(m) == pytest.approx(expect, rel=0.02)
    rows = m.mean(axis=1)[4:-4]                   # about 3,000 stars a row: 2 % Poisson noise
    np.testing.assert_allclose(rows / expect, 1.0, atol=0.08)


def test_save_is_byte_for_byte_repeatable_and_loadable(tmp_path):
    arrays = {"a": np.arange(5, dtype=np.float32), "b": np.eye(2)}
    sf.save(tmp_path / "x.npz", arrays)
    first = (tmp_path / "x.npz").read_bytes()
    sf.save(tmp_path / "x.npz", arrays)
    assert (tmp_path / "x.npz").read_bytes() == first
    assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in zipfile.ZipFile(io.BytesIO(first)).infolist())
    with np.load(tmp_path / "x.npz") as z:
        np.testing.assert_array_equal(z["a"], arrays["a"])


def test_shipped_star_file():
    data = sf.load()
    n = len(data["vmag"])
    assert 100_000 < n < 200_000 and data["vmag"].max() <= sf.MAX_POINT_MAG
    assert sf.count_brighter(data, 6.5) == pytest.approx(9100, rel=0.1)    # Yale BSC: 9,110 to V 6.5
    assert sf.count_brighter(data, 9.0) == n
    with pytest.raises(ValueError, match="limiting_magnitude"):
        sf.count_brighter(data, float("nan"))
    # Sirius: first, at its catalogue place.
    lon, lat = data["lonlat"][0]
    u = sf.equatorial_to_ecliptic(sf.radec_vectors(101.28462166, -16.72155167))
    assert lon == pytest.approx(np.degrees(np.arctan2(u[1], u[0])) % 360, abs=1e-4)
    assert lat == pytest.approx(np.degrees(np.arcsin(u[2])), abs=1e-4)
    # The Milky Way: the faint-star map is far denser at the galactic centre than at its pole.
    m = sf.diffuse_map(data)
    gc = sf.equatorial_to_ecliptic(sf.radec_vectors(266.4, -28.9))
    ngp = sf.equatorial_to_ecliptic(sf.radec_vectors(192.86, 27.13))
    w, h = m.shape[1], m.shape[0]

    def at(v):
        lo = np.arctan2(v[1], v[0]) % (2 * np.pi)
        return m[int((np.pi / 2 - np.arcsin(v[2])) / np.pi * h), int(lo / (2 * np.pi) * w)]
    assert at(gc) > 5 * at(ngp)
