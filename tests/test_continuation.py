"""Continuation of λ_1 … λ_N along S_f*, through critical damping (paper §3.2).

Expected values: cold starts of :func:`eigen.roots.find_roots` (an independent
method: bracketing + argument-principle moments), the Puiseux expansion of
:mod:`eigen.critical` on both sides of S_c, and table 1 of the paper at S_f* = 4.6
(λ_{1,2} = 0.5597 ± 3.2546i, 4 decimals printed).
"""

import mpmath
import pytest
from slump.eigen.continuation import track
from slump.eigen.critical import find_critical, puiseux_pair
from slump.eigen.errors import InputError
from slump.eigen.roots import find_roots


def _is_conjugate(a, b):
    """Exact conjugates (no rounding: conj() would round to the global precision)."""
    return mpmath.re(a) == mpmath.re(b) and mpmath.im(a) + mpmath.im(b) == 0


def _max_diff(a, b):
    return max(abs(x - y) for x, y in zip(a, b, strict=True))


def test_sweep_matches_cold_starts():
    """Coarse grid 1.2 … 2.0: every point equals a fresh root search to 10^-28."""
    grid = ["1.2", "1.4", "1.6", "1.8", "2.0"]
    path = track(grid, 3, 30)
    for sf, point in zip(grid, path.points, strict=True):
        assert _max_diff(point.values(), find_roots(sf, 3, 30).values()) < mpmath.mpf("1e-28")
        assert all(r.error < mpmath.mpf("1e-30") * abs(r.value) for r in point.roots)


def test_labels_consistent_through_critical_damping():
    """Grid S_c ∓ ε for ε from 3e-2 down to 1e-12: below S_c λ_1 < λ_2 real, above
    λ_1 = α + iβ with β > 0; on both sides |λ − Puiseux| / ε² stays between 3 and 7
    (the next Puiseux term ≈ 5.2 ε²), i.e. each label stays on its own branch."""
    cp = find_critical(30)
    offsets = ["3e-2", "1e-3", "1e-7", "1e-12"]
    with mpmath.workdps(50):
        grid = ([cp.sf_crit - mpmath.mpf(o) for o in offsets]
                + [cp.sf_crit + mpmath.mpf(o) for o in reversed(offsets)])
    path = track(grid, 3, 30)
    for point in path.points:
        lam1, lam2, lam3 = point.values()
        eps = cp.sf_crit - point.sf
        if eps > 0:
            assert mpmath.im(lam1) == 0 and lam1 < lam2 < lam3
        else:
            assert mpmath.im(lam1) > 0 and _is_conjugate(lam1, lam2)
        with mpmath.workdps(50):
            for lam, ref in zip((lam1, lam2), puiseux_pair(cp, point.sf), strict=True):
                assert 3 < abs(lam - ref) / eps**2 < 7


def test_coarse_step_is_caught_by_guard():
    """One step 1.1 → 4 from a single accepted point (the lowest-order predictor):
    unguarded, the corrector silently lands λ_1 on the conjugate branch (Im λ_1 < 0,
    the labels of the pair swapped, against a cold start); guarded, the step is
    rejected, halved, and the result equals the cold start."""
    ref = find_roots("4", 3, 30).values()
    blind = track(["1.1", "4"], 3, 30, first_step="2.9", guard=False)
    lam1 = blind.points[-1].values()[0]
    assert mpmath.im(lam1) < 0 < mpmath.im(ref[0])  # the label swap the guard must stop
    assert _max_diff(blind.points[-1].values(), ref) > 1
    guarded = track(["1.1", "4"], 3, 30, first_step="2.9")
    assert guarded.rejected >= 1
    assert any(not s.accepted and s.sf_to == guarded.points[-1].sf for s in guarded.steps)
    assert _max_diff(guarded.points[-1].values(), ref) < mpmath.mpf("1e-28")


def test_table1_of_paper_at_4_6():
    """Continuing from S_f* = 3 to 4.6 reproduces table 1: 0.5597 ± 3.2546i."""
    path = track(["3", "4.6"], 2, 20)
    lam1, lam2 = path.points[-1].values()
    assert abs(lam1 - mpmath.mpc("0.5597", "3.2546")) < mpmath.mpf("1e-4")
    assert _is_conjugate(lam1, lam2)


def test_decreasing_grid_crosses_back():
    """A decreasing grid 1.6 → 1.4 ends with two real roots equal to a cold start."""
    path = track(["1.6", "1.5", "1.4"], 2, 25)
    assert _max_diff(path.points[-1].values(), find_roots("1.4", 2, 25).values()) < (
        mpmath.mpf("1e-23"))


def test_work_counters():
    """Each accepted step reports corrector iterations for every tracked root."""
    path = track(["1.3", "1.35"], 3, 30)
    assert path.accepted >= 1 and path.evaluations > path.cold_start_evaluations
    assert all(len(s.iterations) == 4 for s in path.steps)
    assert 1 <= path.mean_iterations() <= 8


@pytest.mark.parametrize("dps", [30, 100])
def test_continuation_cheaper_than_cold_start(dps):
    """On 17 points of [1.2, 2.0] (through S_c), N = 3: fewer mpmath evaluations of
    the E family (E, its derivatives, Taylor expansions) than a cold start at every
    point, counting the critical point, the continuation's own cold start and the
    checks, and at most 3 corrector iterations per root per accepted step (docs/method.md,
    "Critical damping, continuation and certified tables").
    Counts, not seconds: machine independent (papers/bench/continuation.py)."""
    with mpmath.workdps(30):
        grid = [mpmath.nstr(mpmath.mpf("1.2") + mpmath.mpf("0.05") * k, 20) for k in range(17)]
    path = track(grid, 3, dps)
    cold = [find_roots(sf, 3, dps) for sf in grid]
    assert (path.evaluations + path.derivative_evaluations
            < sum(rs.evaluations + rs.derivative_evaluations for rs in cold))
    assert path.mean_iterations() <= 3
    for point, rs in zip(path.points, cold, strict=True):
        assert _max_diff(point.values(), rs.values()) < mpmath.mpf(10) ** (2 - dps)


@pytest.mark.parametrize("grid", [[], ["1.2", "0.9"], ["1.2", "1.4", "1.3"], ["nan"]])
def test_bad_grid_raises_input_error(grid):
    with pytest.raises(InputError):
        track(grid, 2, 20)


@pytest.mark.slow
def test_sweep_at_200_digits_matches_cold_start():
    path = track(["1.45", "1.55"], 3, 200)
    ref = find_roots("1.55", 3, 200).values()
    assert _max_diff(path.points[-1].values(), ref) < mpmath.mpf(10) ** -198
