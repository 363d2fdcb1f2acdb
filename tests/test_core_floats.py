"""core.floats.xyz, the per-frame path's plain-float 3-vectors, and the packers that take them: any sequence
or array of three numbers is float64, bad input still gets its named ValueError."""
import math

import numpy as np
import pytest

from gluniverse_addon.core import floats, limb, rings


def test_xyz_keeps_python_floats_and_converts_the_rest():
    v = (1.0, -2.5, 3e8)
    assert floats.xyz(v) is v
    for other in ([1, 2, 3], np.array([1.0, 2.0, 3.0]), (np.float32(1), np.float32(2), np.float32(3)), (1, 2, 3)):
        got = floats.xyz(other)
        assert got == (1.0, 2.0, 3.0) and all(type(c) is float for c in got)
    # float32 scalars come back as the float64 of their value, not rounded again
    f32 = np.float32(1.5e8 + 3.0)
    assert floats.xyz((f32, f32, f32))[0] == float(np.float64(f32))
    nan = floats.xyz((None, 0.0, 0.0))
    assert math.isnan(nan[0]) and nan[1:] == (0.0, 0.0)
    assert floats.xyz([1.0, 2.0]) == () and floats.xyz(np.zeros((1, 3))) == ()


@pytest.mark.parametrize("bad", [(None, 0.0, 0.0), (math.inf, 0.0, 1.0), (1.0, 2.0), np.zeros((1, 3))])
def test_packers_reject_bad_vectors_by_name(bad):
    with pytest.raises(ValueError, match="centre"):
        rings.pack(bad, (0.0, 0.0, 1.0), 1.0, 0.9, 1.2, 2.3, 1e-3)
    with pytest.raises(ValueError, match="pole"):
        rings.pack((0.0, 0.0, -5.0), bad, 1.0, 0.9, 1.2, 2.3, 1e-3)
    with pytest.raises(ValueError, match="centre"):
        limb.pack(0.01, centre=bad)


def test_packers_give_the_same_block_for_every_kind_of_vector():
    centre, pole = (0.25, -3.0, -40.0), (0.0, 0.6, 0.8)
    want = rings.pack(centre, pole, 1.0, 0.9, 1.2, 2.3, 1e-3)
    for kind in (list, np.array, lambda v: tuple(np.float64(c) for c in v)):
        assert rings.pack(kind(centre), kind(pole), 1.0, 0.9, 1.2, 2.3, 1e-3) == want
        assert limb.pack(0.01, centre=kind(centre)) == limb.pack(0.01, centre=centre)
    assert np.frombuffer(want, np.float32)[:3].tolist() == [np.float32(c) for c in centre]


def test_ring_and_limb_blocks_round_to_nearest_float32():
    """The packers cast float64 values to float32 with struct ('f': the C cast, round to nearest), as NumPy's
    float32 cast does, on values that need rounding (tests/test_block_layouts.py: where each value goes)."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        centre = tuple((rng.standard_normal(3) * 10.0 ** rng.uniform(-3, 6)).tolist())
        pole = rng.standard_normal(3)
        pole = tuple((pole / np.linalg.norm(pole)).tolist())
        a = float(rng.uniform(0.1, 10.0))
        sun = float(rng.uniform(0.0, 0.09))
        got = np.frombuffer(rings.pack(centre, pole, a, a * 0.9, a * 1.2, a * 2.3, sun), np.float32)
        assert got[:11].tolist() == np.float32([*centre, 0.0, *pole, sun, a, a * 0.9, a * 1.2]).tolist()
        glare = (float(rng.uniform(1e-4, 0.5)), float(rng.uniform(0.0, 1.0)), float(rng.uniform(1.5, 20.0)))
        got = np.frombuffer(limb.pack(*glare, centre), np.float32)
        assert got[24:31].tolist() == np.float32([*glare, 0.0, *centre]).tolist()


def test_project_bodies_with_the_eye_just_above_a_surface():
    """Within 1 % of the surface the near point reaches the eye (it used to divide by zero): the body is
    projected, its depth the nearest there is."""
    from gluniverse_addon.draw import overlays
    view = np.eye(4)
    proj = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, -1.0002, -0.020002], [0, 0, -1.0, 0]])
    for gap in (0.001, 0.0099, 0.5):
        got = overlays.project_bodies({"Moon": (0.0, 0.0, -(1.0 + gap))}, {"Moon": 1.0}, view, proj, (100, 100))
        x, y, radius, dist, z = got["Moon"]
        assert (x, y) == (50.0, 50.0) and dist == 1.0 + gap and -1.0 <= z <= 1.0 and radius > 40


def test_project_bodies_takes_any_kind_of_position_in_float64():
    from gluniverse_addon.draw import overlays
    rng = np.random.default_rng(5)
    view = np.eye(4)
    view[:3, 3] = (1.2e8, -3.0e7, -4.0e8)          # solar-system distances: float32 would move them by km
    proj = np.array([[1.5, 0, 0, 0], [0, 2.6, 0, 0], [0, 0, -1.0, -0.2], [0, 0, -1.0, 0]])
    pos = {f"b{i}": rng.normal(size=3) * 1e7 for i in range(6)}
    radii = {n: 6e3 for n in pos}
    want = overlays.project_bodies(pos, radii, view, proj, (1280, 720))
    as_f32 = {n: tuple(np.float32(c) for c in p) for n, p in pos.items()}
    got = overlays.project_bodies(as_f32, radii, view, proj, (1280, 720))
    f32_in_f64 = overlays.project_bodies({n: np.float32(p).astype(np.float64) for n, p in pos.items()}, radii, view,
                                         proj, (1280, 720))
    assert want and got == f32_in_f64                # float32 inputs, float64 arithmetic
    assert overlays.project_bodies({n: tuple(p.tolist()) for n, p in pos.items()}, radii, view, proj,
                                   (1280, 720)) == want
