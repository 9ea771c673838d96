"""Print the derived expressions into :mod:`symbolic.generated`.

Run ``python -m slump.symbolic.codegen`` after changing a derivation; the test
``tests/test_codegen.py`` regenerates the text and compares it with the file.
Every generated function takes a numeric context ``ctx`` first (``mpmath.mp``
or a context with the same names), and rationals are printed as
``ctx.mpf(p)/ctx.mpf(q)`` so that no float literal caps the precision.
"""

from pathlib import Path

import sympy as sp
from sympy.printing.pycode import MpmathPrinter

from . import bypass, detrainment, entrainment, scaling
from .symbols import S, Sf, eta, h, lam, phi, psi, ub, w, x

TARGET = Path(__file__).with_name("generated.py")

#: (name, arguments, expression, paper reference) for every generated function.
FUNCTIONS = [
    ("he", (Sf,), entrainment.he, "(3.7) thickness at the end of entrainment"),
    ("qe", (Sf,), entrainment.qe, "(3.9) peak discharge"),
    ("te", (Sf,), entrainment.te, "(3.16) end of entrainment"),
    ("ue", (Sf,), entrainment.ue, "§4 surface velocity at t_e"),
    ("h_of_S", (S, Sf), entrainment.h_of_S, "(3.6) thickness on the orbit"),
    ("q_of_S", (S, Sf), entrainment.q_of_S, "(3.8) discharge on the orbit"),
    ("dS_dt_of_S", (S, Sf), entrainment.dS_dt_of_S, "(3.11) slope rate on the orbit"),
    ("h_of_x", (x, Sf), entrainment.h_of_x, "(3.6) thickness at Ŝ' = x"),
    ("t_of_w", (entrainment.wv, Sf), entrainment.t_of_w, "(3.13) time at w = 1 - Ŝ'^2"),
    ("dt_of_w", (entrainment.wv, Sf), entrainment.dt_of_w, "d t*/dw"),
    ("h_of_w", (entrainment.wv, Sf), entrainment.h_of_w, "(3.6) thickness at w = 1 - Ŝ'^2"),
    ("q_of_w", (entrainment.wv, Sf), entrainment.q_of_w, "(3.8) discharge at w = 1 - Ŝ'^2"),
    ("q_of_x", (x, Sf), entrainment.q_of_x, "(3.8) discharge at Ŝ' = x"),
    ("G54", (x,), entrainment.G54, "(3.14) generalised arcsine G_{5/4}"),
    ("dG54", (x,), entrainment.dG54, "(3.14) derivative of G_{5/4}"),
    ("that_e", (), entrainment.that_e, "(3.15) t̂_e = G_{5/4}(1)"),
    ("t_of_x", (x, Sf), entrainment.t_of_x, "(3.13) time at Ŝ' = x"),
    ("bagnold_u", (eta, h), entrainment.u_bagnold.subs(entrainment.y, eta * h),
     "(3.2) Bagnold velocity at η = y/h"),
    ("bypass_a", (h,), bypass.a, "scale a = 4h^{3/2}/9 of the 0F1 argument"),
    ("E", (lam, h), bypass.E, "entire root function λ^{1/6}K(λ)/(cλ), from (3.25)"),
    ("dE", (lam, h), bypass.dE, "dE/dλ"),
    ("E_inertia", (lam, h), bypass.E_inertia, "first term λF_{2/3}(-aλ) of E"),
    ("E_slope", (lam, h), bypass.E_slope, "second term (16/5)h^{5/2}F_{8/3}(-aλ) of E"),
    ("K_bessel", (lam, h), bypass.K_bessel, "(3.25) as printed"),
    ("K_factor", (h,), bypass.K_factor, "c(h) in λ^{1/6}K = cλE"),
    ("f_mode", (eta, lam, h), bypass.f_mode, "(3.24) eigenfunction, entire form"),
    ("df_mode", (eta, lam, h), bypass.df_mode, "df/dη of (3.24)"),
    ("f_mode_bessel", (eta, lam, h), bypass.f_mode_bessel, "(3.24) as printed"),
    ("u0", (eta, h), bypass.u0, "(3.21b) initial bypass profile"),
    ("root_residual", (lam, h), bypass.root_residual, "∫f dη - λ/(8h) = -E/(8hF_{2/3})"),
    ("norm", (lam, h), bypass.norm, "B(φ_n, φ_n) at a root"),
    ("projection_numerator", (lam, h), bypass.projection_numerator, "B((1,u_0), φ_n)"),
    ("C_coef", (lam, h), bypass.C_coef, "projected coefficient C_n"),
    ("C_coef_root", (lam, h), bypass.C_coef_root, "C_n in the form exact at a root"),
    ("C_numerator", (lam, h), bypass.C_numerator, "C_n = Res C_numerator/E"),
    ("diagonal_numerator", (lam, h), bypass.diagonal_numerator, "C_n² B_n = Res ·/E"),
    ("profile_numerator", (eta, lam, h), bypass.profile_numerator, "C_n f_n(η) = Res ·/E"),
    ("norm_root", (lam, h), bypass.norm_root, "B(φ_n, φ_n) in the form exact at a root"),
    ("Cprime_ratio", (lam, h), bypass.Cprime_ratio, "(3.28) C'_n/C_n at a root"),
    ("Cprime_ratio_general", (lam, h), bypass.Cprime_ratio_general, "-f'(1;λ)/h, any λ"),
    ("Cprime_ratio_bessel", (lam, h), bypass.Cprime_ratio_bessel, "(3.28) as printed"),
    ("q_weight", (lam,), bypass.q_weight, "(3.26) discharge weight"),
    ("F23_at", (lam, h), bypass.F23, "F_{2/3}(-aλ) = 0F1(; 2/3; -aλ)"),
    ("F53_at", (lam, h), bypass.F53, "F_{5/3}(-aλ) = 0F1(; 5/3; -aλ)"),
    ("F83_at", (lam, h), bypass.F83, "F_{8/3}(-aλ) = 0F1(; 8/3; -aλ)"),
    ("wall_of_values", bypass.F_values[:2], bypass.wall_of_values, "wall = F_{5/3}/F_{2/3}"),
    ("nu_over_E", (lam, h) + bypass.F_values[::2], bypass.nu_over_E,
     "C_numerator/E from the 0F1 values F23, F83"),
    ("shape_phi", (bypass.S_sum, bypass.ub_sum, h, bypass.D1), bypass.shape_phi,
     "(3.35a) Boussinesq coefficient of a modal sum"),
    ("shape_psi", (bypass.S_sum, bypass.ub_sum, h, bypass.D2), bypass.shape_psi,
     "(3.35b) dissipation factor of a modal sum"),
    ("detr_dS_dt", (h, ub), detrainment.dS_dt, "(3.32)"),
    ("detr_dh_dt", (S, h, ub, phi, psi), detrainment.dh_dt, "(3.36)"),
    ("detr_dub_dt", (S, h, ub, phi, psi), detrainment.dub_dt, "(3.37)"),
    ("detr_energy", (S, h, ub, phi), detrainment.energy, "kinetic + potential energy"),
    ("arrest_dub_dt", (S, w, phi, psi), detrainment.dub_dt_w, "(3.37) in arrest variables"),
    ("arrest_dt_dxi", (S, w, ub, phi, psi), detrainment.dt_dxi, "dt/dξ, ξ = ln ub"),
    ("arrest_dS_dxi", (S, w, ub, phi, psi), detrainment.dS_dxi, "dS/dξ"),
    ("arrest_dw_dxi", (S, w, phi, psi), detrainment.dw_dxi, "dw/dξ, w = h^{3/2}/ub"),
    ("arrest_w_star", (S, phi, psi), detrainment.w_star, "fixed point of w at arrest"),
    ("arrest_rate", (phi,), detrainment.arrest_rate, "rate of approach to w*"),
]
FUNCTIONS += [(f"transform_weight_{kind}", (lam, h, bypass.wall), expr,
               f"ℓ(1, f(·; λ)) of {kind} in its Laplace transform (bypass, λ = -p)")
              for kind, expr in bypass.transform_weights.items()]
