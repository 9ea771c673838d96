"""Symbolic derivations of paper §3: every ``check_*`` function must return exact zeros.

Source of the expected values: the derivations themselves (each check is an identity
that is exactly 0 when the formula in :mod:`symbolic` is right).  The tolerance is
exact equality with SymPy's ``0`` (no numerical slack), except for the numerical
check of (3.14), which is evaluated to 40 digits and must be below 1e-35.
"""

import inspect
import random

import mpmath
import pytest
import sympy as sp
from slump.symbolic import bypass, detrainment, entrainment, weak
from slump.symbolic.symbols import eta, h, lam

MODULES = (entrainment, bypass, detrainment, weak)

#: the checks the derivation modules are expected to provide (a deleted check fails here).
EXPECTED = {
    "slump.symbolic.entrainment": {"check_bagnold_bcs", "check_orbit", "check_time",
                             "check_arcsine_derivative", "check_arcsine_near_one",
                             "check_peak_forms"},
    "slump.symbolic.bypass": {"check_series_recurrence", "check_integral_of_g", "check_contiguous",
                        "check_root_condition", "check_bilinear_symmetry",
                        "check_projection_numerator", "check_f_boundary",
                        "check_transform_slope", "check_transform_green",
                        "check_transform_weights",
                        "check_projection_formula"},
    "slump.symbolic.detrainment": {"check_printed_forms", "check_energy_decay", "check_arrest"},
    "slump.symbolic.weak": {"check_scaled_root_function", "check_mu", "check_coefficients_in_z",
                            "check_first_root_series", "check_higher_root_series"},
}

NUMERIC = {"check_arcsine_derivative", "check_arcsine_near_one"}


def _checks():
    out = []
    for mod in MODULES:
        for name, fn in inspect.getmembers(mod, inspect.isfunction):
            if name.startswith("check_") and fn.__module__ == mod.__name__:
                out.append(pytest.param(fn, id=f"{mod.__name__.split('.')[-1]}.{name}"))
    return out


def _as_list(result):
    return list(result) if isinstance(result, (list, tuple)) else [result]


def test_expected_checks_present():
    """Every check named in EXPECTED exists (source: the derivation modules' docstrings,
    which promise these checks); exact set inclusion."""
    for mod in MODULES:
        found = {n for n, f in inspect.getmembers(mod, inspect.isfunction)
                 if n.startswith("check_") and f.__module__ == mod.__name__}
        assert EXPECTED[mod.__name__] <= found, EXPECTED[mod.__name__] - found


@pytest.mark.parametrize("check", [p for p in _checks() if p.values[0].__name__ not in NUMERIC])
def test_symbolic_check_is_zero(check):
    """The identity returned by ``check`` is exactly zero (closed form; tolerance: exact)."""
    results = _as_list(check())
    assert results, "a check must return at least one expression"
    for i, r in enumerate(results):
        r = sp.sympify(r)
        assert r == 0, f"{check.__name__}[{i}] = {r}"


def test_arcsine_derivative_numeric():
    """dG_{5/4}/dx − (1−x²)^{-5/8} at x = 1/5, 1/2, 9/10, evaluated to 40 digits
    (closed form (3.14)); tolerance 1e-35 absolute."""
    values = entrainment.check_arcsine_derivative()
    assert len(values) == 3
    for v in values:
        assert abs(complex(v)) < 1e-35, v


def test_arcsine_near_one_numeric():
    """t̂_e − G_{5/4}(√(1−w)) = (4/3) w^{3/8} 2F1(3/8, 1/2; 11/8; w) (the incomplete-beta form
    of (3.13) used near failure) at w = 1/5, 1/2, 9/10 to 40 digits; tolerance 1e-35."""
    values = entrainment.check_arcsine_near_one()
    assert len(values) == 3
    for v in values:
        assert abs(complex(v)) < 1e-35, v


def test_arcsine_derivative_detects_error():
    """The numeric check can fail: against a wrong derivative (exponent −1/2, i.e. the
    plain arcsine) the difference at x = 1/2 is O(0.01), far above 1e-35 (closed form)."""
    x = entrainment.x
    wrong = sp.N((sp.diff(entrainment.G54, x) - (1 - x**2) ** sp.Rational(-1, 2))
                 .subs(x, sp.Rational(1, 2)), 40)
    assert abs(wrong) > 1e-3


def test_momentum_residual_detects_wrong_rate():
    """(3.4) is the only thickness rate that makes (3.2) exact: the residual of (2.34)
    vanishes for dh/dt = (S−1)/h^{1/2} and not for 2(S−1)/h^{1/2} (closed form; exact)."""
    S = entrainment.S
    assert entrainment.momentum_residual((S - 1) / sp.sqrt(h)) == 0
    assert sp.simplify(entrainment.momentum_residual(2 * (S - 1) / sp.sqrt(h))) != 0


def test_mode_equation_numeric():
    """Independent of the series-recurrence proof: the entire-form mode (3.24) satisfies
    1 + λf + h^{-3/2}(η^{1/2} f')' = 0 at random complex λ, h, η (source: (3.19) by
    substitution, evaluated with SymPy to 40 digits); tolerance 1e-30 relative to |λf|+1."""
    residual = bypass.mode_operator(bypass.f_mode)
    rng = random.Random(20240611)
    for _ in range(4):
        pt = {lam: sp.Float(rng.uniform(-5, 40), 45) + sp.I * sp.Float(rng.uniform(-8, 8), 45),
              h: sp.Float(rng.uniform(0.2, 1.6), 45), eta: sp.Float(rng.uniform(0.05, 0.95), 45)}
        r = complex(residual.subs(pt).evalf(40))
        scale = abs(complex((lam * bypass.f_mode).subs(pt).evalf(30))) + 1
        assert abs(r) < 1e-30 * scale, (pt, r)


def test_detrainment_rho_is_phi():
    """In (3.34) the printed ρ must be φ: re-deriving with ρ = 1 (a density) does not
    reproduce the printed (3.36), while ρ = φ does (closed form: (3.33)-(3.34) solved by
    SymPy here, independently of symbolic.detrainment; exact)."""
    S, ub, phi, psi = detrainment.S, detrainment.ub, detrainment.phi, detrainment.psi
    hd, ud = sp.symbols("hd ud")
    printed36 = (phi - 1) * h * S + psi * ub / sp.sqrt(h)

    def dh_dt(rho):
        sol = sp.solve([sp.Eq(hd * ub + h * ud, h * S),
                        sp.Eq(rho / 2 * (hd * ub**2 + 2 * h * ub * ud),
                              h * ub * S - psi * ub**2 / sp.sqrt(h))], [hd, ud], dict=True)[0]
        return sol[hd]

    assert sp.simplify(phi / 2 * ub * dh_dt(phi) - printed36) == 0
    assert sp.simplify(phi / 2 * ub * dh_dt(1) - printed36) != 0
    assert sp.simplify(dh_dt(phi) - detrainment.dh_dt) == 0


def test_E_at_zero_closed_form():
    """E(0) = −(16/5) h^{5/2} (closed form, module docstring of symbolic.bypass); exact."""
    assert sp.simplify(bypass.E.subs(lam, 0) + sp.Rational(16, 5) * h ** sp.Rational(5, 2)) == 0


def test_no_leak_of_mpmath_precision_from_symbolic():
    """Importing and running the symbolic checks leaves mpmath at 15 digits (the
    conftest guard also enforces this; explicit here)."""
    entrainment.check_arcsine_derivative()
    assert mpmath.mp.dps == 15
