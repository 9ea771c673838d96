"""Direct solver of (2.33)–(2.37): discretisation exactness, observed orders, start/stop effects.

Design order is 2 in space (grid in s = η^{3/4}) and in time (BDF2 in σ).  Orders are accepted in
the band [1.7, 2.3] of the design order 2 (observed values are 1.8–2.05, docs/direct.md);
expected values are either exact (Bagnold profile, manufactured data) or differences
between runs that the analysis predicts to vanish.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from slump.eigen.errors import CheckFailed, InputError
from slump.series.direct import solver as solver_module
from slump.series.direct.grid import make_grid
from slump.series.direct.richardson import observed_order, order_of, richardson, richardson_array
from slump.series.direct.solver import Controls, Resolution, solve
from slump.series.direct.summary import ladder, milestones, solve_levels

BAND = (1.7, 2.3)


def in_band(p):
    return BAND[0] <= p <= BAND[1]


# --- Richardson helper on manufactured data ------------------------------------------------
def manufactured(delta):
    """f(δ) = a + b δ^2 + c δ^3 with a = 1.25, b = -3, c = 5 (design order 2)."""
    return 1.25 - 3.0 * delta**2 + 5.0 * delta**3


def test_richardson_recovers_order_and_limit_of_manufactured_data():
    levels = [manufactured(0.1 / 2**k) for k in range(4)]
    est = richardson(levels)
    assert in_band(order_of(levels))
    # the error bar must cover the true error of the extrapolated value, and not by 1000x
    true_error = abs(est.value - 1.25)
    assert true_error <= est.error <= 1000 * max(true_error, 1e-15)


def test_richardson_two_levels_has_no_order_and_finest_level_error():
    levels = [manufactured(0.02), manufactured(0.01)]
    est = richardson(levels)
    assert order_of(levels) is None
    assert abs(est.value - 1.25) <= est.error


def test_richardson_rejects_wrong_order():
    # first-order data: f = 1 + δ, observed order 1 lies outside the band of design order 2
    with pytest.raises(CheckFailed, match="observed order"):
        richardson([1 + 0.1 / 2**k for k in range(3)])
    levels = [1 + 0.1 / 2**k for k in range(3)]
    assert richardson(levels, check=False).error > 0  # no check: an estimate regardless
    assert order_of(levels) == pytest.approx(1)


def test_richardson_array_pointwise():
    deltas = [0.1, 0.05]
    x = np.linspace(0, 1, 5)
    est = richardson_array([np.cos(x) + d**2 * x for d in deltas])
    np.testing.assert_allclose(est.value, np.cos(x), atol=1e-14)  # exact for pure δ^2 error
    assert np.all(est.error >= np.abs(est.value - (np.cos(x) + 0.05**2 * x)) / 1.01)


def test_observed_order_at_round_off_is_infinite():
    assert observed_order(1.0, 1.0, 1.0) == math.inf


# --- spatial discretisation -----------------------------------------------------------------
@pytest.mark.parametrize("n", [8, 33])
def test_grid_reproduces_bagnold_profile(n):
    """w = 1 - η^{3/2} = 1 - s^2: ∂_η(η^{1/2}∂_η w) = -3/2, η ∂_η w = -(3/2)η^{3/2},
    ∂_η w(1) = -3/2, exactly (to round-off) on every grid."""
    g = make_grid(n)
    w = 1.0 - g.s**2
    np.testing.assert_allclose(g.laplacian(w), -1.5, rtol=1e-12)
    np.testing.assert_allclose(g.advection(w), -1.5 * g.eta**1.5, atol=1e-13)
    assert g.base_slope(w) == pytest.approx(-1.5, rel=1e-12)


def _grid_errors(n):
    """Errors for the manufactured w = cos(a η^{3/2}), a = π/2 (w(1) = 0, smooth in s^2)."""
    g = make_grid(n)
    a, z = math.pi / 2, g.eta**1.5
    w = np.cos(a * z)
    lap = -1.5 * a * np.sin(a * z) - 2.25 * a * a * z * np.cos(a * z)
    integral = quad(lambda e: math.cos(a * e**1.5), 0.0, 1.0, epsabs=1e-14)[0]
    return (np.max(np.abs(g.laplacian(w) - lap)), abs(g.integral(w) - integral),
            abs(g.base_slope(w) + 1.5 * a))


def test_grid_operators_are_second_order():
    errs = np.array([_grid_errors(n) for n in (20, 40, 80)])
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all((orders > 1.8) & (orders < 2.2)), orders


# --- whole-run convergence ------------------------------------------------------------------
def _orders(values):
    return [observed_order(*values[i:i + 3]) for i in range(len(values) - 2)]


def _milestone_values(trajs):
    td = [t.switch("bypass", "detrainment").t for t in trajs]
    return {"te": [t.switch("entrainment", "bypass").t for t in trajs], "td": td,
            "ta": [t.arrest.t for t in trajs], "Sa": [t.arrest.S for t in trajs]}


def test_coupled_refinement_order_sf3():
    """n and Δσ halved together, S_f = 3.0: observed order of t_e, t_d, t_a, S_a."""
    m = milestones(solve_levels(3.0, ladder(Resolution(20, 0.04), 4)))
    for name in ("te", "qe", "td", "Sd", "ta", "Sa"):
        assert in_band(m.orders[name]), (name, getattr(m, name))


def test_space_order_at_fine_time_step():
    """n = 10, 20, 40 at Δσ = 0.0025 (time error ~1e-5, far below the space differences)."""
    trajs = [solve(3.0, Resolution(n, 0.0025)) for n in (10, 20, 40)]
    for name, values in _milestone_values(trajs).items():
        if name != "te":  # t_e depends on space only through the quadrature of q (tiny)
            assert all(in_band(p) for p in _orders(values)), (name, values)


def test_time_order_at_fine_grid():
    """Δσ = 0.04, 0.02, 0.01 at n = 160 (space error ~1e-5, below the time differences)."""
    trajs = [solve(3.0, Resolution(160, d)) for d in (0.04, 0.02, 0.01)]
    for name, values in _milestone_values(trajs).items():
        assert all(in_band(p) for p in _orders(values)), (name, values)


def _start_spread(res):
    """Spread of t_e and t_a over start levels H0 = r H_s, r = 1e-2, 1e-3, 1e-4."""
    runs = [solve(2.2, res, Controls(start_ratio=r)) for r in (1e-2, 1e-3, 1e-4)]
    te = [r.switch("entrainment", "bypass").t for r in runs]
    ta = [r.arrest.t for r in runs]
    return np.ptp(te), np.ptp(ta), te[1], ta[1]


def test_start_state_effect_vanishes():
    """Starting from the frozen-slope similarity state at H0 = r H_s errs by O(t0^{8/3}) in S
    (~1e-9 here); what is left is the shift of the σ-grid, a discretisation effect that must
    shrink under refinement and stay below 5 % of the discretisation change itself (measured:
    2.3e-6 → 2.8e-7 in t_e, 3e-6 → 2.4e-6 in t_a, against changes of 2e-4 and 5e-4)."""
    coarse, fine = _start_spread(Resolution(40, 0.02)), _start_spread(Resolution(80, 0.01))
    assert fine[0] < coarse[0] / 2 and fine[1] < coarse[1]
    assert coarse[0] < 0.05 * abs(coarse[2] - fine[2])
    assert coarse[1] < 0.05 * abs(coarse[3] - fine[3])


def test_stop_level_effect_vanishes():
    """Arrest extrapolated with H ∝ t_a - t from H = r H_s: the result moves by O(r) (measured
    8e-9, 9e-10, 1e-10 for r = 1e-6, 1e-7, 1e-8 → 1e-9), so the default r = 1e-9 leaves ~1e-10."""
    ta = [solve(2.2, Resolution(20, 0.04), Controls(stop_ratio=r)).arrest.t
          for r in (1e-6, 1e-7, 1e-8, 1e-9)]
    steps = np.abs(np.diff(ta))
    assert np.all(steps[1:] < steps[:-1] / 4)
    assert steps[-1] < 1e-9


def test_no_detrainment_below_critical_brittleness():
    """S_f = 1.4 < S_f,crit ≈ 1.4976 (paper §3.2): overdamped, bypass to t_max, no arrest."""
    traj = solve(1.4, Resolution(20, 0.04), Controls(t_max=20.0))
    assert [(s.before, s.after) for s in traj.switches] == [("entrainment", "bypass")]
    assert traj.arrest is None and traj.message.startswith("t_max")


@pytest.mark.parametrize("sf", [1.0, 0.5, float("nan"), float("inf")])
def test_bad_sf_is_input_error(sf):
    with pytest.raises(InputError):
        solve(sf, Resolution(20, 0.04))


def test_bad_grid_is_input_error():
    with pytest.raises(InputError):
        solve(2.0, Resolution(3, 0.04))


def test_interrupt_returns_partial_trajectory(monkeypatch):
    """Ctrl-C during a run: the states so far come back, flagged incomplete."""
    calls = {"n": 0}
    original = solver_module._Stepper.step

    def interrupted(self, *args):
        calls["n"] += 1
        if calls["n"] > 50:
            raise KeyboardInterrupt
        return original(self, *args)

    monkeypatch.setattr(solver_module._Stepper, "step", interrupted)
    traj = solve(2.2, Resolution(20, 0.04))
    assert not traj.complete and traj.message.startswith("interrupted")
    assert 10 < len(traj.sigma) <= 51
    with pytest.raises(CheckFailed, match="incomplete"):
        solve_levels(2.2, ladder(Resolution(20, 0.04), 2))


@pytest.mark.slow
@pytest.mark.parametrize("sf", [1.6, 4.6, 10.0])
def test_coupled_refinement_order_five_levels(sf):
    m = milestones(solve_levels(sf, ladder(Resolution(20, 0.04), 5)))
    for name in ("te", "td", "Sd", "ta", "Sa"):
        assert in_band(m.orders[name]), (name, getattr(m, name))
