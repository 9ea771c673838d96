"""Entrainment stage: the Bagnold similarity solution, paper (3.2)-(3.16).

Every expression is derived here from the governing equations (2.33)-(2.37);
the ``check_*`` functions return SymPy expressions that vanish identically
when the derivation is right (they are exercised by ``tests/test_symbolic.py``).

Two printing slips in the paper are corrected by the derivation:

* (3.12) normalises time with ``(S_f* - 1)^{1/4}``, not ``S_f*^{1/4}`` (only the
  former is consistent with (3.11) and (3.16));
* (3.13) uses ``Ŝ' = (S* - 1)/(S_f* - 1)`` (the unit-circle variable of (3.10)),
  not ``S'/S_f*``; and (3.14) reads ``G_φ(x) = x·2F1(1/2, φ/2; 3/2; x²)``
  (the printed form drops the factor ``x``).
"""

import sympy as sp

from .symbols import S, Sf, h, t, x, y

R = sp.Rational
_POINTS = (R(1, 5), R(1, 2), R(9, 10))

#: Bagnold profile (3.2) at thickness ``h``, depth ``y`` below the surface.
u_bagnold = R(2, 3) * (h ** R(3, 2) - y ** R(3, 2))


def momentum_residual(hdot):
    """(2.34) with the ansatz (3.2): returns ``u_t - S - (y^{1/2} u_y)_y``.

    ``hdot`` is dh/dt; the residual is independent of ``y``, which is what makes
    the Bagnold profile an exact similarity solution.
    """
    u_t = sp.diff(u_bagnold, h) * hdot
    return sp.simplify(u_t - S - sp.diff(sp.sqrt(y) * sp.diff(u_bagnold, y), y))


#: (3.4): h^{1/2} dh/dt = S - 1, solved from the vanishing momentum residual.
dh_dt = sp.solve(momentum_residual(sp.Symbol("hd")), sp.Symbol("hd"))[0]

#: (3.3): dS/dt = -8 ∫_0^h u dy with the Bagnold profile.
dS_dt_of_h = sp.simplify(-8 * sp.integrate(u_bagnold, (y, 0, h)))

#: discharge q = ∫_0^h u dy of the Bagnold profile.
q_of_h = sp.simplify(sp.integrate(u_bagnold, (y, 0, h)))

#: (3.6): thickness along the orbit, from the separable ODE (3.5).
h_of_S = R(5, 8) ** R(1, 4) * ((Sf - 1) ** 2 - (S - 1) ** 2) ** R(1, 4)

def _positive(expr):
    """Drop the ``Abs`` SymPy keeps around ``S_f - 1`` (the stage exists only for S_f > 1)."""
    return expr.replace(sp.Abs, lambda arg: arg)


#: (3.7): thickness at the end of entrainment (S = 1).
he = _positive(sp.simplify(h_of_S.subs(S, 1)))

#: (3.8) and (3.9): discharge along the orbit and its peak.
q_of_S = sp.simplify(q_of_h.subs(h, h_of_S))
qe = _positive(sp.simplify(q_of_S.subs(S, 1)))

#: (3.11): dS/dt along the orbit.
dS_dt_of_S = sp.simplify(dS_dt_of_h.subs(h, h_of_S))

#: surface velocity u(0) at the end of entrainment (§4).
ue = sp.simplify(u_bagnold.subs(y, 0).subs(h, he))


def G(phi_, arg):
    """Generalised arcsine (3.14): ``∫_0^x (1-ξ²)^{-φ/2} dξ = x·2F1(1/2, φ/2; 3/2; x²)``."""
    return arg * sp.hyper([R(1, 2), phi_ / 2], [R(3, 2)], arg**2)


#: ``Ĝ = G_{5/4}``, its derivative and the constant t̂_e = G_{5/4}(1) (3.15).
G54 = G(R(5, 4), x)
dG54 = (1 - x**2) ** R(-5, 8)
that_e = sp.sqrt(sp.pi) * sp.gamma(R(3, 8)) / (2 * sp.gamma(R(7, 8)))

#: time normalisation of (3.12) (with the corrected ``(S_f - 1)^{1/4}``).
time_scale = 2 * R(8, 5) ** R(3, 8) * (Sf - 1) ** R(1, 4)

#: (3.16): t_e* = t̂_e / (2 (8/5)^{3/8} (S_f - 1)^{1/4}).
te = that_e / time_scale

#: t*(x) with x = Ŝ' = (S - 1)/(S_f - 1), from (3.13).
t_of_x = (that_e - G54) / time_scale