FUNCTIONS += [(f"initial_{kind}", (h,), expr, f"(3.21) {kind} at the start of bypass")
              for kind, expr in bypass.transform_initial.items()]
FUNCTIONS += [(f"E_sf_{i}{j}", (lam, Sf), expr, f"∂^{i}/∂λ^{i} ∂^{j}/∂S_f^{j} of E(λ; h_e*(S_f*))")
              for (i, j), expr in bypass.E_sf_derivatives.items()]
_sc = scaling
_SCALE_ARGS = (_sc.L, _sc.D, _sc.chi, _sc.g, _sc.theta_c)
FUNCTIONS += [
    ("slope_length", (_sc.R_drum, _sc.l_fill), _sc.slope_length, "§2.2 L = 2√(R² - l²)"),
    ("scale_H", _SCALE_ARGS, _sc.H, "(2.29) depth scale H"),
    ("scale_T", _SCALE_ARGS, _sc.T, "(2.30) time scale T"),
    ("scale_U", _SCALE_ARGS + (_sc.Se,), _sc.U, "(2.31) velocity scale U"),
    ("scale_Q", _SCALE_ARGS + (_sc.Se,), _sc.Q, "(2.32) discharge scale U·H"),
    ("scale_rate", _SCALE_ARGS + (_sc.Se,), _sc.rate_scale, "§2.2 dθ/dt per unit dS*/dt*"),
    ("sf_of_angles", (_sc.theta_f, _sc.theta_c, _sc.theta_e), _sc.sf_of_angles,
     "(2.37) S_f* from θ_f, θ_c, θ_e"),
    ("Se_of_failure", (_sc.theta_f, _sc.theta_c, Sf), _sc.Se_of_failure,
     "(2.37) inverted: S_e = tan θ_e - tan θ_c"),
    ("theta_e_of_Se", (_sc.theta_c, _sc.Se), _sc.theta_e_of_Se, "§2.3 θ_e from S_e"),
    ("theta_of_S", (S, _sc.theta_c, _sc.Se), _sc.theta_of_S, "(2.22), (2.32d) θ at S*"),
    ("rest_duration", (_sc.theta_f, _sc.theta_a, _sc.Omega), _sc.rest_duration,
     "(2.18) with q = 0: re-steepening time"),
    ("neutral_angle", (_sc.theta_a_bar, _sc.theta_f_bar, _sc.Theta_a), _sc.neutral_angle,
     "(5.4) neutral angle"),
    ("Theta_e_of_master", (_sc.theta_e_bar, _sc.theta_f_bar, _sc.theta_c),
     _sc.Theta_e_of_master, "(5.6) erosion correlation from master-curve angles"),
    ("rate_group_e", (Sf,), _sc.rate_group_e, "(5.7) normalised by θ_e - θ_c"),
    ("rate_group_f", (Sf,), _sc.rate_group_f, "(5.7) normalised by θ_f - θ_c (corrected)"),
    ("rate_group_printed", (Sf,), _sc.rate_group_printed, "(5.7) as printed"),
]


