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


def circle(r=1.0, period=100.0):
    w = 2 * np.pi / period
    return lambda t: np.stack([r * np.cos(w * np.asarray(t)), r * np.sin(w * np.asarray(t)), 0 * np.asarray(t)],
                              axis=-1)


@pytest.mark.parametrize("e", [0.0, 0.2056, 0.6])
@pytest.mark.parametrize("budget", [1e-2, 1e-4])
def test_hermite_plan_meets_budget_on_dense_resampling(e, budget):
    f, n = ellipse(e)
    plan = keyframes.plan_hermite(f, 0.0, 300.0, budget, anchor_frame=0.0, period_frames=100.0)
    t = np.linspace(0, 300, 200_001)
    err = np.linalg.norm(keyframes.interpolate(plan, t) - f(np.float32(t).astype(np.float64)), axis=1).max()
    assert err <= budget, (err, plan.max_error, plan.count)
    assert plan.kind == "hermite" and plan.max_error <= budget


def test_hermite_keys_per_orbit_follow_the_error_law_and_beat_linear():
    """Circle: the Hermite error is r (w h)^4 / 384, so no plan within budget can have fewer keys per
    orbit than 2 pi (r / (384 B))^(1/4); the planner stays within 25 % of that (margin + step ladder).
    phenomena_anchors 6: about 24 Hermite keys per orbit against 635 LINEAR at 1.2e-5 r."""
    budget = 1.2e-5
    plan = keyframes.plan_hermite(circle(), 0.0, 100.0, budget, anchor_frame=0.0, period_frames=100.0)
    per_orbit = 100.0 / plan.step
    law = 2 * np.pi * (1.0 / (384 * budget)) ** 0.25
    assert law <= per_orbit <= 1.25 * law, (per_orbit, law)
    linear = keyframes.plan(circle(), 0.0, 100.0, budget)
    assert linear.count > 20 * per_orbit


def test_velocity_by_central_difference_matches_the_analytic_velocity():
    e, a, period = 0.6, 1.0, 100.0
    f, n = ellipse(e, a, period)
    t = np.linspace(0, 100, 37)
    E = solve(n * t + 0.3, e)
    dE = n / (1 - e * np.cos(E))
    analytic = np.stack([-a * np.sin(E) * dE, a * np.sqrt(1 - e * e) * np.cos(E) * dE, 0 * E], axis=-1)
    got = keyframes.central_velocity(f, t, 3.0 / 128)
    rel = np.linalg.norm(got - analytic, axis=1) / np.linalg.norm(analytic, axis=1)
    assert rel.max() < 1e-9


def test_keys_lie_on_the_anchor_grid_whatever_the_range():
    f, _ = ellipse(0.2)
    long = keyframes.plan_hermite(f, 1.0, 10_000.0, 1e-3, anchor_frame=7.0, period_frames=100.0)
    short = keyframes.plan_hermite(f, 3.0, 4.0, 1e-3, anchor_frame=7.0, period_frames=100.0)
    assert short.step == long.step
    for p, lo, hi in ((long, 1.0, 10_000.0), (short, 3.0, 4.0)):
        assert p.frames[0] <= lo < p.frames[1] and p.frames[-2] < hi <= p.frames[-1]
        i = (p.frames - 7.0) / p.step
        np.testing.assert_array_equal(i, np.round(i))
    common = np.isin(long.frames, short.frames)
    assert common.sum() == short.count
    np.testing.assert_array_equal(long.values[common], short.values)
    np.testing.assert_array_equal(long.left[common], short.left)
    np.testing.assert_array_equal(long.right[common], short.right)


def test_estimate_is_the_count_the_plan_writes():
    f, _ = ellipse(0.3)
    for lo, hi, b in ((1.0, 250.0, 1e-2), (1.0, 5000.0, 1e-4)):
        plan = keyframes.plan_hermite(f, lo, hi, b, anchor_frame=1.0, period_frames=100.0)
        assert keyframes.estimate_keys(f, lo, hi, b, anchor_frame=1.0, period_frames=100.0) == plan.count
    parts = keyframes.plan_hermite_channels(f, 1.0, 900.0, 1e-3, anchor_frame=1.0, period_frames=100.0)
    assert keyframes.estimate_channels(f, 1.0, 900.0, 1e-3, anchor_frame=1.0,
                                       period_frames=100.0) == parts.values_count


class Recorder:
    """A circle that records the largest array it was asked for."""
    def __init__(self, period=27.3):
        self.f, self.largest = circle(10.0, period), 0

    def __call__(self, t):
        self.largest = max(self.largest, np.size(t))
        return self.f(t)


def test_hostile_budgets_and_ranges_are_refused_before_building_arrays():
    traj = Recorder()
    with pytest.raises(ValueError, match="tolerance_px"):                    # far below float32
        keyframes.plan_hermite(traj, 1.0, 250.0, 1e-12, anchor_frame=1.0, period_frames=27.3)
    with pytest.raises(ValueError, match=r"tolerance_px.*200,000.*frame_end"):
        keyframes.plan_hermite(traj, 1.0, 1.6e7, 1e-3, anchor_frame=1.0, period_frames=27.3)
    with pytest.raises(ValueError, match="frame_end"):
        keyframes.estimate_keys(traj, 1.0, 1.6e7, 1e-3, anchor_frame=1.0, period_frames=27.3)
    assert traj.largest < 5_000