#: near failure x = Ŝ' → 1 and (3.13) is better solved for w = 1 - x²: the remaining
#: arcsine integral is ½ B_w(3/8, 1/2) = (4/3) w^{3/8} 2F1(3/8, 1/2; 11/8; w), so
#: t̂ = t̂_e - G_{5/4}(x) needs no cancellation at small t.
wv = sp.symbols("w", positive=True)
that_of_w = R(4, 3) * wv ** R(3, 8) * sp.hyper([R(3, 8), R(1, 2)], [R(11, 8)], wv)
t_of_w = that_of_w / time_scale
dt_of_w = sp.diff(t_of_w, wv)


def check_arcsine_near_one(points=_POINTS, digits=40):
    """t̂_e - G_{5/4}(√(1-w)) = (4/3) w^{3/8} 2F1(3/8, 1/2; 11/8; w) at rational w."""
    lhs = that_e - G54.subs(x, sp.sqrt(1 - wv))
    return [sp.N((lhs - that_of_w).subs(wv, p), digits) for p in points]


#: (3.6) and (3.8) on the unit circle (3.10): the radicand (S_f-1)²(1-x²) never
#: rounds negative, unlike (S_f-1)² - (S-1)² near S = S_f.
_s = sp.symbols("s", positive=True)
h_of_x = _positive(sp.simplify(sp.powsimp(sp.factor(
    h_of_S.subs({S: 1 + _s * x, Sf: 1 + _s})), force=True)).subs(_s, Sf - 1))
q_of_x = _positive(sp.simplify(sp.powsimp(sp.factor(
    q_of_S.subs({S: 1 + _s * x, Sf: 1 + _s})), force=True)).subs(_s, Sf - 1))
#: the same in w = 1 - x² (no cancellation in 1 - x² near failure).
h_of_w = sp.simplify(h_of_x.subs(x, sp.sqrt(1 - wv)))
q_of_w = sp.simplify(q_of_x.subs(x, sp.sqrt(1 - wv)))


def check_bagnold_bcs():
    """(2.35), (2.36) and the entrainment condition (3.1) for the profile (3.2)."""
    u_y = sp.diff(u_bagnold, y)
    return [
        sp.limit(u_y, y, 0),
        u_bagnold.subs(y, h),
        sp.simplify(-u_y.subs(y, h) - sp.sqrt(h)),
    ]


def check_orbit():
    """(3.6) solves (3.5) with h = 0 at S = S_f."""
    lhs = -R(16, 5) * h_of_S**3 * sp.diff(h_of_S, S)
    return [sp.simplify(lhs - (S - 1)), h_of_S.subs(S, Sf)]


def check_time():
    """t*(S) from (3.13) satisfies dt/dS = 1/(dS/dt) (3.11), t(S_f) = 0, and
    G_{5/4}(1) equals the Gamma-function constant (3.15).

    Evaluated on the orbit ``S = 1 + s·x``, ``S_f = 1 + s`` with ``s > 0`` and
    ``0 < x < 1``, where the radicals are real.
    """
    s, xp = sp.symbols("s xp", positive=True)
    on_orbit = {S: 1 + s * xp, Sf: 1 + s}
    dtdS = -dG54.subs(x, xp) / s / time_scale.subs(Sf, 1 + s)
    return [
        sp.simplify(sp.powsimp(dtdS * dS_dt_of_S.subs(on_orbit) - 1, force=True)),
        sp.simplify(t_of_x.subs(x, 1)),
        sp.simplify(sp.hyperexpand(G54.subs(x, 1)) - that_e),
    ]


def check_arcsine_derivative(points=_POINTS, digits=40):
    """dG_{5/4}/dx = (1-x²)^{-5/8} (3.14), checked at rational points to ``digits``."""
    d = sp.diff(G54, x)
    return [sp.N((d - dG54).subs(x, p), digits) for p in points]


def check_peak_forms():
    """(3.16): the two printed forms of t_e* agree, and (3.4) is the stated ODE."""
    alt = R(1, 4) * R(5, 2) ** R(3, 10) * that_e * qe ** R(-1, 5)
    s = sp.symbols("s", positive=True)
    return [
        sp.simplify((te - alt).subs(Sf, 1 + s)),
        sp.simplify(dh_dt - (S - 1) / sp.sqrt(h)),
    ]


__all__ = ["t", "h_of_S", "he", "q_of_S", "qe", "te", "ue", "dS_dt_of_S", "G54", "that_e"]
