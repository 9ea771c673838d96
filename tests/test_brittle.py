"""Brittle slopes S_f* = 10^3, 10^4: the whole avalanche, through the Laplace-domain bypass.

References: a second precision (dps 15 against dps 25); the boundary-layer
asymptotics of the onset, τ_d h_e*^{7/6} → (15√π/64)^{2/3} with a relative correction
O(h_e*^{-4/3}) (the diffusive layer (τ_d/h_e*^{3/2})^{1/2} over the unit depth; derived
in the README's numerical-stability section), checked by its observed order; the
root order at S_f* = 10^3 (find_roots at 20 digits).
"""

import functools

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.errors import CheckFailed
from slump.series.model.avalanche import Avalanche

QUANTITIES = ("td", "Sd", "qd", "phi", "psi", "ta", "Sa")
LIMIT = (15 * mpmath.sqrt(mpmath.pi) / 64) ** (mpmath.mpf(2) / 3)


@functools.cache
def avalanche(sf, dps):
    return Avalanche(sf, dps=dps)


def test_real_modes_below_the_pair_do_not_make_it_overdamped():
    """S_f* = 10^3: λ_1 is real (a slow diffusion mode) and the complex pair is λ_2,3, yet
    the avalanche is underdamped (S_f* > S_c) and detrains; the paper's two-term shortcut,
    which needs the pair first, refuses instead of reporting no onset."""
    roots = [r.value for r in find_roots("1e3", 3, dps=20).roots]
    assert mpmath.im(roots[0]) == 0 and mpmath.im(roots[1]) != 0
    assert Avalanche("1e3", dps=15).regime == "underdamped"
    with pytest.raises(CheckFailed, match="oscillating pair"):
        Avalanche("1e3", dps=15, variant="paper").td  # noqa: B018


@pytest.mark.slow
def test_brittle_1e4_across_precision():
    """About 40 s.  S_f* = 10^4 at dps 15 against dps 25: every quantity within the sum
    of the reported errors, the dps-15 relative errors below 1e-11, and the stage order
    holds."""
    lo, hi = avalanche("1e4", 15), avalanche("1e4", 25)
    assert lo.regime == "underdamped"
    for q in QUANTITIES:
        x, y = getattr(lo, q), getattr(hi, q)
        assert abs(x.value - y.value) <= x.error + y.error, q
        assert x.error <= 1e-11 * abs(x.value), q
    assert "laplace-inversion" in lo.ran and lo.onset.modes_used is None
    assert lo.te.value < lo.td.value < lo.ta.value and lo.Sa.value < lo.Sd.value < 0


@pytest.mark.slow
def test_brittle_onset_boundary_layer_order():
    """About 15 s.  τ_d h_e*^{7/6}/(15√π/64)^{2/3} - 1 at S_f* = 10^3 and 10^4: below
    0.003 and 0.0007, and shrinking like h_e*^{-4/3} (observed exponent -4/3 ± 0.1)."""
    devs, hs = [], []
    for sf, bound in (("1e3", 3e-3), ("1e4", 7e-4)):
        av = avalanche(sf, 15)
        with mpmath.workdps(30):
            h = av.he.value
            dev = av.onset.tau.value * h ** (mpmath.mpf(7) / 6) / LIMIT - 1
        assert 0 < dev < bound, sf
        devs.append(dev)
        hs.append(h)
    order = mpmath.log(devs[1] / devs[0]) / mpmath.log(hs[1] / hs[0])
    assert abs(order + mpmath.mpf(4) / 3) < 0.1
