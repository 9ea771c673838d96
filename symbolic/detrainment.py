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

from .symbols import S, h, phi, psi, ub, w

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
