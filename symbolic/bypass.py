"""Bypass stage: eigenmodes, root condition and projection, paper (3.17)-(3.28).

At constant thickness ``h = h_e*`` the state is the pair (S, u(η)) and (3.18)-(3.19)
read ``d/dt (S, u) = L (S, u)`` with ``L(S, u) = (-8h ∫_0^1 u dη, S + M u)`` and
``M u = h^{-3/2} (η^{1/2} u')'``.  A mode ``(1, f) e^{-λ τ}`` needs

* ``-λ f = 1 + M f``, ``f'(0) = 0``, ``f(1) = 0``   (3.19)-(3.20): solved by (3.24);
* ``∫_0^1 f dη = λ/(8h)``                            (3.18): the root condition (3.25).

Entire form.  With ``a = 4 h^{3/2}/9`` and ``F_b(x) = 0F1(; b; x)`` the regular
solution of the mode equation is ``g(η) = F_{2/3}(-a λ η^{3/2})`` (proportional to
``η^{1/4} J_{-1/3}(κ η^{3/4})``), ``∫_0^1 g = F_{5/3}(-aλ)`` and the contiguous
relation ``F_{2/3}(x) - F_{5/3}(x) = (9/10) x F_{8/3}(x)`` turn the root condition
into ``λ·E(λ) = 0`` with the entire function

    E(λ) = λ F_{2/3}(-aλ) - (16/5) h^{5/2} F_{8/3}(-aλ),    E(0) = -(16/5) h^{5/2} ≠ 0,

and ``λ^{1/6} K(λ) = c(h)·λ·E(λ)``: the factor ``λ`` is the spurious zero of
λ^{1/6}K, divided out exactly.

Biorthogonality.  ``L`` is symmetric for the indefinite bilinear form (no complex
conjugation) ``B((S,u),(T,v)) = -S T/(8h) + ∫_0^1 u v dη``, so modes of distinct
roots satisfy ``B(φ_m, φ_n) = 0``.  Projecting the initial state (3.21)
``(1, u_0)`` gives ``C_n = B((1,u_0), φ_n)/B(φ_n, φ_n)`` with the closed forms
``B((1,u_0), φ_n) = -(2/5) h^{3/2}/λ_n`` and ``B(φ_n, φ_n) = -E'(λ_n)/(8h F_{2/3}(-aλ_n))``.
"""

import sympy as sp

from .symbols import eta, h, hyp0f1, k, lam

R = sp.Rational

#: scale of the 0F1 argument: the mode equation is solved by F_{2/3}(-a λ η^{3/2}).
a = R(4, 9) * h ** R(3, 2)
_arg = -a * lam

F23, F53, F83 = (hyp0f1(R(n, 3), _arg) for n in (2, 5, 8))

#: regular solution of (η^{1/2} g')' + λ h^{3/2} g = 0 with g(1) = F_{2/3}(-aλ).
g_mode = hyp0f1(R(2, 3), _arg * eta ** R(3, 2))

#: (3.24) in entire form: f(η; λ) = (g(η)/g(1) - 1)/λ.
f_mode = (g_mode / F23 - 1) / lam
df_mode = sp.diff(f_mode, eta)

#: the entire root function (λ^{1/6} K(λ) / (c λ)), as the difference of its
#: inertia and slope terms (their sizes set the scale of a relative residual).
E_inertia = lam * F23
E_slope = R(16, 5) * h ** R(5, 2) * F83
E = E_inertia - E_slope
dE = sp.diff(E, lam)

#: the paper's root function (3.25), in Bessel form (branch cut on λ < 0).
kappa = R(4, 3) * sp.sqrt(lam) * h ** R(3, 4)
K_bessel = (lam**2 + 8 * h) * sp.besselj(R(-1, 3), kappa) - 8 * h ** R(1, 4) * sp.besselj(
    R(2, 3), kappa
) / sp.sqrt(lam)

