"""The certified avalanche (series.proof.avalanche): proven balls from failure to arrest.

Expected values: the uncertified solver (slump.avalanche, an independent code path:
mpmath roots, heuristic tails, a float scan for t_d*, GBS extrapolation for t_a*) at
twice the digits, at S_f* values that are not in the paper; every printed ball
(enclosure rule, compared in exact rationals) must hold it and be tight (radius below
10^-dps relative).  Refusals: below and too close to S_c.  The zero finder on a
manufactured series with known zeros; the Taylor coefficients of the arrest system
against term-by-term arb_series arithmetic on the generated right-hand sides.
"""

import math
import threading
from fractions import Fraction

import flint
import mpmath
import pytest
import slump
from flint import acb, arb
from slump.eigen.arb import workprec
from slump.eigen.enclose import to_fraction
from slump.eigen.errors import CheckFailed, InputError
from slump.series.proof.avalanche import certify_avalanche
from slump.series.proof.onset import first_zero
from slump.series.proof.sums import BallSeries
from slump.series.quantities.names import MILESTONES as QUANTITIES

DPS = 20


def _holds(estimate, reference, digits):
    p = estimate.printed(digits)
    return abs(to_fraction(reference) - Fraction(p["value"])) <= Fraction(p["error"])


def _check_against(av, reference):
    assert av.roots.complete and av.roots.count.proven
    assert av.roots.count.count == len(av.roots.modes)
    for name in av.quantities:
        est, ref = av.quantities[name], getattr(reference, name).value
        assert _holds(est, ref, av.dps), (name, est, ref)
        assert est.error <= mpmath.mpf(10) ** -av.dps * abs(est.value), name
        # the ball's own digits (well below the printed error) also hold the reference
        assert abs(to_fraction(ref) - to_fraction(est.value)) <= to_fraction(est.error) + \
            Fraction(abs(to_fraction(ref))) * Fraction(10) ** -(2 * av.dps - 2), name


@pytest.mark.parametrize("sf", ["1.7", "2.6", "5.3"])
def test_printed_balls_hold_the_double_precision_solution(sf):
    """dps 20 certified against slump.avalanche at dps 40, failure to t_d*."""
    av = certify_avalanche(sf, dps=DPS, arrest=False)
    assert "ta" not in av.quantities and set(av.quantities) == set(QUANTITIES[:8])
    _check_against(av, slump.avalanche(sf, dps=2 * DPS))


def test_arrest_balls_hold_the_double_precision_solution():
    """t_a*, S_a* certified at 12 digits against slump.avalanche at 24 (S_f* = 2.6)."""
    av = certify_avalanche("2.6", dps=12)
    assert set(av.quantities) == set(QUANTITIES)
    assert av.arrest.steps > 0 and av.arrest.length > 10
    _check_against(av, slump.avalanche("2.6", dps=24))


@pytest.mark.slow
@pytest.mark.parametrize("sf, dps, arrest", [("25", 30, False), ("2.6", 50, False),
                                             ("1.7", 20, True), ("5.3", 20, True)])
def test_printed_balls_hold_the_double_precision_solution_slow(sf, dps, arrest):
    """A brittle slope (41 certified roots) at dps 30, 2.6 at dps 50, and the arrest at
    1.7 and 5.3 (dps 20), against twice the digits."""
    _check_against(certify_avalanche(sf, dps=dps, arrest=arrest),
                   slump.avalanche(sf, dps=2 * dps))


def test_arrest_certified_past_51_digits():
    """At 60 digits (the validated arrest once stalled above 51) the certified avalanche
    of S_f* = 3 holds slump.avalanche at 120 digits, every ball tight."""
    _check_against(certify_avalanche("3", dps=60), slump.avalanche("3", dps=120))


@pytest.mark.slow
@pytest.mark.parametrize("sf", ["2.5", "3.7"])
def test_arrest_certified_at_100_digits(sf):
    """At 100 digits, the certified avalanche holds slump.avalanche at 200 digits.
    Runtime: about 30 s each."""
    _check_against(certify_avalanche(sf, dps=100), slump.avalanche(sf, dps=200))


def test_regime_must_be_proven_underdamped():
    """S_f* ≤ 1 has no avalanche; 1.3 < S_c is overdamped (no complex pair): refused as
    bad input, decided exactly against the certified upper bound of S_c."""
    with pytest.raises(InputError, match="no avalanche"):
        certify_avalanche("1", dps=DPS)
    with pytest.raises(InputError, match="S_f\\* = 1.3 ≤ S_c"):
        certify_avalanche("1.3", dps=DPS)


def test_brittle_slope_needing_too_many_modes_is_refused():
    """S_f* = 1000: t_d* − t_e* ≈ 0.012, so the exterior modes are negligible only beyond
    |λ| ≈ 1.6e3 at 20 digits, more than 200 roots (λ_n ≈ 0.037 n²): refused at once."""
    with pytest.raises(CheckFailed, match="too many modes"):
        certify_avalanche("1000", dps=DPS, arrest=False)


def test_too_close_to_critical_damping_is_refused():
    """S_c + 1e-8: t_d* ≈ 7.9e3, the scan that proves γ* > 0 before it is refused."""
    sc = slump.critical(dps=40).sf_crit.value
    with pytest.raises(CheckFailed, match="too close to S_c"):
        certify_avalanche(mpmath.nstr(sc + mpmath.mpf("1e-8"), 40), dps=DPS)


