"""One avalanche from failure to arrest (series.model.avalanche): hand-offs, balances, Table 2.

Sources: the closed forms of §3.1 (entrainment), the balance laws (3.18)-(3.19), (3.32)-
(3.34) checked by finite differences and quadrature, the paper's Table 2 (compared after
rounding to the printed digits), and a second run at dps 25 (reference for dps 15).

Discrepancies with Table 2 in exact mode (recorded; ours asserted, printed values kept):

* S_f* = 2.2: t_a* = 1.696002590… (paper 1.692).
* S_f* = 3.0: S_d* = −1.1084760… (paper −1.109), q_d* = 0.1915791… (paper 0.191),
  t_a* = 1.3949726… (paper 1.391).
  The printed t_d* agrees with ours for both rows.  Paper mode (two-term sampling
  (3.29)-(3.30), series.model.bypass.paper) reproduces the printed S_d*, q_d* for 3.0 (tested
  below);
  t_a* is off by 0.004 in both modes and both rows — unexplained.
"""

import mpmath
import pytest
from slump.eigen.errors import InputError
from slump.series.model.avalanche import Avalanche
from slump.series.model.bypass.sums import Series
from slump.symbolic import generated as gen

DELTA = mpmath.mpf("1e-3")


@pytest.fixture(scope="module")
def av22():
    return Avalanche("2.2", dps=15)


@pytest.fixture(scope="module")
def av30():
    return Avalanche("3.0", dps=15)


@pytest.fixture(scope="module")
def av14():
    return Avalanche("1.4", dps=15)


@pytest.fixture(scope="module")
def av22_25():
    """The dps-25 reference run for S_f* = 2.2 (a few seconds)."""
    return Avalanche("2.2", dps=25)


@pytest.fixture(scope="module")
def av30_25():
    """The dps-25 reference run for S_f* = 3.0."""
    return Avalanche("3.0", dps=25)


FIELDS = ("S", "q", "h", "gamma_b", "u_s")


def _values(state):
    return {k: getattr(state, k).value for k in FIELDS}


def rounded_as(value, printed):
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return f"{float(value):.{decimals}f}"


# --- regimes ----------------------------------------------------------------------

@pytest.mark.parametrize("sf", ["0.5", "1", "1.0"])
def test_no_avalanche_for_sf_at_most_one(sf):
    """S_f* ≤ 1: regime "none" (paper §3: no oversteepening, no avalanche), a defined
    result: no stage times, rest at every t with S* = S_f*, and no root search ran."""
    av = Avalanche(sf, dps=15)
    assert av.regime == "none"
    assert av.te is None and av.td is None and av.ta is None and av.Sa is None
    st = av.state_at(1)
    assert st.stage == "rest" and st.q.value == 0 and st.S.value == mpmath.mpf(sf)
    assert "roots" not in av.ran


def test_overdamped_sf_14(av14):
    """S_f* = 1.4 < S_f,crit* ≈ 1.4976 (paper §3.2): regime "overdamped", no detrainment
    (t_d* None, φ None), t_a* = ∞ and S_a* = 0 (Table 2 row 1, '—', ∞, 0); the bypass
    stage lasts for ever with q* > 0 (orbit stays in the upper half-plane, §3.2)."""
    assert av14.regime == "overdamped"
    assert av14.td is None and av14.Sd is None and av14.phi is None
    assert av14.ta.value == mpmath.inf and av14.Sa.value == 0
    st = av14.state_at(6)
    assert st.stage == "bypass" and st.q.value > 0 and st.gamma_b.value > 0


def test_underdamped_regimes(av22, av30):
    """S_f* = 2.2 and 3.0 > S_f,crit*: regime "underdamped" (paper §3.2)."""
    assert av22.regime == "underdamped" and av30.regime == "underdamped"


def test_lazy_stages():
    """The entrainment closed forms never trigger the root finder (the solution object is
    lazy, docs/method.md: ``Avalanche.ran`` lists what ran); exact list comparison of
    ``ran``."""
    av = Avalanche("3.0", dps=15)
    assert av.ran == []
    _ = av.te, av.qe, av.he
    assert av.ran == ["entrainment"]


