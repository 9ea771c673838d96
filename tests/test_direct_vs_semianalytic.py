"""Direct solver against the semi-analytic solution (paper §3, ``series.model.avalanche``).

Entrainment (3.2)–(3.16) and bypass (3.22)–(3.30) are exact solutions of the model, so the direct
milestones and time series must agree with them within the direct solver's Richardson error bar
(the semi-analytic errors are ~1e-15).  Detrainment uses the closure (3.31): there the difference
is the closure error, which the direct solver resolves (measured at S_f = 2.2:
Δt_a = +1.14e-3, ΔS_a = +1.1e-4, both far outside the error bars of ~1e-5).
"""

import mpmath
import numpy as np
import pytest
from slump.series.direct.compare import against_semianalytic
from slump.series.direct.reference import sample_levels
from slump.series.direct.solver import Controls, Resolution
from slump.series.direct.summary import ladder, milestones, solve_levels
from slump.series.model.avalanche import Avalanche
from slump.symbolic import generated as gen

LADDER = ladder(Resolution(20, 0.04), 4)


@pytest.fixture(scope="module")
def run22():
    trajs = solve_levels(2.2, LADDER)
    return trajs, milestones(trajs), Avalanche(2.2, dps=15)


@pytest.mark.parametrize("sf", [1.6, 4.6])
def test_entrainment_milestones_match_closed_forms(sf):
    """t_e (3.16), q_e (3.9), h_e (3.7) from symbolic.generated."""
    m = milestones(solve_levels(sf, LADDER))
    ctx, s = mpmath.mp, mpmath.mpf(sf)
    for name, exact in (("te", gen.te(ctx, s)), ("qe", gen.qe(ctx, s)), ("he", gen.he(ctx, s))):
        est = getattr(m, name)
        assert abs(est.value - float(exact)) <= est.error, (name, est, exact)


def test_entrainment_and_bypass_milestones_match(run22):
    _, m, av = run22
    agreement = {a.name: a for a in against_semianalytic(m, av)}
    for name in ("te", "qe", "he", "td", "Sd", "qd"):
        assert agreement[name].within_error, agreement[name]


def test_closure_error_is_resolved(run22):
    """t_a, S_a of the closure differ from the direct ones by more than 10 error bars but by
    less than 1 % (a small but measurable closure error)."""
    _, m, av = run22
    agreement = {a.name: a for a in against_semianalytic(m, av)}
    for name in ("ta", "Sa"):
        a = agreement[name]
        assert abs(a.difference) > 10 * a.combined_error, a
        assert abs(a.difference) < 0.01 * abs(a.semi_analytic), a


def _series_agreement(run22, times):
    trajs, _, av = run22
    ref = sample_levels(trajs, times)
    for k, t in enumerate(times):
        state = av.state_at(mpmath.mpf(t))
        for field, semi in (("S", state.S), ("h", state.h), ("q", state.q),
                            ("gamma", state.gamma_b), ("u_surface", state.u_s)):
            value, err = getattr(ref.values, field)[k], getattr(ref.errors, field)[k]
            # bar: direct pointwise Richardson error + semi-analytic error + 4 ulp
            bar = err + float(semi.error) + 4 * np.finfo(float).eps * abs(value)
            assert abs(value - float(semi.value)) <= bar, (t, field, value, semi)


def test_entrainment_time_series_match(run22):
    """Times inside (0, t_e): Bagnold similarity solution (3.2), (3.6), (3.13)."""
    te = float(run22[2].te.value)
    _series_agreement(run22, np.linspace(0.05, 0.95, 7) * te)


def test_bypass_time_series_match(run22):
    """Times inside (t_e, t_d): bypass series (3.22)–(3.27) at h = h_e."""
    te, td = float(run22[2].te.value), float(run22[2].td.value)
    _series_agreement(run22, te + np.linspace(0.05, 0.95, 7) * (td - te))


def test_overdamped_has_no_detrainment():
    """S_f = 1.4: overdamped (paper Table 1); neither solution detrains."""
    av = Avalanche(1.4, dps=15)
    trajs = solve_levels(1.4, ladder(Resolution(20, 0.04), 3), Controls(t_max=15.0))
    m = milestones(trajs)
    assert av.regime == "overdamped" and av.td is None
    assert m.td is None and m.ta is None