def test_just_above_critical_damping_is_certified():
    """S_c + 1e-4: t_d* ≈ 79.8 (README: t_d* − t_e* ≈ π/(a ε^{1/2}) + K with
    a = 3.9554674, K = −0.5709208), certified with a few thousand positivity steps."""
    sc = slump.critical(dps=40).sf_crit.value
    sf = mpmath.nstr(sc + mpmath.mpf("1e-4"), 40)
    av = certify_avalanche(sf, dps=DPS, arrest=False)
    tau = av.quantities["td"].value - av.quantities["te"].value
    assert abs(tau - (math.pi / (3.9554674 * 1e-2) - 0.5709208)) < 0.01
    _check_against(av, slump.avalanche(sf, dps=2 * DPS))


def _manufactured(weights, rates):
    """A BallSeries whose γ* is Re Σ w e^{−λτ} exactly (no exterior modes)."""
    series = object.__new__(BallSeries)
    series.lam = [acb(*r) for r in rates]
    series.weights = {"gamma": [acb(w) for w in weights]}
    series.excess = {"gamma": arb(0)}
    series.R = arb(10**6)
    return series


def test_first_zero_of_a_manufactured_series():
    """γ* = e^{−τ/10} cos τ: the first zero is π/2.  Started near 3π/2 (an upward
    crossing) or near 5π/2 (a later downward one) the proof must fail."""
    series = _manufactured([0.5, 0.5], [(0.1, 1), (0.1, -1)])
    with workprec(200):
        onset = first_zero(series, 1.5)
        assert onset.tau.contains(arb.pi() / 2)
        assert onset.tau.rad() < arb(10) ** -50
        with pytest.raises(CheckFailed, match="not a downward crossing"):
            first_zero(series, 4.7)
        with pytest.raises(CheckFailed, match="could not be proven"):
            first_zero(series, 7.8)


def test_sum_rule_tail_matches_the_next_modes():
    """The exterior sum Σ_{n>k}|C_n| given by the sum rule S*(0) = 1 is at least the next
    30 mpmath coefficients' sum and exceeds it by less than their own size (|C_n| decays
    like λ_n^{-4})."""
    av = certify_avalanche("2.6", dps=DPS, arrest=False)
    k = len(av.roots.modes)
    with workprec(av.roots.bits):
        excess = BallSeries(av.roots).excess["S"]
    more = slump.roots("2.6", k + 30, dps=DPS).modes[k:]
    partial = sum(abs(m.C.value) for m in more)
    assert 0 < float(excess) - float(partial) < float(partial)


def test_threads_give_the_same_balls():
    """Two certificates computed at once in threads (different precisions) equal the ones
    computed one after the other, and flint's precision is left as it was."""
    before = flint.ctx.prec
    sequential = {d: certify_avalanche("2.6", dps=d, arrest=False).quantities
                  for d in (20, 26)}
    results = {}

    def run(d):
        results[d] = certify_avalanche("2.6", dps=d, arrest=False).quantities

    threads = [threading.Thread(target=run, args=(d,)) for d in (20, 26)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == sequential
    assert flint.ctx.prec == before


def test_arrest_coefficients_match_the_generated_right_hand_sides():
    """The Taylor coefficients of series.proof.arrest (Newton's iteration in balls,
    series.model.detrainment.arb_newton, mapped to (t, S, P = S w)) equal those from term-by-term
    arb_series arithmetic on the generated arrest_* right-hand sides in (t, S, w), to 40 digits, for
    30 orders."""
    from flint import arb_series
    from slump.eigen.arb import ARB
    from slump.series.proof.arrest import _taylor
    from slump.symbolic import generated as gen

    order = 30
    with workprec(200):
        cap, flint.ctx.cap = flint.ctx.cap, order + 2
        try:
            S0, w0, s0 = arb(-1), arb("9.84"), arb("0.3")
            constants = [arb("1.56"), arb("3.647"), arb("0.1212")]
            ours = _taylor([arb(0), S0, S0 * w0] + constants, s0, order, arb("0.5"))
            ref = [[arb(0)], [S0], [w0]]
            for n in range(order):
                length = n + 1
                decay = arb_series([(-s0).exp()], prec=length) * arb_series(
                    [0, -1], prec=length).exp()
                S, w = (arb_series(c, prec=length) for c in ref[1:])
                phi, psi, ubd = constants
                rates = (-gen.arrest_dt_dxi(ARB, S, w, ubd * decay, phi, psi),
                         -gen.arrest_dS_dxi(ARB, S, w, ubd * decay, phi, psi),
                         -gen.arrest_dw_dxi(ARB, S, w, phi, psi))
                for c, r in zip(ref, rates):
                    coeffs = r.coeffs()
                    c.append((coeffs[n] if n < len(coeffs) else arb(0)) / (n + 1))
            P = (arb_series(ref[1], prec=order + 1) * arb_series(ref[2], prec=order + 1)).coeffs()
            for mine, theirs in zip(ours[:3], (ref[0], ref[1], P)):
                for a, b in zip(mine, theirs):
                    assert abs(a - b) <= arb(10) ** -40 * (abs(b) + arb(10) ** -30)
        finally:
            flint.ctx.cap = cap


def test_examples():
    """The Examples section of certify_avalanche runs (values from the library itself,
    checked above against the independent solver)."""
    import doctest

    import slump.series.proof.avalanche as module

    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
