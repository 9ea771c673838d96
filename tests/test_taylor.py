"""Taylor coefficients: the generated recurrences, their tangents, Newton's iteration.

Sources of the expected values, each test says which:

* manufactured systems with closed-form solutions (exp, 1/(1-τ), √(1+2τ), ...): the
  Taylor coefficients of the solution by SymPy's ``series`` (exact rationals);
* the arrest system's coefficients as iterated Lie derivatives L_f^k x / k! computed by
  SymPy (an independent way to the same coefficients);
* the tangents (variational recurrences) against central differences of the plain
  recurrences at 50 digits;
* Newton's iteration on power series in balls (series.model.detrainment.arb_newton) against the
  recurrences at 30 more digits, and the arrest it gives against the recurrences' arrest.
"""

import math

import mpmath
import pytest
import sympy as sp
from flint import arb
from slump.eigen.arb import series_workprec, to_arb
from slump.series.model.detrainment import arb_newton, taylor
from slump.symbolic import codegen, detrainment
from slump.symbolic import generated as gen

y_, x_, p_ = sp.symbols("y x p", real=True)
tau = sp.Symbol("tau")


def _compile(states, rhs, params=(), sensitivities=None):
    """The recurrence function that codegen would generate for this system."""
    rec = codegen.Recurrences(states, rhs, params, sensitivities or {})
    namespace = {}
    exec("\n".join(rec.lines("f", "a test system")), namespace)  # noqa: S102
    return namespace["f"], namespace.get("f_start")


def _mp(ctx, expr):
    """An exact SymPy number in ``ctx`` (through a 70-digit decimal, not a float)."""
    return ctx.mpf(str(sp.N(expr, 70)))


def _ctx(dps):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


#: y' = f(y), y(0), and the solution: sums, products, quotients, powers, exp.
MANUFACTURED = [
    ("linear", -y_, 1, sp.exp(-tau)),
    ("product", y_**2, 1, 1 / (1 - tau)),
    ("quotient", 1 / y_, 1, sp.sqrt(1 + 2 * tau)),
    ("power", y_ ** sp.Rational(3, 2), 1, (1 - tau / 2) ** -2),
    ("exp", sp.exp(-y_), 0, sp.log(1 + tau)),
    ("sum-quotient", 1 + 1 / (1 + y_), 0, None),
]


@pytest.mark.parametrize("name, rhs, y0, solution", MANUFACTURED,
                         ids=[m[0] for m in MANUFACTURED])
def test_recurrences_on_manufactured_systems(name, rhs, y0, solution):
    """The generated recurrences give the Taylor coefficients of the exact solution
    (SymPy ``series``; for the rational right-hand side without one, the Lie derivatives
    L^k y / k!, L g = g' f, by SymPy) to 1e-35 at 40 digits, 16 coefficients."""
    f, _ = _compile((y_,), (rhs,))
    ctx = _ctx(40)
    (got,) = f(ctx, 15, ctx.mpf(y0))
    if solution is None:
        want, term = [], y_
        for k in range(16):
            want.append(term.subs(y_, y0) / math.factorial(k))
            term = sp.cancel(sp.diff(term, y_) * rhs)
    else:
        series = sp.series(solution, tau, 0, 16).removeO()
        want = [series.coeff(tau, k) for k in range(16)]
    for k, (a, b) in enumerate(zip(got, want)):
        b = _mp(ctx, b)
        assert abs(a - b) <= ctx.mpf(10) ** -35 * max(1, abs(b)), (name, k)


def test_rotation_and_tangents():
    """x' = -p y, y' = p x from (1, 0): x = cos(pτ), y = sin(pτ); the tangent in p
    (∂x/∂p = -τ sin pτ, ∂y/∂p = τ cos pτ) and in the initial x (cos, sin again) from the
    generated forward derivatives, against SymPy's series at p = 3/2 (40 digits, 1e-35)."""
    f, start = _compile((x_, y_), (-p_ * y_, p_ * x_), (p_,), {"x0": {x_: 1}, "p": p_})
    ctx = _ctx(40)
    p = sp.Rational(3, 2)
    out = f(ctx, 14, ctx.mpf(1), ctx.mpf(0), *start(ctx, 1, 0), ctx.mpf(3) / 2)
    closed = {"x": sp.cos(p_ * tau), "y": sp.sin(p_ * tau)}
    want = [closed["x"], closed["y"], closed["x"], closed["y"],
            sp.diff(closed["x"], p_), sp.diff(closed["y"], p_)]
    for got, w in zip(out, want):
        series = sp.series(w.subs(p_, p), tau, 0, 15).removeO()
        for k, a in enumerate(got):
            b = _mp(ctx, series.coeff(tau, k))
            assert abs(a - b) <= ctx.mpf(10) ** -35, k


