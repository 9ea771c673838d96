"""The stage objects behind Avalanche, and the regime decided on the exact S_f*.

References: the closed forms (3.7) h_e* = (5/8)^{1/4} (S_f* - 1)^{1/2} and (3.16)
t_e* = 2^{7/8} 5^{3/8} √π Γ(3/8) / (16 Γ(7/8) (S_f* - 1)^{1/4}), evaluated here at 80
digits from the exact S_f* - 1; S_f,crit* from find_critical(70) (its 70 digits show
that the 62-digit truncation of S_c lies below S_c, by 4.7e-63).
"""

from concurrent.futures import ThreadPoolExecutor

import mpmath
import pytest
from slump.eigen.accuracy import Accuracy
from slump.eigen.critical import find_critical
from slump.eigen.errors import InputError
from slump.eigen.inputs import read_real
from slump.series.model.avalanche import QUANTITIES, Avalanche
from slump.series.model.entrainment import Entrainment
from slump.series.model.regime import Regime

WEAK_26 = "1.00000000000000000000000001"  # 1 + 1e-26
WEAK_40 = "1." + "0" * 39 + "1"  # 1 + 1e-40


def closed_forms(excess):
    """(h_e*, t_e*) of (3.7), (3.16) for S_f* - 1 = ``excess`` (a string), at 80 digits."""
    with mpmath.workdps(80):
        e = mpmath.mpf(excess)
        he = (mpmath.mpf(5) / 8) ** 0.25 * mpmath.sqrt(e)
        te = (mpmath.mpf(2) ** (mpmath.mpf(7) / 8) * mpmath.mpf(5) ** (mpmath.mpf(3) / 8)
              * mpmath.sqrt(mpmath.pi) * mpmath.gamma(mpmath.mpf(3) / 8)
              / (16 * mpmath.gamma(mpmath.mpf(7) / 8) * e ** 0.25))
        return he, te


def within(est, truth):
    with mpmath.workdps(80):
        return abs(mpmath.mpf(est.value) - truth) <= mpmath.mpf(est.error)


# --- stage objects ----------------------------------------------------------------------
def test_entrainment_stage_from_exact_input():
    """Entrainment(sf, accuracy, ctx) with the exact 1 + 1e-26: h_e*, t_e* equal the closed
    forms within their errors, and the errors are a few roundings (≤ 1e-28 relative)."""
    acc = Accuracy.of(dps=20)
    stage = Entrainment(read_real(WEAK_26).at(acc.working_dps), acc, acc.context())
    he, te = closed_forms("1e-26")
    assert within(stage.he, he) and within(stage.te, te)
    assert stage.he.error <= 1e-28 * stage.he.value and stage.te.error <= 1e-28 * stage.te.value


def test_regime_object_uses_all_digits():
    """Regime on the exact input: 1 + 1e-40 asked for 10 digits is an avalanche."""
    acc = Accuracy.of(dps=10)
    assert Regime(read_real(WEAK_40), acc, []).name == "overdamped"
    assert Regime(read_real("1.0"), acc, []).name == "none"
    assert Regime(read_real("3"), acc, []).name == "underdamped"


# --- weak avalanches S_f* → 1+ ----------------------------------------------------------
@pytest.mark.parametrize(("sf", "excess", "dps"), [(WEAK_26, "1e-26", None),
                                                   (WEAK_40, "1e-40", None),
                                                   (WEAK_40, "1e-40", 10)])
def test_weak_avalanche_solves_and_matches_closed_forms(sf, excess, dps):
    """1 + 1e-26 and 1 + 1e-40 (default dps, and 1 + 1e-40 at dps 10): overdamped, h_e*
    and t_e* are the closed forms (3.7), (3.16) within their errors, no detrainment and
    t_a* = ∞."""
    av = Avalanche(sf, dps=dps)
    assert av.regime == "overdamped"
    he, te = closed_forms(excess)
    assert within(av.he, he) and within(av.te, te)
    assert av.he.error <= 10.0 ** -(av.dps - 1) * av.he.value
    assert av.td is None and av.ta.value == mpmath.inf and av.Sa.value == 0


def test_critical_value_to_62_digits_is_overdamped():
    """S_c truncated to 62 digits, dps 40: the truncation is below S_c (find_critical(70)),
    so the regime is overdamped, with no onset and t_a* = ∞ (it said underdamped with no
    onset before)."""
    cp = find_critical(70)
    text = mpmath.nstr(cp.sf_crit, 62)
    with mpmath.workdps(80):
        assert mpmath.mpf(text) < cp.sf_crit - 10 * cp.sf_error
    av = Avalanche(text, dps=40)
    assert av.regime == "overdamped" and av.confluent
    assert av.td is None and av.ta.value == mpmath.inf


def test_state_before_failure_is_refused():
    """t* < 0 is before failure: InputError (it returned the rest state with S_a*)."""
    av = Avalanche("3.0", dps=15)
    with pytest.raises(InputError, match="t must lie in"):
        av.state_at(-1)
    with pytest.raises(InputError):
        av.stage_at("-1e-30")
    assert av.state_at(0).stage == "entrainment"


# --- the order of the questions does not matter -------------------------------------
def _read(av, order):
    out = {}
    for name in order:
        if name == "state":
            st = av.state_at("1.0")
            out[name] = (st.stage, st.S.value, st.S.error, st.q.value)
        elif name == "confluent":
            out[name] = av.confluent
        else:
            est = getattr(av, name)
            out[name] = None if est is None else (est.value, est.error)
    return out


@pytest.mark.parametrize("sf", ["2.2", "1.4976005846149367145070329363497298679185933249754"])
def test_reading_order_does_not_change_results_or_sf(sf):
    """Two avalanches asked the same questions in opposite orders give identical values and
    errors, and S_f* (``.sf``) never changes (the confluent check used to overwrite it).
    The second S_f* is S_c + 1e-8 (S_c to 50 digits), inside the confluent window."""
    names = ["confluent", "state", *QUANTITIES]
    a, b = Avalanche(sf, dps=20), Avalanche(sf, dps=20)
    sf_a, sf_b = a.sf, b.sf
    first = _read(a, names)
    second = _read(b, names[::-1])
    assert first == second
    assert a.sf is sf_a and b.sf is sf_b and a.sf == b.sf


# --- threads ---------------------------------------------------------------------------
def _numbers(sf, dps):
    av = Avalanche(sf, dps=dps)
    return {k: (getattr(av, k).value, getattr(av, k).error) for k in QUANTITIES}


def test_threads_equal_serial_and_leave_global_precision():
    """Avalanches at dps 15, 60 and 100 (S_f* = 3.0 and 2.2) in ThreadPoolExecutor(4) give
    exactly the serial numbers; mpmath.mp.dps and .prec are untouched."""
    cases = [("3.0", 15), ("2.2", 15), ("3.0", 60), ("2.2", 100)]
    before = (mpmath.mp.dps, mpmath.mp.prec)
    serial = [_numbers(*c) for c in cases]
    try:
        with ThreadPoolExecutor(4) as pool:
            threaded = list(pool.map(lambda c: _numbers(*c), cases))
        after = (mpmath.mp.dps, mpmath.mp.prec)
    finally:
        mpmath.mp.prec = before[1]  # (for the other tests, whatever the threads did)
    assert after == before
    assert threaded == serial
