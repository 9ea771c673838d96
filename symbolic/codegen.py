"""Print the derived expressions into :mod:`symbolic.generated`.

Run ``python -m slump.symbolic.codegen`` after changing a derivation; the test
``tests/test_codegen.py`` regenerates the text and compares it with the file.
Every generated function takes a numeric context ``ctx`` first (a private
``mpmath.MPContext`` or the float64 context, or one with the same names), and
rationals are printed as ``ctx.mpf(p)/ctx.mpf(q)`` so that no float literal caps
the precision.

Besides closed forms, :data:`TAYLOR` lists ODE systems y' = f(y) whose Taylor
coefficients are generated as recurrences (automatic differentiation of the SymPy
right-hand side, :class:`Recurrences`): the right-hand side is split into sums,
products, quotients, rational powers and exponentials of series, and each of those
gets the classical recurrence for its k-th coefficient from the coefficients
below k (Moore 1966; Jorba & Zou 2005).  Forward-mode derivatives of the same
graph give the variational equations along the way (the input sensitivities).
The recurrences use only ``+ - * /``, ``**`` (at order 0), ``ctx.exp`` and the dot
product ``ctx.fdot``, so any context with those names runs them: mpmath, float64
or, for a validated step, balls.
"""

from pathlib import Path

import sympy as sp
from sympy.printing.pycode import MpmathPrinter

from . import bypass, detrainment, entrainment, scaling, weak
from .symbols import S, Sf, eta, h, lam, phi, psi, ub, w, x

TARGET = Path(__file__).with_name("generated.py")


def _named(module, args, references):
    """Table rows of functions of ``args`` named as the expressions of ``module`` they
    print: ``references`` is {name: paper reference}, in the order of the generated file."""
    return [(name, args, getattr(module, name), ref) for name, ref in references.items()]