def _arrest_point():
    """A detrainment-like state with exact (dyadic) coordinates."""
    return {detrainment.t: sp.Rational(1, 8), detrainment.S: sp.Rational(-9, 8),
            detrainment.w: sp.Rational(41, 4), detrainment.ub: sp.Rational(9, 64),
            detrainment.U: sp.Rational(9, 64) ** sp.Rational(8, 3),
            detrainment.phi: sp.Rational(99, 64), detrainment.psi: sp.Rational(115, 32)}


def test_arrest_taylor_equals_lie_derivatives():
    """gen.arrest_taylor against L_f^k x / k! by SymPy (k ≤ 3: the expressions grow ten
    times per order) at an exact state; 50 digits, tolerance 1e-40 relative to
    max(1, |coefficient|).  Higher orders: test_newton_series_equal_recurrences."""
    pt = _arrest_point()
    states, rhs = detrainment.ARREST_STATES, detrainment.arrest_rhs
    ctx = _ctx(50)
    mp = {k: _mp(ctx, v) for k, v in pt.items()}
    got = gen.arrest_taylor(ctx, 3, *[mp[x] for x in states], mp[detrainment.phi],
                            mp[detrainment.psi])
    for i, x in enumerate(states[:3]):
        term = x
        for k in range(4):
            want = _mp(ctx, term.subs(pt)) / math.factorial(k)
            assert abs(got[i][k] - want) <= ctx.mpf(10) ** -40 * max(1, abs(want)), (x, k)
            term = sum(sp.diff(term, s) * f for s, f in zip(states, rhs))


@pytest.mark.parametrize("direction", ["w0", "ub0", "phi", "psi"])
def test_tangents_equal_central_differences(direction):
    """The variational recurrences (gen.arrest_sensitivity_taylor) against central
    differences of gen.arrest_taylor with step 1e-20 at 50 digits: 9 coefficients of
    t, S, w agree to 1e-15 (the difference's error is about 1e-40/1e-20 and step²)."""
    ctx = _ctx(50)
    pt = {k: _mp(ctx, v) for k, v in _arrest_point().items()}
    states = detrainment.ARREST_STATES
    y = [pt[x] for x in states]
    phi, psi = pt[detrainment.phi], pt[detrainment.psi]
    names = gen.arrest_sensitivity_taylor_outputs
    tangents = gen.arrest_sensitivity_taylor(ctx, 8, *y, *gen.arrest_sensitivity_taylor_start(
        ctx, *y), phi, psi)
    d = ctx.mpf(10) ** -20

    def shifted(sign):
        yy, p, q = list(y), phi, psi
        if direction == "w0":
            yy[2] += sign * d
        elif direction == "ub0":
            yy[3] += sign * d
            yy[4] = yy[3] ** (ctx.mpf(8) / 3)
        elif direction == "phi":
            p += sign * d
        else:
            q += sign * d
        return gen.arrest_taylor(ctx, 8, *yy, p, q)

    plus, minus = shifted(1), shifted(-1)
    for i, x in enumerate(("t", "S", "w")):
        got = tangents[names.index(f"{x}_{direction}")]
        for k in range(9):
            fd = (plus[i][k] - minus[i][k]) / (2 * d)
            assert abs(got[k] - fd) <= ctx.mpf(10) ** -15 * max(1, abs(fd)), (x, k)


def _scaled_state(ctx):
    """The scaled detrainment start of S_f* = 3 (series.model.detrainment.arrest's variables)."""
    k = ctx.mpf("1.10847600827185435688")
    u0 = ctx.mpf("0.152357286623397964498") / k
    w0 = ctx.mpf("1.25743342968293540832") ** (ctx.mpf(3) / 2) / u0
    return ((ctx.mpf(0), ctx.mpf(-1), w0, u0, u0 ** (ctx.mpf(8) / 3)),
            ctx.mpf("1.54891764311030088011"), ctx.mpf("3.58747446569180255445"))


