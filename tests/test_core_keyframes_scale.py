"""Keyframe plans checked by dense resampling against the exact trajectory; scale laws; classic data."""
import numpy as np
import pytest

from gluniverse_addon.core import classic, ephemeris, keyframes, scale
from gluniverse_addon.core.kepler import solve


def ellipse(e, a=1.0, period=100.0):
    n = 2 * np.pi / period

    def f(t):
        E = solve(n * np.asarray(t) + 0.3, e)
        return np.stack([a * (np.cos(E) - e), a * np.sqrt(1 - e * e) * np.sin(E), 0 * E], axis=-1)
    return f, n


@pytest.mark.parametrize("e", [0.0, 0.2056, 0.6, 0.967])
@pytest.mark.parametrize("budget", [1e-2, 1e-4])
def test_elliptic_plan_meets_budget_on_dense_resampling(e, budget):
    f, n = ellipse(e)
    plan = keyframes.plan(f, 0.0, 300.0, budget, eccentricity=e, mean_anomaly0=0.3, rate=n)
    t = np.linspace(0, 300, 200_001)
    err = np.linalg.norm(keyframes.interpolate(plan, t) - f(t), axis=1).max()
    assert err <= budget * 1.02, (err, plan.max_error, plan.count)
    assert plan.max_error <= budget


def test_keys_uniform_in_e_beat_uniform_time_at_high_eccentricity():
    f, n = ellipse(0.967)
    in_e = keyframes.plan(f, 0.0, 100.0, 1e-3, eccentricity=0.967, mean_anomaly0=0.3, rate=n)
    in_t = keyframes.plan(f, 0.0, 100.0, 1e-3)
    assert in_e.count * 3 < in_t.count


def test_linear_cycle_is_exact_and_repeats():
    plan = keyframes.linear_cycle(1.0, 24.0, 0.0, 2 * np.pi)
    assert plan.cyclic and plan.count == 2 and plan.max_error < 1e-6
    t = np.array([1.0, 13.0, 25.0 + 6.0, 1.0 + 24 * 1000 + 12.0])
    got = keyframes.interpolate(plan, t)[:, 0]
    np.testing.assert_allclose(got, [0.0, np.pi, np.pi / 2, np.pi], atol=1e-5)


def test_negative_period_keeps_times_increasing():
    plan = keyframes.linear_cycle(0.0, -10.0, 0.0, 2 * np.pi)
    assert np.all(np.diff(plan.frames) > 0)


def test_planner_rejects_bad_budget():
    with pytest.raises(ValueError, match="budget"):
        keyframes.plan(lambda t: np.zeros((len(t), 3)), 0, 10, 0.0)
    with pytest.raises(ValueError, match="frame_end"):
        keyframes.plan(lambda t: np.zeros((len(t), 3)), 10, 10, 1.0)


def test_planner_stops_at_the_float32_floor():
    far = lambda t: np.stack([4.5e9 + np.sin(np.asarray(t)), 0 * t, 0 * t], axis=-1)  # noqa: E731
    plan = keyframes.plan(far, 0, 100, 1e-3)
    assert plan.count < 100_000 and plan.max_error > 1e-3   # honest: reports the floor it hit


def test_compressed_scale_keeps_directions_and_order():
    jd = 2460000.5
    names = ["Mercury", "Venus", "Earth", "Mars", "Jupiter", "Saturn", "Uranus", "Neptune"]
    helio = np.array([ephemeris.position(b, jd) for b in names])
    scene = scale.heliocentric(helio, "compressed")
    cos = np.sum(helio * scene, axis=1) / np.linalg.norm(helio, axis=1) / np.linalg.norm(scene, axis=1)
    np.testing.assert_allclose(cos, 1.0, atol=1e-12)
    d = np.linalg.norm(scene, axis=1)
    order = np.argsort(np.linalg.norm(helio, axis=1))
    assert np.all(np.diff(d[order]) > 0)
    np.testing.assert_allclose(scale.radius(6378.1366, "compressed"), 1.0)
    assert scale.radius(695700.0, "compressed") < d.min()       # the Sun does not swallow Mercury


def test_true_scale_is_one_factor():
    v = np.array([1.5e8, 2e3, -7.0])
    np.testing.assert_allclose(scale.heliocentric(v, "true"), v / scale.TRUE_KM_PER_UNIT)
    np.testing.assert_allclose(scale.radius(6378.0, "true"), 6.378)
    with pytest.raises(ValueError, match="scale"):
        scale.check_mode("huge")


def test_classic_scenes_keep_the_2016_numbers():
    h, g = classic.scene("heliocentric"), classic.scene("geocentric")
    assert set(h) == {"Sun", "Venus", "Earth", "Moon", "Mars", "Jupiter", "Neptune"}
    assert set(g) == {"Sun", "Earth", "Moon"}
    assert (h["Neptune"].orbit_rate, h["Neptune"].spin_rate) == (-6.5, -18.0)   # -1.3 r1, -1.2 r4
    assert (h["Jupiter"].orbit_radius, h["Jupiter"].radius, h["Jupiter"].orbit_rate) == (100.0, 5.0, 7.5)
    assert (h["Moon"].parent, h["Moon"].orbit_radius, h["Moon"].orbit_rate) == ("Earth", 8.0, -50.0)
    assert (g["Sun"].orbit_radius, g["Sun"].orbit_rate) == (90.0, -20.0)
    assert (g["Earth"].radius, g["Earth"].spin_rate, g["Moon"].orbit_rate) == (12.756, 5.0, 12.5)
