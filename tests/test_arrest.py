"""The detrainment stage to arrest (series.model.detrainment.arrest): values, estimates, states.

References, each test names its own:

* ``tests/data/arrest_gbs.json``: t_a*, S_a* by the Gragg–Bulirsch–Stoer extrapolation
  integrator that the Taylor integrator replaced, at 40 digits, from exactly stated starts
  (five S_f*, one 1e-6 above critical damping);
* runs of the integrator itself at more digits, and with perturbed inputs (central
  differences for the sensitivities);
* the local analysis at arrest (symbolic.detrainment.check_arrest): w -> w* at the rate
  5(4φ-5)/(3φ), dū*/dt* -> (3/5) S_a*.
"""

import json
import pathlib

import mpmath
import pytest
from slump.eigen.accuracy import Accuracy
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.estimate import Estimate
from slump.eigen.float64 import FLOAT64
from slump.series.model.avalanche import solve
from slump.series.model.detrainment import arrest as detrainment
from slump.series.model.detrainment.arrest import DetrainmentStart, check_start, integrate
from slump.symbolic import generated as gen

DATA = json.loads((pathlib.Path(__file__).parent / "data" / "arrest_gbs.json").read_text())
CASES = {c["sf"]: c for c in DATA["cases"]}
REF = mpmath.MPContext()
REF.dps = 60


def start(case, relative=0, shift=None):
    """The case's start (45-digit decimals) with relative errors ``relative``; ``shift``
    moves every input by +relative (all the same way) for a perturbed run."""
    out = {}
    for name, text in CASES[case]["start"].items():
        value = REF.mpf(text)
        error = abs(value) * REF.mpf(relative)
        out[name] = Estimate(value + (error if shift else 0), error)
    return DetrainmentStart(**out)


def reference(case):
    c = CASES[case]
    return REF.mpf(c["ta"]), REF.mpf(c["Sa"]), REF.mpf(c["ta_error"]), REF.mpf(c["Sa_error"])


def rel(a, b):
    return abs(REF.mpf(a) - REF.mpf(b)) / abs(REF.mpf(b))


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("dps", [30, detrainment.NEWTON_DPS + 5])
def test_against_gbs(case, dps):
    """From exact starts, t_a* and S_a* at 30 digits (recurrences) and at NEWTON_DPS + 5
    (Newton's iteration) agree with the 40-digit GBS reference to within the two claimed
    errors, and to 10^-(min(dps, 40) + 2) relative (the reference's own error is about
    1e-43); the claimed errors (numerical only: exact inputs) are at most 10^-(dps+3)."""
    arrest = integrate(start(case), Accuracy.of(dps=dps), None)
    ta, Sa, ta_err, Sa_err = reference(case)
    for got, want, err in ((arrest.ta, ta, ta_err), (arrest.Sa, Sa, Sa_err)):
        assert abs(got.value - want) <= got.error + err
        assert rel(got.value, want) <= mpmath.mpf(10) ** -(min(dps, 40) + 2)
        assert got.error <= mpmath.mpf(10) ** -(dps + 3) * abs(want)


@pytest.mark.parametrize("case", list(CASES))
def test_float64_backend_against_gbs(case):
    """The float64 backend (rtol 1e-12, the Taylor recurrences in float64) from the same
    exact starts: true error ≤ claimed error ≤ rtol/10 (both quantities: the claim is a
    sum of rounding bounds over the steps), and the true error below 1e-14 relative."""
    arrest = integrate(start(case), Accuracy.of(rtol=1e-12), FLOAT64)
    assert arrest.backend == "float64"
    ta, Sa, _, _ = reference(case)
    for got, want in ((arrest.ta, ta), (arrest.Sa, Sa)):
        assert abs(got.value - want) <= got.error
        assert got.error <= 1e-13 * abs(want)
        assert rel(got.value, want) <= 1e-14


@pytest.mark.parametrize("case, backend", [
    ("3.0", "mpmath"), ("Sc+1e-6", "float64"),
    pytest.param("3.0", "float64", marks=pytest.mark.slow),
    pytest.param("Sc+1e-6", "mpmath", marks=pytest.mark.slow)])