def test_time_scales_that_cannot_be_keyed_name_days_per_frame():
    traj = Recorder()
    for period in (np.inf, np.nan, -1.0, 0.0):                               # days_per_frame 1e-310 -> inf
        with pytest.raises(ValueError, match="days_per_frame"):
            keyframes.plan_hermite(traj, 1.0, 250.0, 1e-3, anchor_frame=1.0, period_frames=period)
    with pytest.raises(ValueError, match="days_per_frame"):                  # 1e-4 frames per orbit
        keyframes.plan_hermite(Recorder(1e-4), 1.0, 2.0, 1e-3, anchor_frame=1.0, period_frames=1e-4)
    for dpf in (1e-300, 0.0, np.inf, 1e308):                                # jd + dpf == jd, or overflow
        with pytest.raises(ValueError, match="days_per_frame"):
            keyframes.check_time_scale(dpf, 2460409.26, frames=250)
    keyframes.check_time_scale(1e-8, 2460409.26, frames=250)                 # 1 ms per frame is fine
    frozen = lambda t: np.tile([1.0, 2.0, 3.0], (np.size(t), 1))   # noqa: E731  a focus body: at rest
    still = keyframes.plan_hermite(frozen, 1.0, 250.0, 1e-3, anchor_frame=1.0, period_frames=1e302)
    assert still.count <= 3 and still.max_error == 0.0
    with pytest.raises(ValueError, match="days_per_frame"):
        keyframes.linear_cycle(1.0, np.inf, 0.0, 1.0)
    slow = keyframes.plan_hermite(circle(1.0, 1e302), 1.0, 250.0, 1e-3, anchor_frame=1.0, period_frames=1e302)
    assert np.all(np.isfinite(slow.frames)) and np.all(np.isfinite(slow.left)) and slow.count <= 3


def test_a_step_in_the_trajectory_is_reported_not_chased_with_keys():
    """A trajectory that jumps (an ephemeris switching models mid-range) cannot be met by any key
    spacing: the planner must stop refining, keep a sane count and report the error honestly."""
    f = circle(1.0, 100.0)
    jumpy = lambda t: f(t) + 0.05 * (np.asarray(t)[:, None] > 123.4)        # noqa: E731
    plan = keyframes.plan_hermite(jumpy, 1.0, 1000.0, 1e-3, anchor_frame=1.0, period_frames=100.0)
    smooth = keyframes.plan_hermite(f, 1.0, 1000.0, 1e-3, anchor_frame=1.0, period_frames=100.0)
    t = np.linspace(1.0, 1000.0, 100_001)
    shown = np.linalg.norm(keyframes.interpolate(plan, t) - jumpy(np.float32(t).astype(np.float64)), axis=1).max()
    assert plan.count <= 8 * smooth.count
    assert plan.max_error > 1e-3 and plan.max_error <= shown * 1.01


def test_linear_cycle_is_anchored_at_the_anchor_frame():
    plan = keyframes.linear_cycle(100.0, 24.0, 0.25, 0.25 + 2 * np.pi)
    got = keyframes.interpolate(plan, [100.0, 112.0, 4.0, 1.0])[:, 0]
    expect = 0.25 + np.mod(2 * np.pi * (np.array([100.0, 112.0, 4.0, 1.0]) - 100.0) / 24.0, 2 * np.pi)
    np.testing.assert_allclose(got, expect, atol=2e-6)


def test_linear_model_agrees_with_np_interp_to_float32():
    f, _ = ellipse(0.5)
    plan = keyframes.plan(f, 0.0, 300.0, 1e-3)
    t = np.linspace(0.5, 299.5, 5001)
    # Blender snaps to a key's value within 1e-4 frames of it (its key search threshold).
    t = t[np.abs(t[:, None] - plan.frames[None, :]).min(axis=1) > 1e-4]
    ref = np.stack([np.interp(np.float32(t), plan.frames, plan.values[:, i]) for i in range(3)], axis=-1)
    np.testing.assert_allclose(keyframes.interpolate(plan, t), ref, rtol=0, atol=4 * 2.0 ** -23)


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


@pytest.mark.parametrize("scale_mode", ["compressed", "true"])
def test_the_moon_offset_rate_matches_its_differences(scale_mode):
    """paths.velocity for the Moon's System offset (the series' derivative through scale.satellite_rate)
    against 4th-order central differences of paths.trajectory on a 2^-8-frame grid over 10,000 frames
    at a day a frame: within 5e-9 of the speed (the differences' own noise is 2e-9)."""
    from gluniverse_addon.core import paths
    from gluniverse_addon.core.options import validate
    o = validate("solar_system", dict(frame_end=10_000, textures=False, scale=scale_mode,
                                      **({"focus": "Earth"} if scale_mode == "true" else {})))
    assert paths.velocity(o, "Earth") is None
    d = 2.0 ** -8
    f = np.round(np.linspace(1, 10_000, 500) / d) * d
    tr = paths.trajectory(o, "Moon")
    diff = (tr(f - 2 * d) - 8 * tr(f - d) + 8 * tr(f + d) - tr(f + 2 * d)) / (12 * d)
    v = paths.velocity(o, "Moon")(f)
    assert np.max(np.linalg.norm(v - diff, axis=1) / np.linalg.norm(v, axis=1)) <= 5e-9
