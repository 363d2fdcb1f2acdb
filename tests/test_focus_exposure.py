"""Focus Body's fixed exposure (core.photometry.focus_exposure, scene.aims.focus): a full disc of the focused
body at its true heliocentric distance is as bright as a full Earth at 1 AU at the default exposure.
Expected values from the published geometric albedos (Mallama & Hilton 2018, typed here) and distances."""
import math

import pytest

AU_KM = 149597870.7                     # IAU 2012
P = {"Earth": 0.434, "Mars": 0.170, "Jupiter": 0.538, "Saturn": 0.499, "Neptune": 0.442, "Moon": 0.12}


@pytest.mark.parametrize("body, r_au", [("Saturn", 9.5), ("Jupiter", 5.2), ("Neptune", 30.07), ("Mars", 1.52),
                                        ("Earth", 1.0), ("Moon", 1.0)])
def test_the_focus_exposure_puts_the_full_disc_where_a_full_earths_is(body, r_au):
    from gluniverse_addon.core import photometry
    helio = (r_au * AU_KM * 0.6, -r_au * AU_KM * 0.8, 0.0)
    want = -2.0 + math.log2(r_au ** 2 * P["Earth"] / P[body])
    assert abs(photometry.focus_exposure(body, helio) - want) < 1e-9
    assert abs(photometry.focus_exposure(body, helio, default=1.5) - (want + 3.5)) < 1e-9
    # The disc's I/F at zero phase times the light at r, times 2^EV, equals the full Earth's at 1 AU at -2 EV.
    assert abs(P[body] / r_au ** 2 * 2.0 ** want - P["Earth"] * 2.0 ** -2.0) < 1e-12


def test_the_focus_exposure_has_none_for_the_sun_and_stays_in_range():
    from gluniverse_addon.core import photometry
    assert photometry.focus_exposure("Sun", (AU_KM, 0.0, 0.0)) is None
    assert photometry.focus_exposure("Pluto", (1e7 * AU_KM, 0.0, 0.0)) == 24.0
    with pytest.raises(ValueError, match="helio_km"):
        photometry.focus_exposure("Mars", (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="exposure"):
        photometry.focus_exposure("Mars", (AU_KM, 0.0, 0.0), default=99.0)


@pytest.mark.bpy
def test_focus_body_sets_the_bodys_exposure_in_physical_photometry_only():
    import numpy as np
    from gluniverse_addon.core import ephemeris
    from gluniverse_addon.scene import aims, build_scene, frame_to_jd
    scene = build_scene("solar_system", date="2024-06-01T00:00:00Z", textures=False, frame_end=3)
    g = scene.gl_universe
    g.photometry = "physical"
    aims.focus(scene, "Saturn")
    r_au = np.linalg.norm(ephemeris.position("Saturn", frame_to_jd(scene, g.epoch_frame))) / AU_KM
    assert 9.0 < r_au < 10.1
    assert abs(g.exposure - (-2.0 + math.log2(r_au ** 2 * P["Earth"] / P["Saturn"]))) < 1e-5
    at_epoch = g.exposure
    scene.frame_set(3)                                             # a farm chunk aims on its own first frame
    g.exposure = -2.0
    aims.focus(scene, "Saturn")
    assert g.exposure == at_epoch                                  # the epoch's value: every chunk the same
    g.exposure = -2.0
    aims.focus(scene, "Saturn", exposure=False)                   # --exposure given on the command line
    aims.focus(scene, "Sun")
    assert g.exposure == -2.0
    g.auto_exposure = True                                        # the metered exposure: left to auto exposure
    aims.focus(scene, "Neptune")
    assert g.exposure == -2.0
    g.auto_exposure, g.photometry = False, "report"
    aims.focus(scene, "Neptune")
    assert g.exposure == -2.0
    classic = build_scene("heliocentric")                         # the 2016 presets: untouched
    before = classic.gl_universe.exposure
    aims.focus(classic, "Earth")
    assert classic.gl_universe.exposure == before