def test_input_errors_propagated_tightly(case, backend):
    """The claimed errors of t_a*, S_a* from input errors of 1e-20 (mpmath, 30 digits) or
    1e-13 (float64) relative: moving every input by its error one way at a time (central
    differences at 40 digits) changes t_a*, S_a* by Δ_i; Σ|Δ_i| ≤ claimed ≤ 1.05 Σ|Δ_i|
    + the numerical part (first-order propagation with the sensitivities of the
    variational equations: honest and within 5 %)."""
    relative = "1e-13" if backend == "float64" else "1e-20"
    acc = Accuracy.of(rtol=1e-12) if backend == "float64" else Accuracy.of(dps=30)
    claimed = integrate(start(case, relative), acc, FLOAT64 if backend == "float64" else None)
    exact = start(case)
    total = {"ta": 0, "Sa": 0}
    for name in detrainment.INPUTS:
        moved = []
        for sign in (1, -1):
            fields = {n: getattr(exact, n) for n in detrainment.INPUTS}
            e = fields[name]
            fields[name] = Estimate(e.value + sign * abs(e.value) * REF.mpf(relative), 0)
            moved.append(integrate(DetrainmentStart(**fields), Accuracy.of(dps=40), None))
        for q in total:
            total[q] += abs(getattr(moved[0], q).value - getattr(moved[1], q).value) / 2
    base = integrate(exact, acc, FLOAT64 if backend == "float64" else None)
    for q in total:
        numerical = getattr(base, q).error
        assert total[q] <= getattr(claimed, q).error
        assert getattr(claimed, q).error <= REF.mpf("1.05") * total[q] + numerical, q


def test_decay_at_arrest():
    """Along a 30-digit run (S_f* = 3): w - w*(S) decays at the rate 5(4φ-5)/(3φ)
    (gen.arrest_rate) between s = 8 and s = 16 (log-slope to 2e-3 relative), and
    (t_a* - t*(s))/ū*(s) tends to -5/(3 S_a*) (dū*/dt* -> (3/5)S_a*), to 1e-6 at s = 16."""
    arrest = integrate(start("3.0"), Accuracy.of(dps=30), None)
    path = arrest._path
    phi = path.phi

    def gap(s):
        y, _, _ = path._main_at(path.ctx.mpf(s))
        return y, abs(y[detrainment.W] - gen.arrest_w_star(path.ctx, y[detrainment.S], phi,
                                                           path.psi))

    (_, g8), (y16, g16) = gap(8), gap(16)
    slope = (mpmath.log(g8) - mpmath.log(g16)) / 8
    assert abs(slope / gen.arrest_rate(path.ctx, phi) - 1) <= 2e-3
    ratio = (path.T - y16[detrainment.T]) / y16[detrainment.UB]
    assert abs(ratio / (-5 / (3 * path.sigma)) - 1) <= 1e-6


def test_states_along_the_stage():
    """state_at (S_f* = 3, 25 digits, inputs with relative errors 1e-18): at t_d* the start
    (S_d*, h_e*, ū_d*) within its errors; h*, ū* decrease and S* decreases on a grid of
    t*; at and after t_a* the rest state (S_a*, 0, 0); against a 45-digit run whose inputs
    are moved by their errors, every state (including 1e-9 before t_a*, where dh*/dt* is
    large) lies within the claimed errors, which stay below 1e-15 relative to the start's
    scale on the grid."""
    st = start("3.0", "1e-18")
    arrest = integrate(st, Accuracy.of(dps=25), None)
    moved = integrate(start("3.0", "1e-18", shift=True), Accuracy.of(dps=45), None)
    td, ta = st.td.value, arrest.ta.value
    S0, h0, u0 = arrest.state_at(td)
    for got, want in ((S0, st.Sd), (h0, st.he), (u0, st.ubd)):
        assert abs(got.value - want.value) <= got.error + want.error
    times = [td + (ta - td) * mpmath.mpf(k) / 20 for k in range(1, 20)] + [ta - mpmath.mpf("1e-9")]
    previous = None
    for t in times:
        here, there = arrest.state_at(t), moved.state_at(t)
        for a, b, scale in zip(here, there, (st.Sd.value, st.he.value, st.ubd.value)):
            assert abs(a.value - b.value) <= a.error, t
            assert a.error <= 1e-15 * abs(scale) or t == times[-1]
        if previous is not None:
            assert here[0].value < previous[0].value and here[1].value < previous[1].value
            assert here[2].value < previous[2].value
        previous = here
    for t in (ta, ta + 1):
        S, h, u = arrest.state_at(t)
        assert S.value == arrest.Sa.value and h.value == 0 and u.value == 0