#: the ratio of the slope to the inertia term of E in Bessel form: with
#: F_b(-x) = Γ(b) x^{(1-b)/2} J_{b-1}(2√x), 2√(aλ) = κ and Γ(8/3)/Γ(2/3) = 10/9,
#: E_slope/E_inertia = 8h J_{5/3}(κ)/(λ² J_{-1/3}(κ)).  ``slope_ratio_of_values`` is the same
#: in κ (λ = (3κ/4)² h^{-3/2}) with the two Bessel values as arguments, so that
#: exponentially scaled ones (the same factor e^{-|Im κ|} on both) give it where J itself
#: overflows a double, and no power of λ overflows either (λ ∝ h^{-3/2} as S_f* → 1).
slope_ratio_bessel = 8 * h * sp.besselj(R(5, 3), kappa) / (lam**2 * sp.besselj(R(-1, 3), kappa))
kappa_symbol = sp.Symbol("kappa", positive=True)
J_values = sp.symbols("J53 Jm13")
slope_ratio_of_values = (8 * h * J_values[0] / (lam**2 * J_values[1])).subs(
    lam, (3 * kappa_symbol / 4) ** 2 * h ** R(-3, 2))

#: the constant c(h) in λ^{1/6} K(λ) = c λ E(λ).
K_factor = R(2, 3) ** R(-1, 3) * h ** R(-1, 4) / sp.gamma(R(2, 3))

#: (3.24) as printed, for the equality test with the entire form.
f_mode_bessel = (eta ** R(1, 4) * sp.besselj(R(-1, 3), kappa * eta ** R(3, 4))
                 - sp.besselj(R(-1, 3), kappa)) / (lam * sp.besselj(R(-1, 3), kappa))

#: initial profile (3.21b) and initial state (S, u) = (1, u_0).
u0 = R(2, 3) * h ** R(3, 2) * (1 - eta ** R(3, 2))

#: residual of the root condition, R(λ) = ∫f dη - λ/(8h) = -E/(8h F_{2/3}).
root_residual = -E / (8 * h * F23)

#: B(φ_n, φ_n) = R'(λ_n) at a root (E = 0), and the projection numerator.
norm = -dE / (8 * h * F23)
projection_numerator = -R(2, 5) * h ** R(3, 2) / lam

#: C_n = B((1,u_0), φ_n) / B(φ_n, φ_n) = (16/5) h^{5/2} F_{2/3}(-aλ) / (λ E'(λ)).
C_coef = R(16, 5) * h ** R(5, 2) * F23 / (lam * dE)

#: the same two quantities with F_{2/3}(-aλ) = E_slope/λ, exact at a root (E = 0):
#: no factor that vanishes with F_{2/3} near its zeros (the high modes), so they
#: keep their relative accuracy in float64.
C_coef_root = R(16, 5) * h ** R(5, 2) * E_slope / (lam**2 * dE)
norm_root = -lam * dE / (8 * h * E_slope)

#: residue numerators: C_n = Res_{λ_n} C_numerator/E, C_n² B_n = Res diagonal_numerator/E
#: and C_n f_n(η) = Res profile_numerator/E.  They are analytic near the pair λ_1, λ_2,
#: so contour integrals of them over E give the pair in confluent form.
C_numerator = R(16, 5) * h ** R(5, 2) * F23 / lam
diagonal_numerator = -C_numerator**2 / (8 * h * F23)
profile_numerator = R(16, 5) * h ** R(5, 2) * (g_mode - F23) / lam**2

#: (3.28) as printed, C'_n/C_n = -f_n'(1)/h in Bessel form.
Cprime_ratio_bessel = (sp.besselj(R(2, 3), kappa) - sp.besselj(R(-4, 3), kappa)) / (
    2 * sp.sqrt(lam) * h ** R(1, 4) * sp.besselj(R(-1, 3), kappa)
) - 1 / (4 * lam * h)

#: C'_n/C_n = -f'(1)/h for any λ (entire form) ...
Cprime_ratio_general = -df_mode.subs(eta, 1) / h

#: ... and at a root, where F_{5/3}/F_{2/3} = 1 + λ²/(8h): a polynomial in λ.
Cprime_ratio = sp.sqrt(h) + lam**2 / (8 * sp.sqrt(h))

#: discharge weight (3.26): q = Σ (λ_n/8) C_n e^{-λ_n τ}.
q_weight = lam / 8


def mode_operator(f):
    """``1 + λ f + M f`` for a candidate mode ``f(η)``: zero for an eigenmode."""
    return 1 + lam * f + sp.diff(sp.sqrt(eta) * sp.diff(f, eta), eta) / h ** R(3, 2)


