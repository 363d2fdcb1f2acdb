"""Kepler's equation against 40-digit mpmath, including the corner e -> 1, M -> 0."""
import mpmath as mp
import numpy as np
import pytest

from gluniverse_addon.core.kepler import solve

mp.mp.dps = 40


def exact(M, e):
    """E to 40 digits: bisection on [0, pi] for |M| (the function is monotone), then Newton."""
    M, e = mp.mpf(M), mp.mpf(e)
    k = mp.nint(M / (2 * mp.pi))
    r = M - 2 * mp.pi * k
    sign, a = (1 if r >= 0 else -1), abs(r)
    if a == 0:
        return 2 * mp.pi * k
    lo, hi = mp.mpf(0), mp.pi
    for _ in range(150):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if mid - e * mp.sin(mid) > a else (mid, hi)
    E = mp.findroot(lambda x: x - e * mp.sin(x) - a, (lo + hi) / 2)
    return sign * E + 2 * mp.pi * k


ECC = [0.0, 1e-6, 0.1, 0.5, 0.9, 0.99, 0.999, 1 - 1e-6, 1 - 1e-9]
M_HARD = [1e-15, 1e-12, 1e-9, 1e-6, 1e-4, 1e-2, 0.1, 1.0, 3.0, np.pi - 1e-12, np.pi]


@pytest.mark.parametrize("e", ECC)
def test_error_below_1e15_for_abs_m_up_to_pi(e):
    rng = np.random.default_rng(int(e * 1e6))
    Ms = np.concatenate([rng.uniform(-np.pi, np.pi, 40), M_HARD, -np.array(M_HARD)])
    E = solve(Ms, np.full_like(Ms, e))
    worst = max(abs(float(mp.mpf(float(x)) - exact(float(m), e))) for x, m in zip(E, Ms))
    assert worst <= 1e-15, worst


def test_large_mean_anomaly_stays_within_a_few_ulp():
    for M in [1e3, -2.5e4, 1e6 + 0.3, 7.77e7]:
        for e in [0.0167, 0.5, 0.97]:
            err = abs(float(mp.mpf(solve(M, e)) - exact(M, e)))
            assert err <= 4 * np.spacing(abs(M)), (M, e, err)


def test_naive_newton_fails_where_this_solver_does_not():
    """The corner that motivates the method: Newton from E0 = M stalls or overshoots."""
    M, e = 1e-6, 1 - 1e-9
    E = M
    for _ in range(6):
        E = E - (E - e * np.sin(E) - M) / (1 - e * np.cos(E))
    truth = float(exact(M, e))
    assert abs(E - truth) > 1e-3
    assert abs(solve(M, e) - truth) <= 1e-15


def test_vectorised_shapes_and_scalars():
    assert isinstance(solve(0.5, 0.1), float)
    out = solve(np.zeros((2, 3)), 0.3)
    assert out.shape == (2, 3)


@pytest.mark.parametrize("M, e, field", [(0.1, 1.0, "e"), (0.1, -0.1, "e"), (np.nan, 0.1, "M"),
                                         (np.inf, 0.1, "M"), (0.1, np.nan, "e")])
def test_bad_input(M, e, field):
    with pytest.raises(ValueError, match=f"^{field}"):
        solve(M, e)
