"""Key plans written into Blender and read back through Blender's own evaluation (fcurve.evaluate).

The planner's model of Blender's F-curve evaluation must agree with fcurve.evaluate; the
positions Blender shows must stay within the budget of the exact trajectory; a range built
alone must evaluate exactly like the same frames of a longer range.
"""
import numpy as np
import pytest

from gluniverse_addon.core import keyframes
from gluniverse_addon.core.kepler import solve

pytestmark = pytest.mark.bpy


def ellipse(e, a=10.0, period=100.0, phase=0.3, incl=0.2):
    n = 2 * np.pi / period

    def f(t):
        E = solve(n * np.asarray(t, dtype=np.float64) + phase, e)
        x, y = a * (np.cos(E) - e), a * np.sqrt(1 - e * e) * np.sin(E)
        return np.stack([x, y * np.cos(incl), y * np.sin(incl)], axis=-1)
    return f


def empty(name="probe"):
    import bpy
    ob = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def blender_values(curves, frames):
    return np.array([[fc.evaluate(float(f)) for fc in curves] for f in frames], dtype=np.float64)


def sample_frames(lo, hi, n, seed=0):
    rng = np.random.default_rng(seed)
    return np.concatenate([np.arange(np.ceil(lo), np.floor(hi) + 1), rng.uniform(lo, hi, n)])


def test_planner_model_is_blenders_evaluation_and_error_is_on_screen():
    from gluniverse_addon.scene import fcurves
    f = ellipse(0.3)
    budget = 1e-3
    plan = keyframes.plan_hermite(f, 1.0, 300.0, budget, anchor_frame=1.0, period_frames=100.0)
    curves = fcurves.write_plan(empty(), "location", plan)
    frames = sample_frames(1.0, 300.0, 3000)
    shown = blender_values(curves, frames)
    np.testing.assert_array_equal(shown, keyframes.interpolate(plan, frames))      # bit for bit
    err = np.linalg.norm(shown - f(np.float32(frames).astype(np.float64)), axis=1).max()
    assert err <= budget, (err, plan.max_error)
    assert abs(err - plan.max_error) <= 0.05 * budget          # the reported error is what Blender shows


def test_free_handles_survive_update_and_are_bezier():
    from gluniverse_addon.scene import fcurves
    plan = keyframes.plan_hermite(ellipse(0.1), 0.0, 120.0, 1e-3, anchor_frame=0.0, period_frames=100.0)
    fc = fcurves.write_plan(empty(), "location", plan)[1]
    fc.update()
    n = len(fc.keyframe_points)
    hl, hr, co = (np.empty(2 * n, dtype=np.float32) for _ in range(3))
    fc.keyframe_points.foreach_get("handle_left", hl)
    fc.keyframe_points.foreach_get("handle_right", hr)
    fc.keyframe_points.foreach_get("co", co)
    np.testing.assert_array_equal(hl.reshape(-1, 2), plan.left[:, [0, 2]].astype(np.float32))
    np.testing.assert_array_equal(hr.reshape(-1, 2), plan.right[:, [0, 2]].astype(np.float32))
    np.testing.assert_array_equal(co.reshape(-1, 2)[:, 0], plan.frames.astype(np.float32))
    kp = fc.keyframe_points[3]
    assert (kp.interpolation, kp.handle_left_type, kp.handle_right_type) == ("BEZIER", "FREE", "FREE")
    # Handles at exactly a third of the interval on both sides.
    np.testing.assert_array_equal(np.diff(co.reshape(-1, 2)[:, 0]), 3 * (hr.reshape(-1, 2)[:, 0] - co[0::2])[:-1])


