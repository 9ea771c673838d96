"""Weak avalanches: the roots λ_n of (3.25) and C_n, C'_n (3.28) as S_f* → 1.

With ε = S_f* − 1, h = h_e* = (1/2)10^{1/4} ε^{1/2} (3.7) and z = aλ, a = 4h^{3/2}/9, the
root function is a·E(λ) = f(z) = z F_{2/3}(−z) − μ F_{8/3}(−z) with the single small
parameter μ = (16/5) a h^{5/2} = (8/9) ε² (``check_scaled_root_function``, ``check_mu``).
So as ε → 0:

* λ_1 → 0: z_1 = μ (1 + c_1 μ + c_2 μ²) + O(μ⁴), solved order by order from f = 0;
* λ_n, n ≥ 2, → the zeros of the inertia term: z_n = ζ + d_1 μ + d_2 μ² + O(μ³), with ζ
  the (n−1)-th zero of F_{2/3}(−z) (ζ = j²/4, j a zero of J_{−1/3}), d_1 = −f_μ/f_z and
  d_2 from the second order, evaluated at F_{2/3}(−ζ) = 0;
* C_n = μ² F_{8/3}(−z)/(z² f'(z)) and C'_n = C_n h^{1/2} (1 + (9/10) z²/μ) at the root
  (the forms exact at a root, ``check_coefficients_in_z``), expanded to first order in μ:
  C_1 = 1 + O(μ²) (the first-order term vanishes), C_n ∝ μ² ∝ ε⁴ for n ≥ 2.

Every expansion is exact to the order kept: the relative errors are O(μ³) = O(ε⁶) for the
roots and O(μ²) = O(ε⁴) for the coefficients (1e-104 at S_f* = 1 + 1e-26).  The
``check_*`` functions return expressions that vanish identically (``tests/test_symbolic.py``);
the generated forms take ε (and ζ), so that no cancellation in S_f* − 1 enters.
"""

import sympy as sp

from . import bypass
from .symbols import h, hyp0f1, lam, z

R = sp.Rational
eps, mu, zeta, m = sp.symbols("epsilon mu zeta m", positive=True)

#: h_e* (3.7), the scale a and μ in terms of ε = S_f* − 1.
h_of_eps = R(1, 2) * 10 ** R(1, 4) * sp.sqrt(eps)
a_of_eps = bypass.a.subs(h, h_of_eps)
mu_of_eps = R(8, 9) * eps**2


def _F(b, x):
    return hyp0f1(b, -x)


#: a·E(λ) in z = aλ.
f = z * _F(R(2, 3), z) - mu * _F(R(8, 3), z)
#: C_n and C'_n at a root, in z and μ.
C_of_z = mu**2 * _F(R(8, 3), z) / (z**2 * sp.diff(f, z))
Cprime_of_z = C_of_z * sp.sqrt(h_of_eps) * (1 + R(9, 10) * z**2 / mu)


def _truncated(b, x, terms):
    """F_b(−x) to O(x^terms): the series of 0F1 (for the expansion of z_1 = O(μ))."""
    return sum((-x) ** k / (sp.rf(b, k) * sp.factorial(k)) for k in range(terms))


def _series_in_m(expr, order):
    """Taylor coefficients in m of ``expr`` at m = 0 up to m^order (derivatives: the 0F1
    values of ``expr`` stay exact)."""
    return [sp.diff(expr, m, k).subs(m, 0) / sp.factorial(k) for k in range(order + 1)]


def _first_root():
    """z_1 = μ (1 + c_1 μ + c_2 μ²): f(z_1) = O(μ⁴)."""
    c1, c2 = sp.symbols("c1 c2")
    trial = mu * (1 + c1 * mu + c2 * mu**2)
    f_trunc = z * _truncated(R(2, 3), z, 4) - mu * _truncated(R(8, 3), z, 4)
    expanded = sp.expand(f_trunc.subs(z, trial))
    orders = [expanded.coeff(mu, k) for k in (2, 3)]
    solution = sp.solve(orders, (c1, c2), dict=True)[0]
    return trial.subs(solution)


def _at_zero_of_inertia(expr):
    """``expr`` at z = ζ with F_{2/3}(−ζ) = 0 (ζ a zero of the inertia term)."""
    return expr.subs(z, zeta).subs(_F(R(2, 3), zeta), 0)