#: (name, arguments, expression, paper reference) for every generated function.
FUNCTIONS = [
    *_named(entrainment, (Sf,), {"he": "(3.7) thickness at the end of entrainment",
                                 "qe": "(3.9) peak discharge",
                                 "te": "(3.16) end of entrainment",
                                 "ue": "§4 surface velocity at t_e"}),
    *_named(entrainment, (S, Sf), {"h_of_S": "(3.6) thickness on the orbit",
                                   "q_of_S": "(3.8) discharge on the orbit",
                                   "dS_dt_of_S": "(3.11) slope rate on the orbit"}),
    ("h_of_x", (x, Sf), entrainment.h_of_x, "(3.6) thickness at Ŝ' = x"),
    *_named(entrainment, (entrainment.wv, Sf), {
        "t_of_w": "(3.13) time at w = 1 - Ŝ'^2", "dt_of_w": "d t*/dw",
        "h_of_w": "(3.6) thickness at w = 1 - Ŝ'^2",
        "q_of_w": "(3.8) discharge at w = 1 - Ŝ'^2"}),
    ("q_of_x", (x, Sf), entrainment.q_of_x, "(3.8) discharge at Ŝ' = x"),
    *_named(entrainment, (x,), {"G54": "(3.14) generalised arcsine G_{5/4}",
                                "dG54": "(3.14) derivative of G_{5/4}"}),
    ("that_e", (), entrainment.that_e, "(3.15) t̂_e = G_{5/4}(1)"),
    ("t_of_x", (x, Sf), entrainment.t_of_x, "(3.13) time at Ŝ' = x"),
    ("bagnold_u", (eta, h), entrainment.u_bagnold.subs(entrainment.y, eta * h),
     "(3.2) Bagnold velocity at η = y/h"),
    ("bypass_a", (h,), bypass.a, "scale a = 4h^{3/2}/9 of the 0F1 argument"),
    *_named(bypass, (lam, h), {
        "E": "entire root function λ^{1/6}K(λ)/(cλ), from (3.25)", "dE": "dE/dλ",
        "E_inertia": "first term λF_{2/3}(-aλ) of E",
        "E_slope": "second term (16/5)h^{5/2}F_{8/3}(-aλ) of E",
        "K_bessel": "(3.25) as printed"}),
    ("bessel_kappa", (lam, h), bypass.kappa, "κ = (4/3)λ^{1/2}h^{3/4}, the Bessel argument"),
    ("slope_ratio_bessel", (lam, h), bypass.slope_ratio_bessel,
     "E_slope/E_inertia = 8h J_{5/3}(κ)/(λ² J_{-1/3}(κ))"),
    ("slope_ratio_of_values", (bypass.kappa_symbol, h) + bypass.J_values,
     bypass.slope_ratio_of_values, "E_slope/E_inertia from κ, J_{5/3}(κ), J_{-1/3}(κ) "
     "(the J scaled alike)"),
    ("K_factor", (h,), bypass.K_factor, "c(h) in λ^{1/6}K = cλE"),
    *_named(bypass, (eta, lam, h), {"f_mode": "(3.24) eigenfunction, entire form",
                                    "df_mode": "df/dη of (3.24)",
                                    "f_mode_bessel": "(3.24) as printed"}),
    ("u0", (eta, h), bypass.u0, "(3.21b) initial bypass profile"),
    *_named(bypass, (lam, h), {
        "root_residual": "∫f dη - λ/(8h) = -E/(8hF_{2/3})",
        "norm": "B(φ_n, φ_n) at a root", "projection_numerator": "B((1,u_0), φ_n)",
        "C_coef": "projected coefficient C_n", "C_coef_root": "C_n in the form exact at a root",
        "C_numerator": "C_n = Res C_numerator/E",
        "diagonal_numerator": "C_n² B_n = Res ·/E"}),
    ("profile_numerator", (eta, lam, h), bypass.profile_numerator, "C_n f_n(η) = Res ·/E"),
    *_named(bypass, (lam, h), {
        "norm_root": "B(φ_n, φ_n) in the form exact at a root",
        "Cprime_ratio": "(3.28) C'_n/C_n at a root",
        "Cprime_ratio_general": "-f'(1;λ)/h, any λ",
        "Cprime_ratio_bessel": "(3.28) as printed"}),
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
    ("shape_phi_rate", (bypass.S_sum, bypass.ub_sum, h, bypass.D1, bypass.dS_sum,
                        bypass.dub_sum, bypass.dD1), bypass.shape_phi_rate,
     "dφ/dτ of (3.35a) from the rates of the sums"),
    ("shape_psi_rate", (bypass.S_sum, bypass.ub_sum, h, bypass.D2, bypass.dS_sum,
                        bypass.dub_sum, bypass.dD2), bypass.shape_psi_rate,
     "dψ/dτ of (3.35b) from the rates of the sums"),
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
FUNCTIONS += weak.FORMS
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


#: (name, states, right-hand sides, parameters, sensitivities, reference) of every system
#: whose Taylor recurrences are generated (:class:`Recurrences`).
TAYLOR = [
    ("arrest_taylor", detrainment.ARREST_STATES, detrainment.arrest_rhs, (phi, psi), {},
     "the arrest system d/ds of (t, S, w, ub, U = ub^{8/3}), s = ln(ub_d/ub)"),
    ("arrest_sensitivity_taylor", detrainment.ARREST_STATES, detrainment.arrest_rhs, (phi, psi),
     detrainment.SENSITIVITIES,
     "the arrest system and its variations in the directions w0, ub0, φ, ψ"),
]


#: (name, arguments, expressions, reference) of tuple-valued closed forms: common
#: subexpressions are computed once and integer powers are printed as products, so that
#: power-series arguments (python-flint arb_series) need products only.
_dn = detrainment
_Q = ((_dn.Q, _dn.newton_Q),)
#: (name, arguments, expressions, reference, prelude): the prelude's (symbol, value) pairs
#: are assigned first (here Q, one Newton step for 1/D from Q0) and returned first.
SYSTEMS = [
    ("E_terms", (lam, h), (bypass.E_inertia, bypass.E_slope, bypass.dE, bypass.C_coef_root,
                           bypass.C_coef_root * bypass.Cprime_ratio),
     "the two terms λF_{2/3}(-aλ), (16/5)h^{5/2}F_{8/3}(-aλ) of E, dE/dλ, and C_n, C'_n in "
     "the forms exact at a root: the second-precision check of a root and of its "
     "coefficients, their 0F1 values computed once", ()),
    ("E_and_dE", (lam, h), (bypass.E, bypass.dE),
     "E and dE/dλ, their 0F1 values computed once (a Newton step on E)", ()),
    ("mode_terms", (lam, h), (bypass.C_coef_root, bypass.C_coef_root * bypass.Cprime_ratio,
                              bypass.norm_root),
     "C_n, C'_n (3.28) and B(φ_n, φ_n) in the forms exact at a root, their 0F1 values "
     "computed once", ()),
    ("arrest_newton_rates", (S, _dn.v, _dn.U, _dn.Q0, phi, psi), _dn.newton_rhs[1:],
     "Q = 1/D refined from Q0, and d/ds of (S, v = w^{1/3})", _Q),
    ("arrest_newton_time_rate", (S, _dn.v, ub, _dn.Q0, phi, psi), _dn.newton_rhs[:1],
     "Q = 1/D refined from Q0, and dt/ds", _Q),
    ("arrest_newton_jacobian", (S, _dn.v, _dn.U, _dn.Q0, phi, psi), _dn.newton_jacobian,
     "Q = 1/D refined from Q0, and ∂(dS/ds, dv/ds)/∂(S, v), rows S then v", _Q),
]


class _Const:
    """A series-independent value: its SymPy expression and the code naming it."""

    def __init__(self, expr, text):
        self.expr, self.text = expr, text


class _Node:
    """A series of the recurrence graph: ``kind`` is state, lin, mul, div, pow or exp."""

    def __init__(self, kind, args, name):
        self.kind, self.args, self.name = kind, args, name


class Recurrences:
    """Taylor-coefficient recurrences of y' = f(y) from SymPy right-hand sides.

    ``series(expr)`` turns an expression into a graph of nodes (shared subexpressions
    are one node); each node's coefficient k follows from the coefficients below k:

    * lin  c = Σ c_i a_i + c_0:       c_k = Σ c_i a_{i,k} (+ c_0 at k = 0)
    * mul  c = a b:                    c_k = Σ_{j≤k} a_j b_{k-j}
    * div  q = a / b:                  q_k = (a_k - Σ_{1≤j≤k} b_j q_{k-j}) / b_0
    * pow  p = a^r:                    p_k = Σ_{1≤j≤k} ((r+1) j - k) a_j p_{k-j} / (k a_0)
    * exp  e = exp(a):                 e_k = Σ_{1≤j≤k} j a_j e_{k-j} / k

    and a state's coefficient k + 1 is its right-hand side's coefficient k over k + 1.
    ``sensitivities`` maps a direction name to the initial variations {state: value}
    (a change of the initial state) or to a parameter symbol; the tangent of every node
    (d(ab) = da b + a db, dq = (da - q db)/b, dp = r (p/a) da, de = e da) gives the
    variational equations of the states that move in that direction.
    """

    def __init__(self, states, rhs, params, sensitivities):
        self.states, self.params = tuple(states), tuple(params)
        self.const_lines, self.nodes = [], []
        self._consts, self._memo, self._structural = {}, {}, {}
        self.state_nodes = {st: _Node("state", (), f"{st}_c") for st in self.states}
        self.rhs = [self.series(f) for f in rhs]
        self.tangents = []  # (direction, state, node, initial value expr, rhs)
        for direction, spec in sensitivities.items():
            self._add_direction(direction, spec)

    # --- building the graph ----------------------------------------------------------
    def const(self, expr):
        """The _Const of a series-independent expression (None for 0)."""
        expr = sp.sympify(expr)
        if expr == 0:
            return None
        if expr not in self._consts:
            if expr.is_Integer or expr in self.params:
                text = str(expr)
            else:
                text = f"c{len(self.const_lines)}"
                self.const_lines.append((text, _body(expr)))
            self._consts[expr] = _Const(expr, text)
        return self._consts[expr]

    def _new(self, kind, *args):
        """A new node, or the existing one of the same kind on the same arguments."""
        key = (kind, *(tuple((id(c), id(a)) for c, a in st) if kind == "lin" and i == 0
                       else id(st) for i, st in enumerate(args)))
        if key not in self._structural:
            node = _Node(kind, args, f"x{len(self.nodes)}")
            self.nodes.append(node)
            self._structural[key] = node
        return self._structural[key]

    def series(self, expr):
        """The node of a state-dependent expression."""
        expr = sp.sympify(expr)
        if expr in self.state_nodes:
            return self.state_nodes[expr]
        if expr not in self._memo:
            if not expr.free_symbols & set(self.states):
                raise ValueError(f"{expr} does not depend on the states")
            if expr.is_Add:
                node = self._add(expr)
            elif expr.is_Mul:
                node = self._mul(expr)
            elif expr.is_Pow:
                node = self._pow(expr)
            elif isinstance(expr, sp.exp):
                node = self._new("exp", self.series(expr.args[0]))
            else:
                raise NotImplementedError(f"no Taylor recurrence for {expr}")
            self._memo[expr] = node
        return self._memo[expr]

    def _lin(self, terms, c0):
        """Σ c a + c0 over (c: _Const or None for 1, a: node); a lone unit term is itself."""
        if c0 is None and len(terms) == 1 and terms[0][0] is None:
            return terms[0][1]
        return self._new("lin", tuple(terms), c0)

    def _unit(self, c):
        return None if c.expr == 1 else c

    def _add(self, expr):
        constant, terms = sp.Integer(0), {}
        for arg in expr.args:
            c, rest = arg.as_independent(*self.states, as_Add=False)
            if rest == 1:
                constant += arg
            else:
                terms[rest] = terms.get(rest, 0) + c
        pairs = [(self._unit(self.const(c)), self.series(rest))
                 for rest, c in terms.items() if c != 0]
        return self._lin(pairs, self.const(constant))

    def _mul(self, expr):
        c, rest = expr.as_independent(*self.states, as_Add=False)
        if c != 1:
            return self._lin([(self.const(c), self.series(rest))], None)
        num, den = [], []
        for f in rest.args:
            base, e = f.as_base_exp()
            (den if e.is_Number and e < 0 else num).append(base ** -e if e.is_Number and e < 0
                                                           else f)
        if not den:
            return self._new("mul", self.series(sp.Mul(*num[:-1])), self.series(num[-1]))
        top = self.series(sp.Mul(*num)) if num else self.const(1)
        return self._new("div", top, self.series(sp.Mul(*den)))

    def _pow(self, expr):
        base, e = expr.as_base_exp()
        if not e.is_Rational:
            raise NotImplementedError(f"no Taylor recurrence for {expr}")
        if e.is_Integer and e >= 2:
            return self._new("mul", self.series(base ** (e - 1)), self.series(base))
        if e.is_Integer and e < 0:
            return self._new("div", self.const(1), self.series(base ** -e))
        return self._new("pow", self.series(base), self.const(e), self.const(e + 1))

    # --- forward-mode derivatives (variational equations) ----------------------------
    def _add_direction(self, direction, spec):
        param = None if isinstance(spec, dict) else spec
        moving = set() if param is not None else set(spec)
        while True:  # states whose variation is not identically zero
            grown = {st for st, f in zip(self.states, self.rhs)
                     if st not in moving and self._varies(f, param, moving, {})}
            if not grown:
                break
            moving |= grown
        tangent_states = {st: _Node("state", (), f"{st}_{direction}_c")
                          for st in self.states if st in moving}
        memo = {}
        for st, f in zip(self.states, self.rhs):
            if st in moving:
                rhs = self._tangent(f, param, tangent_states, memo)
                start = sp.sympify(spec.get(st, 0)) if param is None else sp.Integer(0)
                self.tangents.append((direction, st, tangent_states[st], start, rhs))

    def _varies(self, ref, param, moving, memo):
        if isinstance(ref, _Const):
            return param is not None and sp.diff(ref.expr, param) != 0
        if ref is None:
            return False
        if id(ref) not in memo:
            if ref.kind == "state":
                memo[id(ref)] = any(st in moving for st, n in self.state_nodes.items() if n is ref)
            elif ref.kind == "lin":
                terms, c0 = ref.args
                memo[id(ref)] = (self._varies(c0, param, moving, memo)
                                 or any(self._varies(c, param, moving, memo)
                                        or self._varies(a, param, moving, memo)
                                        for c, a in terms))
            else:
                memo[id(ref)] = any(self._varies(a, param, moving, memo) for a in ref.args
                                    if isinstance(a, (_Node, _Const)))
        return memo[id(ref)]

    def _tangent(self, ref, param, tangent_states, memo):
        """The tangent node (or _Const, or None for 0) of ``ref``."""
        if ref is None:
            return None
        if isinstance(ref, _Const):
            return None if param is None else self.const(sp.diff(ref.expr, param))
        if id(ref) in memo:
            return memo[id(ref)]
        d = lambda a: self._tangent(a, param, tangent_states, memo)  # noqa: E731
        if ref.kind == "state":
            st = next(st for st, n in self.state_nodes.items() if n is ref)
            out = tangent_states.get(st)
        elif ref.kind == "lin":
            terms, c0 = ref.args
            pairs = []
            for c, a in terms:
                da, dc = d(a), d(c)
                if da is not None:
                    pairs.append((c, da))
                if dc is not None:
                    pairs.append((self._unit(dc), a))
            out = self._series_or_const(pairs, d(c0))
        elif ref.kind == "mul":
            a, b = ref.args
            da, db = d(a), d(b)
            pairs = ([(None, self._new("mul", da, b))] if da is not None else []) + (
                [(None, self._new("mul", a, db))] if db is not None else [])
            out = self._series_or_const(pairs, None)
        elif ref.kind == "div":
            a, b = ref.args
            da, db = d(a), d(b)
            pairs, c0 = [], None
            if isinstance(da, _Const):
                c0 = da
            elif da is not None:
                pairs.append((None, da))
            if db is not None:
                pairs.append((self.const(-1), self._new("mul", ref, db)))
            top = self._series_or_const(pairs, c0)
            out = None if top is None else self._new("div", top, b)
        elif ref.kind == "pow":
            a, r, _ = ref.args
            da = d(a)
            out = None if da is None else self._lin(
                [(r, self._new("mul", self._new("div", ref, a), da))], None)
        else:  # exp
            da = d(ref.args[0])
            out = None if da is None else self._new("mul", ref, da)
        memo[id(ref)] = out
        return out

    def _series_or_const(self, pairs, c0):
        if not pairs:
            return c0
        return self._lin(pairs, c0)

    # --- code ------------------------------------------------------------------------
    def lines(self, name, ref):
        """The function ``name`` computing every coefficient list."""
        outputs = [(str(st), self.state_nodes[st], rhs) for st, rhs in zip(self.states, self.rhs)]
        outputs += [(f"{st}_{direction}", node, rhs)
                    for direction, st, node, _, rhs in self.tangents]
        tangent_args = [f"{st}_{direction}" for direction, st, _, _, _ in self.tangents]
        params = ", ".join(["ctx", "order"] + [str(st) for st in self.states] + tangent_args
                           + [str(p) for p in self.params])
        names = ", ".join(o for o, _, _ in outputs)
        out = ["", "", f"def {name}({params}):",
               f'    """Taylor coefficients of {ref}, order 0 … ``order``.',
               "",
               f"    Returns the coefficient lists of ({names}).",
               '    """']
        out += [f"    {c} = {code}" for c, code in self.const_lines]
        out += [f"    {st}_c = [{st}]" for st in self.states]
        out += [f"    {node.name} = [{arg}]"
                for (_, _, node, _, _), arg in zip(self.tangents, tangent_args)]
        derivs, body = set(), []
        for node in self.nodes:
            body += self._statements(node, derivs)
        for _, node, rhs in outputs:
            body.append(f"{node.name}.append({self._coef(rhs)} / (k + 1))")
        out += [f"    {node.name} = []" for node in self.nodes]
        out += [f"    d{b} = []" for b in sorted(derivs)]
        out += ["    for k in range(order):"] + [f"        {s}" for s in body]
        out += [f"    return {', '.join(n.name for _, n, _ in outputs)},", "", "",
                f"{name}_outputs = ({', '.join(repr(o) for o, _, _ in outputs)},)"]
        if self.tangents:
            out += ["", "", f"def {name}_start(ctx, {', '.join(str(st) for st in self.states)}):",
                    f'    """Initial variations ({", ".join(tangent_args)}) for {name}."""',
                    f"    return {', '.join(_start(start) for _, _, _, start, _ in self.tangents)}"]
        return out

    def _coef(self, ref):
        if isinstance(ref, _Const):
            return f"({ref.text} if not k else 0)"
        if ref is None:
            return "0"
        return f"{ref.name}[k]"

    def _statements(self, node, derivs):
        nm, a = node.name, node.args
        if node.kind == "lin":
            terms, c0 = a
            parts = [f"{n.name}[k]" if c is None else f"-{n.name}[k]" if c.expr == -1
                     else f"{c.text} * {n.name}[k]" for c, n in terms]
            if c0 is not None:
                parts.append(f"({c0.text} if not k else 0)")
            return [f"{nm}.append({' + '.join(parts).replace(' + -', ' - ')})"]
        if node.kind == "mul":
            return [f"{nm}.append(ctx.fdot({a[0].name}[:k + 1], {a[1].name}[k::-1]))"]
        if node.kind == "div":
            top, b = a
            return [f"{nm}.append(({self._coef(top)} - ctx.fdot({b.name}[1:k + 1], "
                    f"{nm}[k - 1::-1])) / {b.name}[0])"]
        base = a[0].name
        pre = [] if base in derivs else [f"d{base}.append(k * {base}[k])"]
        derivs.add(base)
        if node.kind == "pow":
            r, r1 = a[1].text, a[2].text
            return pre + [f"{nm}.append({base}[0] ** {r} if not k else ({r1} * ctx.fdot("
                          f"d{base}[1:k + 1], {nm}[k - 1::-1]) - k * ctx.fdot({base}[1:k + 1], "
                          f"{nm}[k - 1::-1])) / (k * {base}[0]))"]
        return pre + [f"{nm}.append(ctx.exp({base}[0]) if not k else ctx.fdot(d{base}[1:k + 1], "
                      f"{nm}[k - 1::-1]) / k)"]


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


class _ProductPrinter(_CtxPrinter):
    """Products with the series-independent factors first (cheap scalar multiplications)
    and the series factors after them."""

    def __init__(self, series):
        super().__init__({"fully_qualified_modules": True})
        self.series = series

    def _print_Mul(self, expr):
        scalar, rest = expr.as_independent(*self.series, as_Add=False)
        if rest == 1 or scalar == 1:
            return super()._print_Mul(expr)
        factors = "*".join(self.parenthesize(f, 50) for f in sp.Mul.make_args(rest))
        if scalar == -1:
            return f"-{factors}"
        return f"{self.parenthesize(scalar, 50)}*{factors}"

    def _print_Pow(self, expr, rational=False):
        if expr.base in self.series and expr.exp == 2:
            return f"{expr.base}*{expr.base}"
        return super()._print_Pow(expr, rational=rational)


def _power_chains(exprs, series):
    """Integer powers of series symbols replaced by symbols computed by repeated squaring
    (shared by all expressions): (definitions, expressions)."""
    defs, names = [], {}

    def power(base, n):
        if n == 1:
            return base
        if (base, n) not in names:
            half = power(base, n // 2)
            value = half * half if n % 2 == 0 else power(base, n - 1) * base
            names[(base, n)] = sp.Symbol(f"{base}_{n}")
            defs.append((names[(base, n)], value))
        return names[(base, n)]

    def replace(expr):
        pows = [p for p in expr.atoms(sp.Pow) if p.base in series and p.exp.is_Integer
                and p.exp >= 2]
        return expr.xreplace({p: power(p.base, int(p.exp)) for p in pows})

    out = [replace(e) for e in exprs]
    return defs, out


def _system_lines(name, args, exprs, ref, prelude):
    """A tuple-valued closed form with its common subexpressions computed once."""
    params = ", ".join(["ctx"] + [str(a) for a in args])
    given = {s for s, _ in prelude}
    series = {a for a in args if a not in (phi, psi)} | given
    powers, exprs = _power_chains([e for _, e in prelude] + list(exprs), series)
    shared, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"))
    definitions = powers + shared
    needs_given = set(given)  # definitions that depend on a prelude symbol come after it
    for s, e in definitions:
        if e.free_symbols & needs_given:
            needs_given.add(s)
    steps = ([d for d in definitions if d[0] not in needs_given]
             + [(s, e) for (s, _), e in zip(prelude, reduced)]
             + [d for d in definitions if d[0] in needs_given and d[0] not in given])
    for s, e in steps:  # what depends on a series is a series
        if e.free_symbols & series:
            series.add(s)
    printer = _ProductPrinter(series)
    text = lambda e: printer.doprint(e).replace("mpmath.", "ctx.")  # noqa: E731
    lines = ["", "", f"def {name}({params}):", f'    """{ref}."""']
    lines += [f"    {s} = {text(e)}" for s, e in steps]
    results = [str(s) for s, _ in prelude] + [text(e) for e in reduced[len(prelude):]]
    return lines + [f"    return {', '.join(results)},"]


def _start(expr):
    """An initial value as a number of the context (ints too)."""
    return f"ctx.mpf({int(expr)})" if expr.is_Integer else _body(expr)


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
        "(a private ``mpmath.MPContext`` or the float64 context, or one with the same",
        "names) as its first argument.",
        '"""',
        "",
        "# ruff: noqa: E501",
    ]
    for name, args, expr, ref in FUNCTIONS:
        params = ", ".join(["ctx"] + [str(a) for a in args])
        lines += ["", "", f"def {name}({params}):", f'    """{ref}."""',
                  f"    return {_body(sp.sympify(expr))}"]
    for entry in SYSTEMS:
        lines += _system_lines(*entry)
    for name, states, rhs, params, sensitivities, ref in TAYLOR:
        lines += Recurrences(states, rhs, params, sensitivities).lines(name, ref)
    return "\n".join(lines) + "\n"


def main():
    TARGET.write_text(render(), encoding="utf-8")
    print(f"wrote {TARGET.name}: {len(FUNCTIONS) + len(SYSTEMS)} functions, "
          f"{len(TAYLOR)} Taylor recurrences")


if __name__ == "__main__":
    main()