@pytest.mark.parametrize("dps", [40, 90])
def test_ball_newton_series_hold_the_recurrences(dps):
    """series.model.detrainment.arb_newton.expand (Newton's iteration on power series in balls, at
    dps digits and its guard bits) holds the coefficients of the generated recurrences run on
    the same exact
    state at dps + 30 digits (an independent way to them), to their rounding, and its
    radii times 0.2^k (a step of the run) are below 10^-(dps-3): for the series variable
    unscaled, scaled by the radius estimate and by twice it."""
    ctx, fine = _ctx(dps), _ctx(dps + 30)
    y, phi, psi = _scaled_state(ctx)
    order = taylor.order_for(dps)
    want = gen.arrest_taylor(fine, order, *(fine.mpf(x) for x in y), fine.mpf(phi),
                             fine.mpf(psi))
    radius = arb_newton.radius_estimate(fine, want, (1, 2))
    for H in (1, radius, 2 * radius):
        with series_workprec(ctx.prec + arb_newton.GUARD_BITS, order + 2):
            got = arb_newton.expand([to_arb(x) for x in y], order, to_arb(phi), to_arb(psi),
                                    to_arb(fine.mpf(H)))
            for a, b in zip(got, want):
                for k, (p, q) in enumerate(zip(a, b)):
                    slack = arb(10) ** -(dps + 25) * (abs(to_arb(q)) + 1)
                    assert abs(arb(p.mid()) - to_arb(q)) <= arb(p.rad()) + slack, (H, k)
                    assert arb(p.rad()) * arb("0.2") ** k <= arb(10) ** -(dps - 3), (H, k)


@pytest.mark.parametrize("dps", [30, 100])
def test_ball_newton_arrest_agrees_with_the_recurrences(dps, monkeypatch):
    """The detrainment stage from the 40-digit start of S_f* = 3 (inputs exact) with the
    coefficients from Newton's iteration in balls and from the generated recurrences
    (series.model.detrainment.arrest.NEWTON_DPS moved to force each): t_a*, S_a* agree within the
    sum of their estimates, and each estimate is below 10^-dps relative."""
    from slump.eigen.accuracy import Accuracy
    from slump.papers.bench.integrator import start
    from slump.series.model.detrainment import arrest as detrainment

    st, accuracy = start(), Accuracy.of(dps=dps)
    runs = {}
    for name, switch in (("newton", 0), ("recurrences", 10**6)):
        monkeypatch.setattr(detrainment, "NEWTON_DPS", switch)
        runs[name] = detrainment.integrate(st, accuracy, accuracy.context())
        assert runs[name].expansion == name
    for q in ("ta", "Sa"):
        x, y = getattr(runs["newton"], q), getattr(runs["recurrences"], q)
        assert abs(x.value - y.value) <= x.error + y.error, q
        assert max(x.error, y.error) <= mpmath.mpf(10) ** -dps * abs(y.value), q


def test_order_grows_with_digits():
    """Orders per digit: ln(10)/2 by default (Jorba & Zou), so 10^-D needs about 1.15 D."""
    assert taylor.order_for(100) == 117
    assert taylor.order_for(10) == 13
    assert taylor.order_for(100, math.log(10) / 1.3) == 179


def test_step_size_from_the_last_two_terms():
    """On e^{-τ} (a_k = (-1)^k/k!) with order 10 and tolerance 1e-12, the step makes the
    last two terms at most 1e-12 and one of them equal to it (exact arithmetic check)."""
    ctx = _ctx(30)
    c = [ctx.mpf((-1) ** k) / math.factorial(k) for k in range(11)]
    h = taylor.step_size([c], [0], {0: ctx.mpf("1e-12")}, ctx)
    terms = [abs(c[9]) * h**9, abs(c[10]) * h**10]
    assert max(terms) <= ctx.mpf("1e-12") * (1 + ctx.mpf(10) ** -25)
    assert abs(max(terms) - ctx.mpf("1e-12")) <= ctx.mpf(10) ** -35


@pytest.mark.slow
def test_newton_arrest_honest_at_700_digits():
    """The arrest stage from the 40-digit start of S_f* = 3 (inputs exact) at 700 digits
    (order 1250, Newton's iteration in balls) against the same start at 720: t_a*, S_a*
    within their own estimates.  (A fixed-point version of the iteration with 64 guard
    bits once lost 83 bits in S_a* and missed its estimate ninefold; the balls' radii
    now carry that rounding.)  Runtime: about 2 minutes."""
    from slump.eigen.accuracy import Accuracy
    from slump.papers.bench.integrator import start
    from slump.series.model.detrainment import arrest as detrainment

    st = start()
    runs = {}
    for dps in (700, 720):
        accuracy = Accuracy.of(dps=dps)
        runs[dps] = detrainment.integrate(st, accuracy, accuracy.context())
    low, high = runs[700], runs[720]
    assert low.expansion == "newton"
    for name in ("ta", "Sa"):
        got, ref = getattr(low, name), getattr(high, name)
        with mpmath.workdps(760):
            assert abs(got.value - ref.value) <= got.error, name
            assert got.error <= mpmath.mpf(10) ** -700 * abs(ref.value), name