@pytest.mark.parametrize("kwargs", [
    {"sf": "3.0", "dps": 3}, {"sf": "3.0", "dps": 15, "variant": "foo"},
    {"sf": float("nan"), "dps": 15}, {"sf": "abc", "dps": 15}, {"sf": 3j, "dps": 15},
])
def test_bad_input(kwargs):
    """Invalid arguments raise InputError at construction (README, "Bad input and exit
    codes")."""
    with pytest.raises(InputError):
        Avalanche(**kwargs)


# --- Table 2 ------------------------------------------------------------------------

#: (S_f*, attribute, printed, ours-if-the-print-differs)
TABLE2 = [
    ("1.4", "te", "1.016", None), ("1.4", "qe", "0.095", None),
    ("2.2", "te", "0.772", None), ("2.2", "qe", "0.375", None), ("2.2", "td", "1.547", None),
    ("2.2", "Sd", "-0.453", None), ("2.2", "qd", "0.045", None), ("2.2", "phi", "1.57", None),
    ("2.2", "psi", "3.70", None), ("2.2", "ta", "1.692", "1.696"),
    ("2.2", "Sa", "-0.474", None),
    ("3.0", "te", "0.680", None), ("3.0", "qe", "0.709", None), ("3.0", "td", "1.197", None),
    ("3.0", "Sd", "-1.109", "-1.108"), ("3.0", "qd", "0.191", "0.192"),
    ("3.0", "phi", "1.55", None), ("3.0", "psi", "3.59", None),
    ("3.0", "ta", "1.391", "1.395"), ("3.0", "Sa", "-1.228", None),
]


@pytest.mark.parametrize("sf, name, printed, ours", TABLE2,
                         ids=[f"{e[0]}-{e[1]}" for e in TABLE2])
def test_table2_exact_mode(av14, av22, av30, sf, name, printed, ours):
    """Table 2 of the paper, exact mode at dps 15, after rounding to the printed digits
    (exact string match).  Where exact mode differs from the print (``ours`` given; see
    the module docstring) our rounded value is asserted and must differ from the print."""
    av = {"1.4": av14, "2.2": av22, "3.0": av30}[sf]
    value = getattr(av, name).value
    if ours is None:
        assert rounded_as(value, printed) == printed
    else:
        assert rounded_as(value, ours) == ours
        assert rounded_as(value, printed) != printed


#: paper mode (two-term t_d estimate (3.30) and two-term sampling, series.model.bypass.paper)
TABLE2_PAPER = [
    ("2.2", "td", "1.547", None), ("2.2", "Sd", "-0.453", None), ("2.2", "qd", "0.045", None),
    ("2.2", "phi", "1.57", None), ("2.2", "psi", "3.70", None),
    ("2.2", "ta", "1.692", "1.696"), ("2.2", "Sa", "-0.474", None),
    ("3.0", "td", "1.197", None), ("3.0", "Sd", "-1.109", None), ("3.0", "qd", "0.191", None),
    ("3.0", "phi", "1.55", None), ("3.0", "psi", "3.59", None),
    ("3.0", "ta", "1.391", "1.395"), ("3.0", "Sa", "-1.228", None),
]


@pytest.fixture(scope="module")
def paper_runs():
    return {sf: Avalanche(sf, dps=15, variant="paper") for sf in ("2.2", "3.0")}


@pytest.mark.parametrize("sf, name, printed, ours", TABLE2_PAPER,
                         ids=[f"{e[0]}-{e[1]}" for e in TABLE2_PAPER])
def test_table2_paper_mode(paper_runs, sf, name, printed, ours):
    """Table 2 in paper mode, rounded to the printed digits (exact string match): the
    shortcuts reproduce the printed S_d*, q_d* for S_f* = 3.0 that exact mode misses
    (−1.10872…, 0.19137…).  t_a* is off in both modes (2.2: 1.696 vs 1.692; 3.0: 1.395 vs
    1.391) — unexplained, recorded; ours asserted and must differ from the print."""
    value = getattr(paper_runs[sf], name).value
    if ours is None:
        assert rounded_as(value, printed) == printed
    else:
        assert rounded_as(value, ours) == ours
        assert rounded_as(value, printed) != printed


def test_ta_22_true_value(av22):
    """t_a* for S_f* = 2.2 is 1.6960025904109… (digits from the dps-25 run; paper prints
    1.692, recorded only); tolerance: the dps-15 error estimate, which must be < 1e-10."""
    ref = mpmath.mpf("1.696002590410937")
    assert av22.ta.error < 1e-10
    assert abs(av22.ta.value - ref) <= av22.ta.error + 1e-15