def _higher_root():
    """z_n = ζ + d_1 μ + d_2 μ²: f(z_n) = O(μ³) where F_{2/3}(−ζ) = 0."""
    d1, d2 = sp.symbols("d1 d2")
    g = f.subs(z, zeta + d1 * m + d2 * m**2).subs(mu, m)
    coeffs = [c.subs(_F(R(2, 3), zeta), 0) for c in _series_in_m(g, 2)]
    first = sp.solve(coeffs[1], d1)[0]  # both orders are linear in their unknown
    second = sp.solve(coeffs[2].subs(d1, first), d2)[0]
    return zeta + first * mu + second * mu**2


z_first = _first_root()
z_higher = _higher_root()


def _first_coefficient():
    """C_1 to first order in μ: with z_1 = μ w(μ), C_1 = F_{8/3}(−μw)/(w² f'(μw)), analytic."""
    w = (z_first / mu).subs(mu, m)
    slope = sp.diff(f, z).subs(z, m * w).subs(mu, m)
    terms = _series_in_m(_F(R(8, 3), m * w) / (w**2 * slope), 1)
    return sp.simplify(terms[0] + terms[1] * mu)


def _higher_coefficient():
    """C_n, n ≥ 2, to first order in μ: μ² times the series of C_n/μ² along z_n."""
    scaled = (C_of_z / mu**2).subs(z, z_higher.subs(mu, m)).subs(mu, m)
    terms = [_at_zero_of_inertia(c) for c in _series_in_m(scaled, 1)]
    return mu**2 * (terms[0] + terms[1] * mu)


C_first = _first_coefficient()
C_higher = _higher_coefficient()


def _in_eps(expr):
    return expr.subs(mu, mu_of_eps)


#: (name, arguments, expression, reference) of the generated weak-avalanche forms.
FORMS = [
    ("weak_lambda_first", (eps,), _in_eps(z_first / a_of_eps),
     "λ_1 as S_f* → 1, relative error O(ε⁶), ε = S_f* − 1"),
    ("weak_C_first", (eps,), _in_eps(C_first), "C_1 as S_f* → 1, relative error O(ε⁴)"),
    ("weak_Cprime_first", (eps,),
     _in_eps(C_first * (Cprime_of_z / C_of_z).subs(z, z_first)),
     "C'_1 as S_f* → 1, relative error O(ε⁴)"),
    ("weak_lambda", (zeta, eps), _in_eps(z_higher / a_of_eps),
     "λ_n, n ≥ 2, as S_f* → 1 from the zero ζ of F_{2/3}(−ζ), relative error O(ε⁶)"),
    ("weak_C", (zeta, eps), _in_eps(C_higher), "C_n, n ≥ 2, as S_f* → 1, relative error O(ε⁴)"),
    ("weak_Cprime", (zeta, eps),
     _in_eps(C_higher * (Cprime_of_z / C_of_z).subs(z, z_higher)),
     "C'_n, n ≥ 2, as S_f* → 1, relative error O(ε⁴)"),
]


def check_scaled_root_function():
    """a·E(z/a) = f(z) with μ = (16/5) a h^{5/2}."""
    scaled = bypass.a * bypass.E.subs(lam, z / bypass.a)
    return sp.simplify(scaled - f.subs(mu, R(16, 5) * bypass.a * h ** R(5, 2)))


def check_mu():
    """μ = (16/5) a h^{5/2} = (8/9) ε² at h = h_e*(ε)."""
    return sp.simplify((R(16, 5) * bypass.a * h ** R(5, 2)).subs(h, h_of_eps) - mu_of_eps)


def check_coefficients_in_z():
    """C_n, C'_n in z and μ equal the forms exact at a root (symbolic.bypass) at λ = z/a."""
    at = {lam: z / a_of_eps}
    C = bypass.C_coef_root.subs(h, h_of_eps).subs(at)
    P = (bypass.C_coef_root * bypass.Cprime_ratio).subs(h, h_of_eps).subs(at)
    return [sp.simplify(C - _in_eps(C_of_z)), sp.simplify(P - _in_eps(Cprime_of_z))]


def check_first_root_series():
    """f(z_1) = O(μ⁴): its Taylor coefficients in μ up to μ³ vanish."""
    return [sp.simplify(c) for c in _series_in_m(f.subs(z, z_first.subs(mu, m)).subs(mu, m), 3)]


def check_higher_root_series():
    """f(z_n) = O(μ³) at a zero ζ of F_{2/3}(−ζ): coefficients up to μ² vanish."""
    g = f.subs(z, z_higher.subs(mu, m)).subs(mu, m)
    return [sp.simplify(_at_zero_of_inertia(c)) for c in _series_in_m(g, 2)]
