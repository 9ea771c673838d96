"""Detrainment stage: depth-averaged balances and their arrest, paper (3.31)-(3.38).

Under the self-similarity assumption (3.31) the layer is described by S, h and
the mean velocity ``ub = q/h``.  The balances are

* mass/slope (3.32):   dS/dt = -8 h ub,
* momentum (3.33):     d(h ub)/dt = h S,
* energy (3.34):       d(½ φ h ub²)/dt = h ub S - ψ ub²/h^{1/2}.

In (3.34) the printed "ρ" is the Boussinesq coefficient φ: the kinetic energy
``½∫_0^h u² dy`` of the similar profile *is* ``½ φ h ub²`` by (3.35a), and the
dimensionless equations carry no density.  Solving (3.33)-(3.34) for dh/dt and
dub/dt reproduces (3.36)-(3.37) (``check_printed_forms``).

Arrest.  Both h and ub vanish together at t_a.  In the variables
``ξ = ln ub`` and ``w = h^{3/2}/ub`` the system is regular: ``dub/dt`` tends to
the non-zero limit (3/5) S_a and ``w`` to the fixed point
``w* = 5ψ/(S (5 - 4φ))``, approached like ``e^{5(4φ-5)/(3φ) · ξ}``, so for φ > 5/4
arrest is an attracting fixed point at ξ → -∞ (``check_arrest``).
"""

import sympy as sp

from .symbols import S, h, phi, psi, t, ub, w

R = sp.Rational
_hd, _ud = sp.symbols("hd ud")

dS_dt = -8 * h * ub
_momentum = sp.Eq(_hd * ub + h * _ud, h * S)
_energy = sp.Eq(R(1, 2) * phi * (_hd * ub**2 + 2 * h * ub * _ud),
                h * ub * S - psi * ub**2 / sp.sqrt(h))
_sol = sp.solve([_momentum, _energy], [_hd, _ud], dict=True)[0]

#: (3.36) and (3.37) solved for the rates.
dh_dt = sp.simplify(_sol[_hd])
dub_dt = sp.simplify(_sol[_ud])

#: kinetic plus potential energy; d/dt of it is -ψ ub²/h^{1/2} ≤ 0.
energy = R(1, 2) * phi * h * ub**2 + S**2 / 16

# --- arrest variables: ξ = ln ub, w = h^{3/2}/ub, so h = (w ub)^{2/3} -------------
_h_of_w = (w * ub) ** R(2, 3)
_rate = sp.simplify(dub_dt.subs(h, _h_of_w))  # dub/dt in (S, w, ub)

#: dub/dt in the arrest variables: depends on S and w only.
dub_dt_w = sp.simplify(sp.powsimp(_rate, force=True))
#: d/dξ of t, S and w (ξ = ln ub), each finite as ub → 0.
dt_dxi = ub / dub_dt_w
dS_dxi = sp.simplify(dS_dt.subs(h, _h_of_w) * ub / dub_dt_w)
_p_rate = sp.simplify(sp.powsimp((R(3, 2) * sp.sqrt(h) * dh_dt).subs(h, _h_of_w), force=True))
dw_dxi = sp.simplify(_p_rate / dub_dt_w - w)

#: the attracting fixed point of w, its rate constant and the arrest deceleration.
w_star = sp.solve(sp.numer(sp.together(dw_dxi)), w)[0]
arrest_rate = sp.simplify(sp.diff(dw_dxi, w).subs(w, w_star))
arrest_deceleration = sp.simplify(dub_dt_w.subs(w, w_star))


def check_printed_forms():
    """(3.36) and (3.37) as printed (with φ for ρ)."""
    lhs36 = R(1, 2) * phi * ub * dh_dt - ((phi - 1) * h * S + psi * ub / sp.sqrt(h))
    lhs37 = R(1, 2) * phi * h * dub_dt - ((1 - phi / 2) * h * S - psi * ub / sp.sqrt(h))
    return [sp.simplify(lhs36), sp.simplify(lhs37)]


def check_energy_decay():
    """dE/dt along (3.32), (3.36), (3.37) equals -ψ ub²/h^{1/2}."""
    rate = (sp.diff(energy, h) * dh_dt + sp.diff(energy, ub) * dub_dt + sp.diff(energy, S) * dS_dt)
    return sp.simplify(rate + psi * ub**2 / sp.sqrt(h))


def check_arrest():
    """w* = 5ψ/(S(5-4φ)), rate 5(4φ-5)/(3φ) and dub/dt → (3/5) S at arrest."""
    return [
        sp.simplify(w_star - 5 * psi / (S * (5 - 4 * phi))),
        sp.simplify(arrest_rate - 5 * (4 * phi - 5) / (3 * phi)),
        sp.simplify(arrest_deceleration - R(3, 5) * S),
    ]