@pytest.mark.parametrize("name", ["td", "Sd", "qd", "phi", "psi", "ta", "Sa"])
def test_dps15_agrees_with_dps25_22(av22, av22_25, name):
    """Each quantity at dps 15 agrees with the dps-25 run to the sum of the two error
    estimates (reference: dps-25 run), and the dps-15 estimate is below the accuracy goal
    at dps 15: 1e-10 relative for t_a*, S_a*, 1e-12 for the others."""
    a, b = getattr(av22, name), getattr(av22_25, name)
    with mpmath.workdps(30):
        assert abs(a.value - b.value) <= a.error + b.error, (name, a, b)
    goal = 1e-10 if name in ("ta", "Sa") else 1e-12
    assert a.error <= goal * abs(a.value)


@pytest.mark.parametrize("name", ["td", "Sd", "qd", "phi", "psi", "ta", "Sa"])
def test_dps15_agrees_with_dps25_30(av30, av30_25, name):
    """As above for S_f* = 3.0 (reference: dps-25 run)."""
    a, b = getattr(av30, name), getattr(av30_25, name)
    with mpmath.workdps(30):
        assert abs(a.value - b.value) <= a.error + b.error, (name, a, b)
    goal = 1e-10 if name in ("ta", "Sa") else 1e-12
    assert a.error <= goal * abs(a.value)


def test_ta_30_true_value(av30):
    """t_a* for S_f* = 3.0 is 1.3949725535458… (digits from the dps-25 run; paper prints
    1.391, recorded only); tolerance: the dps-15 error estimate."""
    ref = mpmath.mpf("1.394972553545807")
    assert abs(av30.ta.value - ref) <= av30.ta.error + 1e-15


# --- hand-offs ------------------------------------------------------------------------

def test_continuity_at_te(av30):
    """S*, q*, h*, γ*, u*(0) are continuous at t_e* (S_f* = 3.0): the entrainment closed
    form at t_e* − δ and the bypass series at t_e* + δ (δ = 1e-3) differ by at most
    2δ·(largest one-sided slope)·1.5 + 1e-12, the slopes taken from t_e* − δ → t_e* on
    the closed-form side and t_e* + δ → t_e* + 2δ on the series side.  Sharper: the
    one-sided linear extrapolations to t_e* agree to 2e-4·max(1, |X|) (second-order
    remainder; γ* has a derivative jump but no value jump).  Exact at t_e*: S* = 1,
    h* = h_e*, γ* = h_e*^{1/2} (3.17), u*(0) = (2/3)h_e*^{3/2} (3.21b)."""
    te = av30.te.value
    at = {k: _values(av30.state_at(te + k * DELTA)) for k in (-1, 0, 1, 2)}
    assert av30.state_at(te - DELTA).stage == "entrainment"
    assert av30.state_at(te + DELTA).stage == "bypass"
    h = av30.he.value
    assert abs(at[0]["S"] - 1) < 1e-14
    assert abs(at[0]["h"] - h) < 1e-14
    assert abs(at[0]["gamma_b"] - mpmath.sqrt(h)) < 1e-14
    assert abs(at[0]["u_s"] - 2 * h ** 1.5 / 3) < 1e-14
    for k in FIELDS:
        left = (at[0][k] - at[-1][k]) / DELTA
        right = (at[2][k] - at[1][k]) / DELTA
        jump = abs(at[1][k] - at[-1][k])
        assert jump <= 2 * DELTA * max(abs(left), abs(right)) * 1.5 + 1e-12, (k, jump)
        left_limit = at[0][k]
        right_limit = 2 * at[1][k] - at[2][k]
        assert abs(left_limit - right_limit) <= 2e-4 * max(1, abs(left_limit)), (k,)