def test_a_range_built_alone_evaluates_like_the_same_frames_of_a_longer_range():
    from gluniverse_addon.scene import fcurves
    f = ellipse(0.2)
    long = keyframes.plan_hermite(f, 1.0, 4000.0, 1e-3, anchor_frame=7.0, period_frames=100.0)
    short = keyframes.plan_hermite(f, 3.0, 4.0, 1e-3, anchor_frame=7.0, period_frames=100.0)
    late = keyframes.plan_hermite(f, 2500.0, 2600.0, 1e-3, anchor_frame=7.0, period_frames=100.0)
    a = fcurves.write_plan(empty("long"), "location", long)
    b = fcurves.write_plan(empty("short"), "location", short)
    c = fcurves.write_plan(empty("late"), "location", late)
    for curves, lo, hi in ((b, 3.0, 4.0), (c, 2500.0, 2600.0)):
        frames = np.concatenate([sample_frames(lo, hi, 50), [lo, hi]])
        np.testing.assert_array_equal(blender_values(curves, frames), blender_values(a, frames))


def test_spin_cycle_is_anchored_and_matches_blender():
    from gluniverse_addon.scene import fcurves
    period, anchor = 23.9, 5.0
    plan = keyframes.linear_cycle(anchor, period, 0.7, 0.7 + 2 * np.pi)
    fc = fcurves.write_plan(empty(), "rotation_euler", plan, 2)[0]
    frames = np.concatenate([[anchor, anchor + period, 1.0, 2.0, 250.0], sample_frames(-500.0, 5000.0, 500)])
    shown = blender_values([fc], frames)
    np.testing.assert_array_equal(shown, keyframes.interpolate(plan, frames))
    exact = np.mod(0.7 + 2 * np.pi * (frames - anchor) / period - 0.7, 2 * np.pi) + 0.7
    wrapped = np.abs(np.angle(np.exp(1j * (shown[:, 0] - exact))))
    assert wrapped.max() < 1e-4 * (1 + np.abs(frames).max() / period)       # float32 time: 1 ulp of frame


def test_linear_plan_model_matches_blender():
    from gluniverse_addon.scene import fcurves
    plan = keyframes.plan(ellipse(0.5), 1.0, 250.0, 1e-2)
    curves = fcurves.write_plan(empty(), "location", plan)
    frames = sample_frames(0.0, 251.0, 1000)
    np.testing.assert_array_equal(blender_values(curves, frames), keyframes.interpolate(plan, frames))


def test_inexact_handle_times_take_blenders_cubic_branch_and_still_agree():
    """A non-dyadic anchor makes handle times inexact in float32: Blender's time cubic is then a
    true cubic (the Cardano branch of its solver); the model must follow it there too."""
    from gluniverse_addon.scene import fcurves
    f = ellipse(0.4)
    plan = keyframes.plan_hermite(f, 0.3, 400.0, 1e-3, anchor_frame=0.3, period_frames=100.0)
    t = plan.frames.astype(np.float32)
    l3 = plan.left[:, 0].astype(np.float32)
    r3 = plan.right[:, 0].astype(np.float32)
    c3 = (t[1:] - t[:-1]) + np.float32(3) * (r3[:-1] - l3[1:])
    assert np.any(c3 != 0)                                   # the cubic branch is exercised
    curves = fcurves.write_plan(empty(), "location", plan)
    frames = sample_frames(0.3, 400.0, 3000, seed=2)
    shown = blender_values(curves, frames)
    model = keyframes.interpolate(plan, frames)
    assert np.abs(shown - model).max() <= 4 * np.spacing(np.float32(np.abs(shown).max()))
    assert np.linalg.norm(shown - f(np.float32(frames).astype(np.float64)), axis=1).max() <= 1e-3


def test_channel_plans_write_x_y_and_z_on_their_own_grids():
    from gluniverse_addon.scene import fcurves
    f = ellipse(0.2, incl=0.05)
    budget = 1e-3
    plans = keyframes.plan_hermite_channels(f, 1.0, 500.0, budget, anchor_frame=1.0, period_frames=100.0)
    (_, xy), (_, z) = plans.parts
    assert z.count < xy.count                                 # the small z swing needs fewer keys
    curves = fcurves.write_plan(empty(), "location", plans)
    assert [fc.array_index for fc in curves] == [0, 1, 2]
    frames = sample_frames(1.0, 500.0, 3000)
    shown = blender_values(curves, frames)
    np.testing.assert_array_equal(shown, keyframes.interpolate(plans, frames))
    assert np.linalg.norm(shown - f(np.float32(frames).astype(np.float64)), axis=1).max() <= budget