# --- the arrest system in s = ln(ub_d/ub), integrated by Taylor series -----------------
#: U = ub^{8/3} carried as a state of its own (dU/ds = -(8/3) U), so that the only
#: fractional power left in the right-hand sides is w^{5/3}.
U = sp.Symbol("U", positive=True)
#: the states of the arrest system, in order: t, S, w, ub, U.
ARREST_STATES = (t, S, w, ub, U)
#: d/ds of each state (s = ξ_d - ξ grows from 0 at t_d to ∞ at arrest); every right-hand
#: side is regular at the fixed point ub = 0, w = w*.
arrest_rhs = (
    sp.factor(-dt_dxi),
    sp.factor(-dS_dxi).subs(ub ** R(8, 3), U),
    sp.factor(-dw_dxi),
    -ub,
    -R(8, 3) * U,
)
#: the input sensitivities carried by the Taylor integrator: a unit change of the initial
#: w, of the initial ub (with U = ub^{8/3} following it), of φ and of ψ.  A change of the
#: initial S needs no direction of its own: the scaling below gives it from these.
SENSITIVITIES = {"w0": {w: 1}, "ub0": {ub: 1, U: R(8, 3) * U / ub}, "phi": phi, "psi": psi}


#: the arrest system is invariant under S -> λS, ub -> λub, U -> λ^{8/3}U, w -> w/λ
#: (t unchanged); each state's degree under that scaling.
scaling_degrees = {t: 0, S: 1, w: -1, ub: 1, U: R(8, 3)}


def check_arrest_system():
    """The s-system is -d/dξ of (t, S, w, ub) (with U = ub^{8/3}) and is invariant under
    the scaling of :data:`scaling_degrees`; each entry must simplify to 0."""
    back = [f.subs(U, ub ** R(8, 3)) for f in arrest_rhs]
    out = [sp.simplify(back[0] + dt_dxi), sp.simplify(back[1] + dS_dxi),
           sp.simplify(back[2] + dw_dxi), sp.simplify(back[3] + ub),
           sp.simplify(sp.diff(ub ** R(8, 3), ub) * back[3] - back[4].subs(U, ub ** R(8, 3)))]
    lam_ = sp.Symbol("lambda", positive=True)
    scaled = {x: lam_ ** scaling_degrees[x] * x for x in ARREST_STATES}
    for x, f in zip(ARREST_STATES, arrest_rhs):
        out.append(sp.simplify(f.subs(scaled, simultaneous=True)
                               - lam_ ** scaling_degrees[x] * f))
    return out


# --- the same system for Newton's method on truncated power series ---------------------
#: v = w^{1/3} and Q = 1/D, D the common denominator, make every right-hand side and
#: Jacobian entry a polynomial: power-series arithmetic then needs products only (and
#: one reciprocal, Q, refined by Newton's iteration Q <- Q(2 - DQ) alongside).  The
#: forms below are written to share products (p = S v^3, X, Q X); check_newton_form
#: compares them with the arrest system and its derivatives.
v, Q = sp.symbols("v Q", positive=True)
newton_D = sp.expand(sp.denom(sp.together(arrest_rhs[0])).subs(w, v**3))
_p = S * v**3
_X = (4 * phi - 5) * _p + 5 * psi
#: d/ds of t, S and v (dv/ds = (dw/ds)/(3v^2)), polynomials in (S, v, ub, U, Q).
newton_rhs = (phi * ub * v**3 * Q, -8 * phi * U * v**5 * Q, Q * v * _X / 3)
#: ∂(dS/ds, dv/ds)/∂(S, v) with Q = 1/D differentiated too (dQ = -Q^2 dD).
newton_jacobian = (
    8 * phi * (phi - 2) * U * v**8 * Q**2,
    -8 * phi * U * v**4 * Q * (5 - 3 * (phi - 2) * _p * Q),
    v**4 * Q / 3 * ((4 * phi - 5) - (phi - 2) * Q * _X),
    Q / 3 * (_X + 3 * _p * ((4 * phi - 5) - (phi - 2) * Q * _X)),
)
#: one Newton step for Q = 1/D from an approximation Q0 (doubles its correct orders).
Q0 = sp.Symbol("Q0", positive=True)
newton_Q = Q0 * (2 - newton_D * Q0)


def check_newton_form():
    """The v-form rates equal the arrest system at w = v^3 (dv/ds = (dw/ds)/(3v^2)), and
    the Jacobian equals that of the rates with Q = 1/D; each entry must simplify to 0."""
    at = {Q: 1 / newton_D}
    rates = [arrest_rhs[0], arrest_rhs[1], arrest_rhs[2] / (3 * w ** R(2, 3))]
    out = [sp.simplify(f.subs(at) - g.subs(w, v**3)) for f, g in zip(newton_rhs, rates)]
    exact = [g.subs(w, v**3) for g in rates[1:]]
    out += [sp.simplify(jac.subs(at) - sp.diff(f, y))
            for jac, (f, y) in zip(newton_jacobian, [(f, y) for f in exact for y in (S, v)])]
    return out