def test_continuity_at_td(av30):
    """S*, q*, h*, u*(0) are continuous and γ* → 0 at t_d* (S_f* = 3.0): bypass series at
    t_d* − δ, t_d* − 2δ and the detrainment integrator at t_d* + δ, t_d* + 2δ (δ = 1e-3);
    the jump test and the extrapolation test of test_continuity_at_te (tolerance
    2e-4·max(1,|X|)); at t_d* itself the bypass γ* is 0 to its error and S*, q*
    equal S_d*, q_d*."""
    td = av30.td.value
    at = {k: _values(av30.state_at(td + k * DELTA)) for k in (-2, -1, 1, 2)}
    assert av30.state_at(td - DELTA).stage == "bypass"
    assert av30.state_at(td + DELTA).stage == "detrainment"
    on = av30.state_at(td)
    assert abs(on.gamma_b.value) <= on.gamma_b.error + 1e-14
    assert abs(on.S.value - av30.Sd.value) <= 1e-13
    assert abs(on.q.value - av30.qd.value) <= 1e-13
    for k in FIELDS:
        left = (at[-1][k] - at[-2][k]) / DELTA
        right = (at[2][k] - at[1][k]) / DELTA
        jump = abs(at[1][k] - at[-1][k])
        assert jump <= 2 * DELTA * max(abs(left), abs(right)) * 1.5 + 1e-12, (k, jump)
        left_limit = 2 * at[-1][k] - at[-2][k]
        right_limit = 2 * at[1][k] - at[2][k]
        assert abs(left_limit - right_limit) <= 2e-4 * max(1, abs(left_limit)), (k,)


# --- balances -------------------------------------------------------------------------

def _central(av, name, t, d):
    return (getattr(av.state_at(t + d), name).value
            - getattr(av.state_at(t - d), name).value) / (2 * d)


@pytest.mark.parametrize("frac", ["0.3", "0.7"])
def test_slope_balance_bypass(av30, frac):
    """dS*/dt* = −8q* (3.18) in the bypass stage of S_f* = 3.0 at t = t_e + frac·(t_d − t_e),
    by a central difference of state_at with step 1e-4 (remainder ≈ 1e-8·|S'''|);
    tolerance 1e-6 relative to 8|q*|."""
    te, td = av30.te.value, av30.td.value
    t = te + mpmath.mpf(frac) * (td - te)
    q = av30.state_at(t).q.value
    dS = _central(av30, "S", t, mpmath.mpf("1e-4"))
    assert abs(dS + 8 * q) <= 1e-6 * 8 * abs(q), (dS, q)


@pytest.mark.parametrize("frac", ["0.2", "0.6"])
def test_balances_detrainment(av30, frac):
    """In the detrainment stage (S_f* = 3.0, t = t_d + frac·(t_a − t_d)): dS*/dt* = −8q*
    (3.32), d(h ū)/dt* = h*S* (3.33) and d(½φhū² + S²/16)/dt* = −ψū²/h^{1/2} (3.34 with
    (3.32)), each by a central difference with step 1e-4 of state_at; tolerance 1e-6
    relative (float trajectory at dps 15: noise ≈ 1e-13/1e-4)."""
    td, ta = av30.td.value, av30.ta.value
    t = td + mpmath.mpf(frac) * (ta - td)
    d = mpmath.mpf("1e-4")
    st = av30.state_at(t)
    S, q, h = st.S.value, st.q.value, st.h.value
    ub = q / h
    phi, psi = av30.phi.value, av30.psi.value
    assert abs(_central(av30, "S", t, d) + 8 * q) <= 1e-6 * 8 * abs(q)
    assert abs(_central(av30, "q", t, d) - h * S) <= 1e-6 * abs(h * S)

    def energy(tt):
        s = av30.state_at(tt)
        return gen.detr_energy(mpmath.mp, s.S.value, s.h.value, s.q.value / s.h.value, phi)

    rate = (energy(t + d) - energy(t - d)) / (2 * d)
    want = -psi * ub**2 / mpmath.sqrt(h)
    assert abs(rate - want) <= 1e-6 * abs(want), (rate, want)


def test_detrainment_energy_decreases(av30):
    """½φhū² + S*²/16 decreases strictly along the detrainment stage (energy (3.34) with
    ψ > 0), sampled at 8 times in [t_d*, t_d* + 0.8(t_a* − t_d*)] (S_f* = 3.0)."""
    td, ta = av30.td.value, av30.ta.value
    phi = av30.phi.value
    energies = []
    for i in range(8):
        s = av30.state_at(td + (ta - td) * mpmath.mpf(i) / 10 + mpmath.mpf("1e-6"))
        energies.append(gen.detr_energy(mpmath.mp, s.S.value, s.h.value,
                                        s.q.value / s.h.value, phi))
    assert all(b < a for a, b in zip(energies, energies[1:], strict=False)), energies