def check_series_recurrence():
    """g = Σ c_k η^{3k/2} solves the mode equation: the general term k ≥ 1 of
    (η^{1/2} g')' equals -λ h^{3/2} times term k-1 (proved for symbolic k)."""
    c = lambda j: _arg**j / (sp.rf(R(2, 3), j) * sp.factorial(j))  # noqa: E731
    p = R(3, 2) * k
    lhs = c(k) * p * (p - R(1, 2))  # coefficient of η^{p - 3/2}
    rhs = -lam * h ** R(3, 2) * c(k - 1)
    return sp.simplify(sp.combsimp((lhs / rhs).rewrite(sp.gamma)) - 1)


def check_integral_of_g():
    """∫_0^1 F_{2/3}(-aλη^{3/2}) dη = F_{5/3}(-aλ), term by term (symbolic k)."""
    lhs = 1 / (sp.rf(R(2, 3), k) * (R(3, 2) * k + 1))
    rhs = 1 / sp.rf(R(5, 3), k)
    return sp.simplify(sp.combsimp((lhs / rhs).rewrite(sp.gamma)) - 1)


def check_contiguous():
    """F_{2/3}(x) - F_{5/3}(x) = (9/10) x F_{8/3}(x): coefficient of x^{k+1}."""
    left = 1 / (sp.rf(R(2, 3), k + 1) * sp.factorial(k + 1)) - 1 / (
        sp.rf(R(5, 3), k + 1) * sp.factorial(k + 1))
    right = R(9, 10) / (sp.rf(R(8, 3), k) * sp.factorial(k))
    return sp.simplify(sp.expand_func(sp.combsimp((left / right).rewrite(sp.gamma))) - 1)


def check_root_condition():
    """λ² F_{2/3} + 8h (F_{2/3} - F_{5/3}) = λ E(λ) once the contiguous relation
    is used, i.e. the integral constraint (3.18) is λ E(λ) = 0."""
    xs = sp.Symbol("xs")
    contig = {F53: F23 - R(9, 10) * _arg * F83}
    constraint = lam**2 * F23 + 8 * h * (F23 - F53)
    del xs
    return sp.simplify(sp.expand(constraint.subs(contig) - lam * E))


def check_bilinear_symmetry():
    """B(L φ, χ) - B(φ, L χ) for arbitrary states is a boundary term that
    vanishes under (3.20): the integrand difference is an exact derivative."""
    fm, fn = sp.Function("f_m")(eta), sp.Function("f_n")(eta)
    Mm = sp.diff(sp.sqrt(eta) * sp.diff(fm, eta), eta)
    Mn = sp.diff(sp.sqrt(eta) * sp.diff(fn, eta), eta)
    flux = sp.sqrt(eta) * (fn * sp.diff(fm, eta) - fm * sp.diff(fn, eta))
    interior = sp.simplify(fn * Mm - fm * Mn - sp.diff(flux, eta))
    # the S-components: B((S,u),(T,v)) = -ST/(8h) + ∫uv.  With L(S,u)=(-8h∫u, S+Mu):
    Sm, Sn, Im, In = sp.symbols("S_m S_n I_m I_n")  # I = ∫u
    s_part = -(-8 * h * Im) * Sn / (8 * h) + Sm * In - (-Sm * (-8 * h * In) / (8 * h) + Sn * Im)
    return [interior, sp.simplify(s_part)]


def check_projection_numerator():
    """M u_0 = -1 and u_0(1) = 0, the two facts behind B((1,u_0), φ_n) = -(2/5)h^{3/2}/λ_n:
    Green's identity gives ∫u_0 f_n = 1/(8h) - ∫u_0/λ_n and ∫u_0 = (2/5) h^{3/2}."""
    Mu0 = sp.diff(sp.sqrt(eta) * sp.diff(u0, eta), eta) / h ** R(3, 2)
    return [sp.simplify(Mu0 + 1), u0.subs(eta, 1),
            sp.simplify(sp.integrate(u0, (eta, 0, 1)) - R(2, 5) * h ** R(3, 2))]


def check_f_boundary():
    """f(1) = 0 exactly (3.20b); f'(η)/η^{1/2} → -h^{3/2}/F_{2/3}(-aλ), finite, so f'(0) = 0
    (3.20a)."""
    regular = sp.powsimp(sp.expand(df_mode / sp.sqrt(eta)), force=True).subs(eta, 0)
    return [sp.simplify(f_mode.subs(eta, 1)), sp.simplify(regular + h ** R(3, 2) / F23)]


