"""Dimensional scales and angle relations, paper §2.3 and §5.

The scales H, T, U (2.29)-(2.31) are *solved* here from the balances (2.27),
(2.28) rather than typed in; ``check_*`` functions return expressions that
vanish identically when the derivation and the printed forms agree (exercised by
``tests/test_dimensional.py``).

Symbols are dimensional: L, D, H in any one length unit, g in that unit per s²,
T in s, angles in radians.  Conversions to the units the user sees (mm, s,
degrees) are made by :mod:`series.physical.dimensional`.

One printing slip is corrected by the derivation: (5.7) as printed divides by
``θ_f - θ_c`` but equates to ``-t̂_e (S_f* - 1)``, which is the group normalised
by ``θ_e - θ_c`` (the slope scale of (2.32d)); normalised by ``θ_f - θ_c`` the
right-hand side is ``-t̂_e (S_f* - 1)/S_f*``.  Table 3's numbers obey the
corrected form (e.g. case 1: -1.8·0.83/1.4 = -1.07 vs -t̂_e·0.55 = -1.06).
"""

import sympy as sp

from . import entrainment
from .symbols import S, Sf

L, D, chi, g = sp.symbols("L D chi g", positive=True)
theta_c, theta_f, theta_e = sp.symbols("theta_c theta_f theta_e", positive=True)
Se, Omega = sp.symbols("Se Omega", positive=True)
R_drum, l_fill = sp.symbols("R_drum l_fill", positive=True)
theta_a_bar, theta_f_bar, theta_e_bar = sp.symbols("theta_a_bar theta_f_bar theta_e_bar",
                                                   positive=True)
Theta_a = sp.symbols("Theta_a", real=True)
theta_a = sp.symbols("theta_a", positive=True)

_H, _T, _U = sp.symbols("H T U", positive=True)

#: §2.2: slope length of a drum of radius R filled to offset l from the centre.
slope_length = 2 * sp.sqrt(R_drum**2 - l_fill**2)

#: §2.1: gravity normal to the slope, g cos θ_c.
g_perp = g * sp.cos(theta_c)


def balances():
    """The scale balances (2.27) and (2.28), as expressions that vanish."""
    return [
        sp.cos(theta_c) ** 2 * Se / _T - _H * _U / L**2,
        _U / _T - g_perp * Se,
        g_perp * Se - sp.sqrt(g_perp) * chi * D * _U / _H ** sp.Rational(3, 2),
    ]


def _solve_scales():
    """Solve (2.27)-(2.28) with cos θ_c as a positive symbol (0 < θ_c < 90°), keeping
    the one solution with H, T, U > 0."""
    c = sp.Symbol("c", positive=True)
    eqs = [b.subs(sp.cos(theta_c), c) for b in balances()]
    sols = [s for s in sp.solve(eqs, [_H, _T, _U], dict=True)
            if all(s[v].is_positive for v in (_H, _T, _U))]
    (sol,) = sols
    return tuple(sp.simplify(sol[v].subs(c, sp.cos(theta_c))) for v in (_H, _T, _U))


#: (2.29)-(2.31), solved from (2.27)-(2.28).
H, T, U = _solve_scales()

#: discharge scale: q = ∫u dy scales as U·H (2.32b,e).
Q = sp.simplify(U * H)

#: dθ/dt per unit dS*/dt*: dθ/dt ≈ cos²θ_c dS/dt (§2.2) with S = S_e S*, t = T t* (2.32).
rate_scale = sp.simplify(sp.cos(theta_c) ** 2 * Se / T)

#: (2.37): the slope brittleness from the three angles (exact tangent form).
sf_of_angles = (sp.tan(theta_f) - sp.tan(theta_c)) / (sp.tan(theta_e) - sp.tan(theta_c))

#: (2.37) inverted: the slope scale S_e = tan θ_e - tan θ_c from θ_f, θ_c and S_f*.
Se_of_failure = (sp.tan(theta_f) - sp.tan(theta_c)) / Sf

#: the erosion angle θ_e from S_e (definition of S_e, §2.3).
theta_e_of_Se = sp.atan(sp.tan(theta_c) + Se)

#: the inclination at dimensionless slope S*: (2.22) with S = S_e S* (2.32d).
theta_of_S = sp.atan(sp.tan(theta_c) + Se * S)

#: time to re-steepen from θ_a to θ_f at drum rotation rate Ω, (2.18) with q = 0.
rest_duration = (theta_f - theta_a) / Omega


def _neutral_angle():
    """θ_n: the fixed point θ_a = θ_f of the fit (5.3) through the mean angles."""
    tn = sp.symbols("tn")
    line = theta_a_bar + Theta_a * (tn - theta_f_bar)
    (root,) = sp.solve(sp.Eq(tn, line), tn)
    return sp.simplify(root)


#: (5.4): neutral angle of the arrest correlation.
neutral_angle = _neutral_angle()

#: (5.6): erosion correlation from the master-curve angles.
Theta_e_of_master = (theta_e_bar - theta_c) / (theta_f_bar - theta_c)

#: (5.7), corrected: (dS*/dt*)_e t_e* = -8 q_e* t_e*, i.e. the group normalised by θ_e - θ_c.
rate_group_e = sp.simplify(sp.powsimp(-8 * entrainment.qe * entrainment.te, force=True))

#: (5.7) normalised by θ_f - θ_c (θ_e - θ_c = (θ_f - θ_c)/S_f*, (5.5) with S_f* = 1/Θ_e).
rate_group_f = sp.simplify(rate_group_e / Sf)

#: (5.7) exactly as printed, for the as-printed comparison.
rate_group_printed = -entrainment.that_e * (Sf - 1)


def check_scales():
    """(2.29)-(2.31) as printed equal the solved scales; they satisfy (2.27)-(2.28)."""
    cl = L * sp.cos(theta_c)
    printed = [
        sp.sqrt(chi * D * cl),
        cl ** sp.Rational(3, 4) / (sp.sqrt(g_perp) * (chi * D) ** sp.Rational(1, 4)),
        sp.sqrt(g_perp) * cl ** sp.Rational(3, 4) / (chi * D) ** sp.Rational(1, 4) * Se,
    ]
    subs = {_H: H, _T: T, _U: U}
    return ([sp.simplify(a - b) for a, b in zip((H, T, U), printed, strict=True)]
            + [sp.simplify(b.subs(subs)) for b in balances()])


def check_rate():
    """dθ/dt = -8 q/L² (2.19): rate_scale · dS*/dt* with dS*/dt* = -8 q* (2.33)."""
    return [sp.simplify(rate_scale - Q / L**2)]


def check_neutral_angle():
    """(5.4) as printed equals the fixed point of (5.3)."""
    printed = theta_a_bar - Theta_a / (1 - Theta_a) * (theta_f_bar - theta_a_bar)
    return [sp.simplify(neutral_angle - printed)]


def check_rate_group():
    """-8 q_e* t_e* = -t̂_e (S_f* - 1) on S_f* > 1 (the right-hand side of (5.7))."""
    s = sp.symbols("s", positive=True)
    return [sp.simplify((rate_group_e - rate_group_printed).subs(Sf, 1 + s))]


def check_brittleness():
    """(2.37) and its inverse are consistent: S_f(θ_e(S_e(S_f))) = S_f."""
    te_ = theta_e_of_Se.subs(Se, Se_of_failure)
    return [sp.simplify(sf_of_angles.subs(theta_e, te_) - Sf)]
