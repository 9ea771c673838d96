"""The Python API: ``import slump`` and its result objects.

Expected values: h_e* = (1/2)·10^{1/4}(S_f* − 1)^{1/2} (3.7) evaluated independently here with
mpmath at 50 digits; everything else is structural (types, shapes, reprs, the float rule)."""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
import slump


def _he(sf_text):
    ctx = mpmath.MPContext()
    ctx.dps = 50
    return ctx.mpf(10) ** (ctx.mpf(1) / 4) * ctx.sqrt(ctx.mpf(sf_text) - 1) / 2


def test_namespace():
    """One import name with the facade functions and the shared types."""
    for name in ("roots", "critical", "avalanche", "table", "scene", "verify", "Estimate",
                 "Accuracy", "InputError", "CheckFailed", "__version__"):
        assert hasattr(slump, name), name


@pytest.mark.parametrize("given", ["2.2", 2.2, Fraction(11, 5)])
def test_float_means_its_shortest_repr(given):
    """A float is read by its shortest repr, so 2.2 (float), "2.2" and 11/5 give the same
    h_e* to 30 digits (tolerance: the reported error)."""
    av = slump.avalanche(given, dps=30)
    assert abs(av.he.value - _he("2.2")) <= av.he.error


def test_avalanche_repr_is_readable():
    av = slump.avalanche("3.0", dps=15)
    text = repr(av)
    assert text.startswith("Avalanche(") and "at 0x" not in text
    assert "he" in text and "±" in text


def test_sample_arrays():
    """Arrays in, arrays out: one row per time, every value with its error, and the stage of
    each time: failure, the midpoints of [0, t_e*], [t_e*, t_d*], [t_d*, t_a*] (from the
    avalanche's own t_e* = 0.680, t_d* = 1.197, t_a* = 1.395 at S_f* = 3) and t_a* + 1."""
    av = slump.avalanche("3.0", dps=15)
    te, td, ta = (float(x.value) for x in (av.te, av.td, av.ta))
    assert 0 < te < td < ta
    times = np.array([0, te / 2, (te + td) / 2, (td + ta) / 2, ta + 1])
    s = av.sample(times)
    assert len(s) == 5 and s.S.shape == s.S_error.shape == (5,)
    assert list(s.stage) == ["entrainment", "entrainment", "bypass", "detrainment", "rest"]
    assert s.S[0] == pytest.approx(3.0, abs=1e-14)  # S* = S_f* at failure
    assert s.S[-1] == pytest.approx(float(av.Sa.value), abs=1e-14)  # at rest, S* = S_a*
    assert np.all(s.S_error >= 0)


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    frame = slump.avalanche("3.0", dps=15).sample([0.1, 0.5]).to_pandas()
    assert isinstance(frame, pd.DataFrame) and list(frame["t"]) == [0.1, 0.5]


def test_profile_surface_matches_state():
    """u*(η = 0, t) equals the surface velocity of the state at t (same stage evaluator)."""
    av = slump.avalanche("3.0", dps=15)
    for t in (0.3, 1.0):
        p = av.profile([0.0, 0.5, 1.0], t)
        state = av.state_at(t)
        assert p.u[0] == pytest.approx(float(state.u_s.value), rel=1e-12)
        assert p.u[-1] == pytest.approx(0.0, abs=1e-12)  # no slip at the base η = 1


def test_roots_errors_for_each_quantity():
    r = slump.roots("2.2", 3, dps=20)
    assert len(r) == 3 and "at 0x" not in repr(r)
    for mode in r:
        assert mode.lam.error < 1e-20 * abs(mode.lam.value)
        assert mode.C.error > 0 and mode.Cprime.error > 0


def test_roots_rtol_reports_what_computed_them():
    """rtol 1e-9: float64 at S_f* = 2.2, whose h_e* error covers the doubles (truth: the
    mpmath path at 40 digits); at S_c (30 digits given) the doubles cannot hold the
    colliding pair, so the mpmath backend computes them and the result says so."""
    r = slump.roots("2.2", 3, rtol=1e-9)
    truth = slump.roots("2.2", 3, dps=40)
    assert r.accuracy.backend == "float64"
    assert abs(r.he.value - truth.he.value) <= r.he.error <= 1e-14
    for got, want in zip(r.modes, truth.modes):
        assert abs(got.lam.value - want.lam.value) <= got.lam.error
    s_c = "1.49760057461493671450703293635"
    near = slump.roots(s_c, 3, rtol=1e-9)
    assert near.accuracy.backend == "mpmath"
    ref = slump.roots(s_c, 3, dps=40)
    for got, want in zip(near.modes, ref.modes):
        assert abs(got.lam.value - want.lam.value) <= got.lam.error <= 1e-9 * abs(want.lam.value)
    assert slump.critical(rtol=1e-9).accuracy.backend == "mpmath"