def check_projection_formula():
    """C_n equals the quotient of the projection numerator and the modal norm, and
    the root forms differ from the general ones by multiples of E (zero at a root);
    the residue numerators reproduce C_n, C_n² B_n and C_n f_n."""
    return [sp.simplify(C_coef - projection_numerator / norm),
            sp.simplify(C_coef - C_numerator / dE),
            sp.simplify(C_coef**2 * norm - diagonal_numerator / dE),
            sp.simplify(C_coef * f_mode - profile_numerator / dE),
            sp.simplify(C_coef - C_coef_root - R(16, 5) * h ** R(5, 2) * E / (lam**2 * dE)),
            sp.simplify(1 / norm - 1 / norm_root + 8 * h * E / (lam * dE))]


def _E_of_sf():
    """E(λ; h_e*(S_f*)), the root function as a function of (λ, S_f*) through (3.7)."""
    from .entrainment import he
    from .symbols import Sf

    return E.subs(h, he), Sf


def _E_sf_derivatives(order=4):
    """∂^{i+j}E/∂λ^i ∂S_f*^j for i + 2j ≤ ``order``: the double-root system E = ∂E/∂λ = 0
    for critical damping (S_f,crit*, §3.2) and the Puiseux coefficients of λ_{1,2}
    up to (S_c - S_f*)^{3/2} (see :mod:`eigen.critical`)."""
    expr, sf = _E_of_sf()
    return {(i, j): sp.diff(expr, lam, i, sf, j) if j else sp.diff(expr, lam, i)
            for j in range(order // 2 + 1) for i in range(order - 2 * j + 1)}


#: derivatives of E in (λ, S_f*), keyed by (i, j); generated as ``E_sf_ij``.
E_sf_derivatives = _E_sf_derivatives()


# --- shape factors (3.35) of a finite modal sum u = Σ c_n f_n -------------------
# Green's identity with (3.19) gives the Gram entries of the modes at roots,
#   ∫ f_m f_n dη = 1/(8h) + δ_mn B(φ_n, φ_n),
#   ∫ η^{1/2} f_m' f_n' dη = h^{3/2} (λ_m/(8h) + λ_n ∫ f_m f_n dη),
# so with S = Σc_n, ub = Σ c_n λ_n/(8h), D1 = Σ c_n² B_n and D2 = Σ c_n² λ_n B_n:
S_sum, ub_sum, D1, D2 = sp.symbols("S_sum ub_sum D1 D2")
profile_square = S_sum**2 / (8 * h) + D1
profile_dissipation = h ** R(3, 2) * (2 * S_sum * ub_sum + D2)
#: (3.35a) φ = ∫u² dη / ub² and (3.35b) ψ = ∫η^{1/2} u_η² dη / ub² (h cancels).
shape_phi = profile_square / ub_sum**2
shape_psi = profile_dissipation / ub_sum**2
#: dφ/dτ and dψ/dτ by the chain rule, from the rates dS, dub, dD1, dD2 of the sums (the
#: sums differentiate term by term: dD1 = -2 D2 and dD2 = -2 Σ c_n² λ_n² B_n).
dS_sum, dub_sum, dD1, dD2 = sp.symbols("dS_sum dub_sum dD1 dD2")
shape_phi_rate = sum(sp.diff(shape_phi, x) * dx
                     for x, dx in ((S_sum, dS_sum), (ub_sum, dub_sum), (D1, dD1)))
shape_psi_rate = sum(sp.diff(shape_psi, x) * dx
                     for x, dx in ((S_sum, dS_sum), (ub_sum, dub_sum), (D2, dD2)))


# --- Laplace domain: the bypass stage at short times --------------------------------
# With p the Laplace variable of τ = t* - t_e* and λ = -p, transforming (3.19) with
# (3.20) and (3.21b) gives û(η) = u_0(η)/p + s̃ f(η; λ), where s̃ = Ŝ - 1/p and f is
# (3.24) at the non-root λ (it solves 1 + λf + Mf = 0, f'(0) = f(1) = 0 for any λ).
# Transforming (3.18) with (3.21a) then fixes s̃ = -C_numerator(λ)/E(λ) (see
# check_transform_slope).  Every linear functional ℓ of the state (S, u) therefore has
#     ℓ̂(p) = ℓ(1, u_0)/p + ℓ(1, f(·; λ)) s̃,    λ = -p,
# whose poles p = -λ_n carry the modal weights ℓ(φ_n) C_n of (3.22)-(3.27).
wall = sp.Symbol("wall")
#: F_{5/3}(-aλ)/F_{2/3}(-aλ): the only λ-dependence of ∫f and f'(1) off the roots.
wall_ratio = F53 / F23
#: ∫_0^1 f(η; λ) dη for any λ (from ∫_0^1 g = F_{5/3}, check_integral_of_g).
int_f = (wall - 1) / lam
#: ℓ(1, f) for S, q = h ∫u, γ = -u'(1)/h and W = B((1, u_0), ·), as functions of λ, h, wall.
#: ∫u_0 f = (∫f - ∫u_0)/λ is Green's identity with M u_0 = -1 (check_transform_green).
transform_weights = {
    "S": sp.Integer(1),
    "q": h * int_f,
    "gamma": sp.sqrt(h) * wall,
    "W": (int_f - R(2, 5) * h ** R(3, 2)) / lam - 1 / (8 * h),
}
#: ℓ(1, u_0): the values at τ = 0 (3.21); W(0) = -1/(8h) + ∫u_0² dη.
transform_initial = {
    "S": sp.Integer(1),
    "q": h * sp.integrate(u0, (eta, 0, 1)),
    "gamma": -sp.diff(u0, eta).subs(eta, 1) / h,
    "W": -1 / (8 * h) + sp.integrate(u0**2, (eta, 0, 1)),
}


def check_transform_slope():
    """-(16/5) h^{5/2}/(p (p + 8h ∫f)) at p = -λ equals -C_numerator/E: the transform of
    (3.18), p s̃ = -8h (∫u_0/p + s̃ ∫f), solved with the contiguous relation."""
    p = -lam
    slope = -8 * h * R(2, 5) * h ** R(3, 2) / (p * (p + 8 * h * int_f.subs(wall, wall_ratio)))
    contig = {F53: F23 - R(9, 10) * _arg * F83}
    return sp.simplify((slope + C_numerator / E).subs(contig))


def check_transform_green():
    """The facts behind ∫u_0 f = (∫f - ∫u_0)/λ for any λ: u_0 M f - f M u_0 is the exact
    derivative of η^{1/2}(u_0 f' - f u_0')/h^{3/2}, whose ends vanish (u_0(1) = f(1) = 0,
    η^{1/2} → 0); with M f = -1 - λf and M u_0 = -1 it integrates to λ∫u_0 f = ∫f - ∫u_0."""
    fn = sp.Function("f")(eta)
    M = lambda v: sp.diff(sp.sqrt(eta) * sp.diff(v, eta), eta) / h ** R(3, 2)  # noqa: E731
    flux = sp.sqrt(eta) * (u0 * sp.diff(fn, eta) - fn * sp.diff(u0, eta)) / h ** R(3, 2)
    return [sp.simplify(u0 * M(fn) - fn * M(u0) - sp.diff(flux, eta)), u0.subs(eta, 1),
            sp.simplify(f_mode.subs(eta, 1))]


def check_transform_weights():
    """At a root (wall = 1 + λ²/(8h), the root condition (3.25) in the form of
    check_root_condition) the weights are those of (3.22), (3.26), (3.28) and the
    projection numerator; off the roots the γ weight is -f'(1)/h."""
    at_root = {wall: 1 + lam**2 / (8 * h)}
    tw = {kind: sp.simplify(expr.subs(at_root)) for kind, expr in transform_weights.items()}
    general = transform_weights["gamma"].subs(wall, wall_ratio)
    return [tw["S"] - 1, sp.simplify(tw["q"] - q_weight), sp.simplify(tw["gamma"] - Cprime_ratio),
            sp.simplify(tw["W"] - projection_numerator),
            sp.simplify(sp.hyperexpand(general - Cprime_ratio_general))]

#: C_numerator/E with F_{2/3}(-aλ), F_{8/3}(-aλ) as arguments ``F23``, ``F83``, so that a
#: Talbot node evaluates each 0F1 once (F_{5/3} enters only through ``wall``).
F_values = sp.symbols("F23 F53 F83")
nu_over_E = (C_numerator / E).subs(dict(zip((F23, F53, F83), F_values)))
wall_of_values = wall_ratio.subs(dict(zip((F23, F53, F83), F_values)))