def test_state_near_arrest(av30):
    """state_at works up to arrest (S_f* = 3.0): at t = t_d + f(t_a − t_d), f = 0.9, 0.95,
    0.99 and at t_a − 1e-3 the state is "detrainment" with 0 < h* < h_e* and S* decreasing
    in t from S_d* towards S_a* (3.32); dS*/dt* = −8q* there by a central difference with
    step 1e-5 (tolerance 1e-4 relative, checks that the time inversion is accurate); and at
    t_a − 1e-3 the arrest expansion ū* ≈ −(3/5)S_a*(t_a − t), h*^{3/2} ≈ w*ū* with
    w* = 5ψ/(S_a(5 − 4φ)) (symbolic.detrainment.check_arrest) holds to 1e-3 relative
    (observed 4e-5 and 2e-4: the expansion is first order in t_a − t).

    History: an earlier state_at raised ValueError from mpmath.findroot for t in roughly
    the last 20% of [t_d, t_a] (observed at f = 0.9 … 0.999, S_f* = 3.0 at dps 15 and
    S_f* = 2.2 at dps 25); this test caught it."""
    td, ta = av30.td.value, av30.ta.value
    Sa, phi, psi = av30.Sa.value, av30.phi.value, av30.psi.value
    times = [td + (ta - td) * mpmath.mpf(f) for f in ("0.9", "0.95", "0.99")] + [ta - DELTA]
    slopes = []
    for t in times:
        s = av30.state_at(t)
        assert s.stage == "detrainment"
        assert 0 < s.h.value < av30.he.value
        assert Sa - 1e-12 <= s.S.value <= av30.Sd.value
        slopes.append(s.S.value)
        d = mpmath.mpf("1e-5")
        dS = _central(av30, "S", t, d)
        assert abs(dS + 8 * s.q.value) <= 1e-4 * 8 * s.q.value + 1e-9, (t, dS, s.q.value)
    assert all(b <= a for a, b in zip(slopes, slopes[1:], strict=False))
    last = av30.state_at(ta - DELTA)
    ub = last.q.value / last.h.value
    ub_expected = -mpmath.mpf(3) / 5 * Sa * DELTA
    assert abs(ub - ub_expected) <= 1e-3 * ub_expected, (ub, ub_expected)
    w_star = 5 * psi / (Sa * (5 - 4 * phi))
    assert abs(last.h.value ** 1.5 - w_star * ub) <= 1e-3 * w_star * ub


def test_rest_after_arrest(av30):
    """After t_a* the layer is at rest with S* = S_a*, q* = h* = 0 (paper §3.3)."""
    s = av30.state_at(av30.ta.value + 1)
    assert s.stage == "rest" and s.S.value == av30.Sa.value and s.q.value == 0


def test_bypass_energy_balance(av30):
    """Bypass energy balance from (3.18)-(3.19): d/dτ(½h∫u²dη + S²/16) = −h^{-1/2}∫η^{1/2}u_η²dη,
    at τ = 0.3 for S_f* = 3.0 with 12 modes (a finite modal sum solves the linear system
    exactly, so this tests the modes and their coefficients, not truncation).  u from
    Series.profile, integrals by mpmath.quad, u_η and d/dτ by mpmath.diff (independent
    numerics); tolerance 1e-8 relative at dps 20, in the modes' own (private) context."""
    modes = av30.bypass.evaluators.modes(12, dps=25)
    ctx = modes.ctx
    with ctx.workdps(20):
        s = Series(modes)
        h = modes.h
        tau = ctx.mpf("0.3")

        def energy(t):
            ke = h / 2 * ctx.quad(lambda e: s.profile(e, t) ** 2, [0, 1])
            return ke + s.value("S", t) ** 2 / 16

        def dissipation(t):
            def du(e):
                return ctx.diff(lambda x: s.profile(x, t), e)
            return ctx.quad(lambda e: ctx.sqrt(e) * du(e) ** 2, [0, 1]) / ctx.sqrt(h)

        rate = ctx.diff(energy, tau)
        want = -dissipation(tau)
        assert abs(rate - want) <= mpmath.mpf("1e-8") * abs(want), (rate, want)