class _CtxPrinter(MpmathPrinter):
    """mpmath printer whose hypergeometric functions map onto ``ctx`` names."""

    def _print_hyper(self, expr):
        ap, bq, arg = expr.ap, expr.bq, expr.argument
        if len(ap) == 0 and len(bq) == 1:
            return f"mpmath.hyp0f1({self._print(bq[0])}, {self._print(arg)})"
        if len(ap) == 2 and len(bq) == 1:
            a1, a2 = (self._print(v) for v in ap)
            return f"mpmath.hyp2f1({a1}, {a2}, {self._print(bq[0])}, {self._print(arg)})"
        raise NotImplementedError(f"no printer for {expr}")


def _body(expr):
    text = _CtxPrinter({"fully_qualified_modules": True}).doprint(expr)
    return text.replace("mpmath.", "ctx.")


def render():
    """The full text of ``generated.py``."""
    lines = [
        '"""Closed forms of the avalanche model.',
        "",
        "Generated by ``python -m slump.symbolic.codegen`` from the SymPy derivations in",
        "``symbolic/``; do not edit.  Each function takes a numeric context ``ctx``",
        "(``mpmath.mp`` or one with the same names) as its first argument.",
        '"""',
        "",
        "# ruff: noqa: E501",
    ]
    for name, args, expr, ref in FUNCTIONS:
        params = ", ".join(["ctx"] + [str(a) for a in args])
        lines += ["", "", f"def {name}({params}):", f'    """{ref}."""',
                  f"    return {_body(sp.sympify(expr))}"]
    return "\n".join(lines) + "\n"


def main():
    TARGET.write_text(render(), encoding="utf-8")
    print(f"wrote {TARGET.name}: {len(FUNCTIONS)} functions")


if __name__ == "__main__":
    main()