def test_float64_states():
    """state_at on the float64 backend agrees with the 30-digit run within its errors at
    the midpoint of the stage."""
    fl = integrate(start("2.2"), Accuracy.of(rtol=1e-10), FLOAT64)
    mp = integrate(start("2.2"), Accuracy.of(dps=30), None)
    t = (fl.ta.value + start("2.2").td.value) / 2
    for a, b in zip(fl.state_at(t), mp.state_at(t)):
        assert abs(a.value - b.value) <= a.error + b.error


def test_bad_starts():
    """check_start: S_d* ≥ 0, ū_d* ≤ 0, φ ≤ 5/4 or φ ≥ 2 raise CheckFailed; an accuracy that is
    not an Accuracy raises InputError; a time before t_d* raises InputError."""
    good = start("3.0")
    for field, value in (("Sd", 0.1), ("ubd", -1), ("phi", 1.25), ("phi", 2)):
        bad = DetrainmentStart(**{**good.__dict__, field: Estimate(REF.mpf(value), 0)})
        with pytest.raises(CheckFailed):
            check_start(bad)
        with pytest.raises(CheckFailed):
            integrate(bad, Accuracy.of(dps=20), None)
    with pytest.raises(InputError):
        integrate(good, 20, None)
    arrest = integrate(good, Accuracy.of(dps=20), None)
    with pytest.raises(InputError):
        arrest.state_at(good.td.value - 1)


def test_private_precision():
    """The result does not depend on the global mpmath precision (private contexts): under
    mpmath.workdps(8) and at the default 15 digits the 30-digit run gives the same values
    and errors, exactly."""
    a = integrate(start("4.6"), Accuracy.of(dps=30), None)
    with mpmath.workdps(8):
        b = integrate(start("4.6"), Accuracy.of(dps=30), None)
    assert (a.ta, a.Sa) == (b.ta, b.Sa)
    assert (a.ta.error, a.Sa.error) == (b.ta.error, b.Sa.error)


def test_float64_stays_at_rtol_1e12():
    """solve(S_f* = 3, rtol 1e-12) ends on the float64 backend: the a-posteriori estimates
    of t_a*, S_a* (about 2e-13) do not force the mpmath backend any more."""
    av = solve("3.0", 1e-12)
    assert av.backend == "float64"
    assert av.errors()["Sa"] <= 1e-12 and av.errors()["ta"] <= 1e-12


def test_counters():
    """The work counters: one expansion per step, order + 1 recurrence passes each."""
    arrest = integrate(start("3.0"), Accuracy.of(dps=20), None)
    assert arrest.series_evaluations == arrest.steps > 10
    assert arrest.rhs_evaluations == arrest.steps * (arrest.order + 1)
    assert arrest.sensitivity_steps > 5 and "steps=" in repr(arrest)


@pytest.mark.parametrize("phi", ["1.27", "1.6", "1.99"])
def test_shape_factor_range(phi):
    """Synthetic starts across 5/4 < φ < 2 (slow approach to w* near 5/4, fast near 2):
    at rtol 1e-12 (float64) and 20 digits the true errors against a 50-digit run of the
    same start are within the claimed ones, and the claims below the accuracy asked for."""
    st = DetrainmentStart(*(Estimate(REF.mpf(v), 0) for v in
                            ("1.2", "-1.1", "1.25", "0.15", phi, "3.6")))
    ref = integrate(st, Accuracy.of(dps=50), None)
    for acc, ctx in ((Accuracy.of(rtol=1e-12), FLOAT64), (Accuracy.of(dps=20), None)):
        arrest = integrate(st, acc, ctx)
        for q in ("ta", "Sa"):
            got, want = getattr(arrest, q), getattr(ref, q).value
            assert abs(got.value - want) <= got.error <= REF.mpf(acc.target) * abs(want), q
