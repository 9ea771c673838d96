"""Continuation of the roots λ_1 … λ_N of K(λ) (3.25) along S_f*, through critical damping.

Algorithm (:func:`track`), on a grid of S_f* values that the steps land on exactly:

* *Start.*  A cold start (:func:`eigen.roots.find_roots`) at the first grid point
  gives m = max(N, 3) + 1 roots: labels 1…m−1 are tracked, root m is a sentinel
  that keeps the counting circle of the guard away from the next root.  The double
  root (λ_c, S_c) comes from :func:`eigen.critical.find_critical` at
  :data:`CRITICAL_DPS` digits (it only enters the predictor), at ``dps`` when a
  grid point lies within 10^{20−CRITICAL_DPS} of S_c.
* *Predictor.*  The extrapolated quantity is ℓ = λ·h^{3/2} (h = h_e*(S_f*)), which
  solves an equation in ℓ and h^4 ∝ (S_f* − 1)² only and is therefore analytic at
  S_f* = 1, where λ blows up (:func:`_weight`).  Roots 3…m are real, simple and
  analytic in S_f*; ℓ is extrapolated by the polynomial through the last accepted
  points (order up to :data:`MAX_ORDER`).  The pair λ_1, λ_2 has a square-root
  branch point at the double root (λ_c, S_c) (:mod:`eigen.critical`), but with
  ε = S_c − S_f* both members are values of one function λ_c + μ(τ), μ analytic in
  τ, at τ = ∓√ε (ε > 0) or τ = ±i√(−ε) (ε < 0).  The pair is therefore predicted
  in τ: the Puiseux terms a τ + b τ² + c τ³ plus the polynomial through the
  (scaled) remainder at the accepted points (both members, and τ = 0) — one
  smooth rule on both sides of S_c and across it.  Predictor arithmetic runs at
  :data:`PREDICT_DPS` digits at most.
* *Corrector* (:func:`_correct`).  Taylor–Newton of order K + 1, K =
  :data:`TAYLOR_DEGREE`: E is expanded to degree K + 1 at the current point from
  two 0F1 values and the contiguous relation (:func:`taylor_coefficients`, about
  the cost of one E), and the point moves to the zero of the degree-K polynomial
  nearest to it.  Real arithmetic for real roots; above S_c only λ_1 is corrected
  and λ_2 = conj λ_1 (E is real on the real axis).  The remaining error after a
  step s is estimated by the first neglected term, |c_{K+1}/c_1|·|s|^{K+1} (for
  K = 1 the familiar q·|s|², q = |E''/2E'|); each iteration runs at (K + 1) times
  the digits already correct (precision doubling generalised), capped at
  ``dps + GUARD`` + log10(1/|ε|)/2 near S_c (the conditioning of the nearly double
  root), and only an iteration at that full precision whose bound is below
  10^{3−digits}·|λ| ends it (relative, however small λ_1 ∝ (S_f* − 1)^{5/4} gets).  The
  digits of the prediction are estimated from the predictor error of the previous step;
  they only choose the first precision, never the stopping rule.  Labels above
  max(N, 2), which only place the guard circle, are corrected by Newton in float64
  (:func:`_correct_float`).
* *Guard* (every step, unless ``guard=False``): each corrector converged; each
  root moved from its prediction by less than a quarter of its distance to the
  nearest other prediction; the roots are in label order (real roots cannot pass
  each other without colliding; a conjugate pair must keep Im λ_1 > 0); and the
  winding number of E on the circle through −X/4 and X, X midway between λ_{m−1}
  and λ_m, equals m − 1 (argument principle in float64, from max(16, 8m) nodes,
  each arc bisected until its phase increment is below π/4 and agrees with the
  trapezoidal estimate of Im ∫E'/E, so a full turn between two nodes cannot hide).
  A failed guard halves the step; too small a step raises CheckFailed.
* *Step control.*  The step is scaled by (target/δ)^{1/(p+1)} (between 1/2 and 2),
  δ the observed relative predictor error, p the order of the extrapolation,
  target :data:`PREDICTOR_TARGET` at every dps (the corrector turns 4 correct
  digits into 40, 400, 4000 in three iterations); a grid point within
  :data:`STRETCH` steps is reached in one step.
* *Checks.*  At each grid point every root 1…N gets an error estimate |E/E'| at
  ``dps + 2·GUARD`` digits with the generated E and dE/dλ (a second precision and
  a second evaluation path, independent of the Taylor recurrence), at least the
  corrector's own bound, and must be accurate to 10^{-dps}.

Cost accounting (:class:`Path`): ``evaluations`` counts E evaluations at working
precision — calls of E, Taylor expansions of E (two 0F1 values each, counted as one
E and one derivative evaluation) and the E_sf_ij calls of the critical point;
float64 samples of the guard and of the float64 corrector are counted apart.
"""

import math
from dataclasses import dataclass

import numpy as np
from slump.symbolic import generated as gen

from . import newton
from .accuracy import GUARD, check_dps, in_context
from .critical import find_critical
from .errors import CheckFailed, InputError
from .float64 import FLOAT64
from .inputs import is_complex
from .kfunc import KFunction, thickness
from .roots import Root, find_roots
from .validate import check_count, check_sf

#: highest order of the polynomial predictor.
MAX_ORDER = 5
_MAX_CORRECTOR = 8
#: relative predictor error aimed at by the step control, at every dps (the corrector
#: of order TAYLOR_DEGREE + 1 turns 10 digits into 50, 250, 1250 in three iterations).
PREDICTOR_TARGET = 1e-4
#: a grid point within STRETCH steps is reached in one step.
STRETCH = 1.5
#: digits of the double root used for the predictor (more only next to S_c).
CRITICAL_DPS = 40
#: digits of the predictor arithmetic.
PREDICT_DPS = 40
#: grid points closer than this to S_c are not used for a cold start.
_COLD_MARGIN = 0.01
#: smallest step, relative to min(1, S_f* − 1) (steps near S_f* = 1 are that small).
_MIN_STEP = 1e-12


@dataclass(frozen=True)
class PathPoint:
    """The first N roots at one grid value (duck-compatible with RootSet for
    :func:`eigen.projection.project`: ``sf``, ``h``, ``dps``, ``roots``, ``ctx``, the
    private context of the numbers; ``check_h``, h_e* from the exact S_f* read again at
    the checks' precision)."""

    sf: object
    h: object
    dps: int
    roots: tuple
    ctx: object = None
    check_h: object = None

    def values(self):
        return [r.value for r in self.roots]


@dataclass(frozen=True)
class StepRecord:
    """One attempted step: corrector iterations per tracked root, predictor error."""

    sf_from: object
    sf_to: object
    accepted: bool
    reason: str
    iterations: tuple
    predictor_error: object


@dataclass(frozen=True)
class Path:
    """Roots along a grid of S_f*, with the step history and the cost in E evaluations."""

    dps: int
    n: int
    points: tuple
    steps: tuple
    evaluations: int
    derivative_evaluations: int
    cold_start_evaluations: int
    sf_crit: object
    float_evaluations: int = 0

    @property
    def accepted(self):
        return sum(s.accepted for s in self.steps)

    @property
    def rejected(self):
        return sum(not s.accepted for s in self.steps)

    def mean_iterations(self):
        """Corrector iterations per tracked root per accepted step."""
        its = [i for s in self.steps if s.accepted for i in s.iterations]
        return sum(its) / len(its) if its else 0.0


@dataclass
class _Cost:
    evaluations: int = 0
    derivative_evaluations: int = 0
    float_evaluations: int = 0

    def add(self, kf):
        self.evaluations += kf.evaluations
        self.derivative_evaluations += kf.derivative_evaluations


def _basis(nodes, x):
    """The Lagrange basis polynomials of ``nodes`` at ``x``."""
    out = []
    for i, xi in enumerate(nodes):
        weight = 1
        for j, xj in enumerate(nodes):
            if j != i:
                weight *= (x - xj) / (xi - xj)
        out.append(weight)
    return out


def _lagrange(nodes, values, x):
    return sum(w * y for w, y in zip(_basis(nodes, x), values, strict=True))


def tau_of(cp, sf):
    """τ of λ_1 at S_f* (see the module docstring; in the context of ``cp``); λ_2 sits
    at −τ."""
    ctx, eps = cp.ctx, cp.sf_crit - sf
    return -ctx.sqrt(eps) if eps >= 0 else ctx.mpc(0, ctx.sqrt(-eps))


def _puiseux_mu(cp, tau):
    return sum(c * tau ** (k + 1) for k, c in enumerate(cp.puiseux))


def _weight(ctx, sf):
    """w = h_e*(S_f*)^{3/2}: ℓ = λ·w solves ℓ F_{2/3}(−4ℓ/9) = (16/5) h^4 F_{8/3}(−4ℓ/9)
    with h^4 = (5/8)(S_f* − 1)², so ℓ is analytic at S_f* = 1 where λ itself blows
    up like (S_f* − 1)^{-3/4}; the predictor extrapolates ℓ."""
    return gen.he(ctx, sf) ** (ctx.mpf(3) / 2)


def _pair_interpolant(cp, history):
    """τ ↦ λ_c + μ(τ): Puiseux terms plus, divided by w, the polynomial through the
    scaled remainder w·(λ − λ_c − μ_3(τ)) at the nodes ±τ_i of the recent accepted
    points and at τ = 0 (w(S_c − τ²)·(λ_c + μ(τ)) is analytic in τ as well)."""
    nodes, rests = [cp.ctx.mpf(0)], [cp.ctx.mpf(0)]
    for s_i, lams in history[-(MAX_ORDER + 1):]:
        tau, w = tau_of(cp, s_i), _weight(cp.ctx, s_i)
        for node, lam in ((tau, lams[0]), (-tau, lams[1])):
            nodes.append(node)
            rests.append(w * (lam - cp.lambda_crit - _puiseux_mu(cp, node)))
    return lambda tau, w: (cp.lambda_crit + _puiseux_mu(cp, tau)
                           + _lagrange(nodes, rests, tau) / w)


def _predict(cp, history, sf):
    """Predicted values of all tracked roots at ``sf``, and the predictor order.

    Evaluated at :data:`PREDICT_DPS` digits at most: the prediction is only the
    starting point of the corrector, accurate to ~10^-10.  Near S_f* = 1, where λ_1
    (∝ (S_f* − 1)^{5/4}) is below 10^{-PREDICT_DPS/2} λ_c, the pair's rule in τ would
    cancel λ_c + μ(τ) ≈ λ_c down to λ_1, more than half its digits: there λ_1 and λ_2,
    real and simple, are extrapolated in ℓ like the other roots."""
    ctx = cp.ctx
    with ctx.workdps(min(ctx.dps, PREDICT_DPS)):
        recent = history[-(MAX_ORDER + 1):]
        nodes = [s for s, _ in recent]
        weights = [_weight(ctx, s) for s in nodes]
        w = _weight(ctx, sf)
        weak = abs(history[-1][1][0]) < ctx.mpf(10) ** (-PREDICT_DPS // 2) * abs(cp.lambda_crit)
        lams = []
        if not weak:
            pair, tau = _pair_interpolant(cp, history), tau_of(cp, sf)
            if cp.sf_crit - sf >= 0:
                lams = [ctx.re(pair(tau, w)), ctx.re(pair(-tau, w))]
            else:
                lam1 = pair(tau, w)
                lams = [lam1, ctx.conj(lam1)]
        basis = _basis(nodes, sf)
        lams += [sum(b * wi * values[k] for b, wi, (_, values) in
                     zip(basis, weights, recent, strict=True)) / w
                 for k in range(len(lams), len(history[-1][1]))]
    return lams, len(recent) - 1


#: degree K of the local Taylor polynomial solved by the corrector (order K + 1).
TAYLOR_DEGREE = 8
_POLY_NEWTON = 60


def taylor_coefficients(z, h, degree, *, ctx=None):
    """E^{(k)}(z)/k!, k = 0 … ``degree``, at the current precision of ``ctx`` (default:
    the context of ``h``), from two 0F1 values.

    With F_j = 0F1(; 2/3 + j; −a z), a = 4h^{3/2}/9, E = z F_0 − (16/5)h^{5/2} F_2
    (:mod:`eigen.kfunc`) and d/dλ F(b; −aλ) = −a F(b + 1)/b, so that
    E^{(k)}/k! = z g_k + g_{k−1} − (16/5)h^{5/2} γ_k with g_k = (−a)^k F_k/((2/3)_k k!),
    γ_k = (−a)^k F_{k+2}/((8/3)_k k!).  Only F_{J−1}, F_J (J = degree + 2) come from
    ctx.hyp0f1; the rest follow from the contiguous relation
    F_j = F_{j+1} + x F_{j+2}/(b_j b_{j+1}), x = −a z, run downwards (the direction
    in which 0F1(; b; x) ∝ J_{b−1} is the minimal solution, hence stable).
    """
    ctx = h.context if ctx is None else ctx
    a = 4 * h ** (ctx.mpf(3) / 2) / 9
    x, c = -a * z, 16 * h ** (ctx.mpf(5) / 2) / 5
    top = degree + 2
    b = [ctx.mpf(2) / 3 + j for j in range(top + 1)]
    F = [None] * (top + 1)
    F[top], F[top - 1] = ctx.hyp0f1(b[top], x), ctx.hyp0f1(b[top - 1], x)
    for j in range(top - 2, -1, -1):
        F[j] = F[j + 1] + x * F[j + 2] / (b[j] * b[j + 1])
    g, gamma, f, phi = [F[0]], [F[2]], ctx.mpf(1), ctx.mpf(1)
    for k in range(1, degree + 1):
        f, phi = f * (-a) / (b[k - 1] * k), phi * (-a) / (b[k + 1] * k)
        g.append(f * F[k])
        gamma.append(phi * F[k + 2])
    return [z * g[k] + (g[k - 1] if k else 0) - c * gamma[k] for k in range(degree + 1)]


def _poly_root(coeffs, tol):
    """The zero of Σ c_k s^k nearest s = 0, by Newton on the polynomial from 0."""
    s = coeffs[0] * 0
    for _ in range(_POLY_NEWTON):
        p, dp = coeffs[-1], 0
        for ck in reversed(coeffs[:-1]):
            dp = dp * s + p
            p = p * s + ck
        if dp == 0:
            return None
        ds = p / dp
        s -= ds
        if abs(ds) <= tol * max(1, abs(s)):
            return s
    return None


def _taylor_step(ctx, h, cost):
    """The Taylor–Newton step for :func:`eigen.newton.solve`: E expanded to degree K + 1
    at z (two 0F1 values, :func:`taylor_coefficients`, at 5 extra digits), z moved to the
    zero of the degree-K polynomial nearest it; its error bound is the first neglected
    term over the slope, |c_{K+1}/c_1|·|s|^{K+1}."""
    def step(z, digits):
        with ctx.extradps(5):
            coeffs = taylor_coefficients(z, h, TAYLOR_DEGREE + 1, ctx=ctx)
            cost.evaluations += 1
            cost.derivative_evaluations += 1
            s = _poly_root(coeffs[:-1], ctx.mpf(10) ** (-digits - 2))
            if s is None or coeffs[1] == 0:
                return None
            bound = abs(coeffs[-1] / coeffs[1]) * abs(s) ** (TAYLOR_DEGREE + 1)
        return z + s, abs(s), bound
    return step


def _correct(ctx, h, z, digits, accuracy, cost):
    """Taylor–Newton corrector on E from ``z``, precision raised along the way.

    :func:`eigen.newton.solve` with the step :func:`_taylor_step`, of order K + 1
    (K = :data:`TAYLOR_DEGREE`): each iteration runs at (K + 1) times the digits
    already correct (estimated from the last bound), capped at ``digits``; only an
    iteration carried out at ``digits`` may end it, when its bound is below
    10^{3−digits}·|z|.  ``accuracy`` is the estimated number of correct digits
    of ``z``.  Works in ``ctx``.  Returns (root, iterations, bound) or
    (None, iterations, inf).
    """
    try:
        s = newton.solve(_taylor_step(ctx, h, cost), z, ctx, ctx.mpf(10) ** (3 - digits),
                         order=TAYLOR_DEGREE + 1, target=digits, good=max(1, accuracy),
                         max_steps=_MAX_CORRECTOR, relative=True,
                         what="the Taylor–Newton corrector")
    except newton.NotConverged as exc:
        return None, exc.steps, ctx.inf
    return +s.z, s.steps, s.error  # at the caller's precision, like λ_2 = conj λ_1


def _correct_float(ctx, h, z, cost, steps=_MAX_CORRECTOR):
    """Newton on E in float64 for a root that only places the guard circle (real
    roots stay real); returns (root, iterations, bound) like :func:`_correct`, the
    root and bound as numbers of ``ctx``."""
    def E(x):
        cost.float_evaluations += 2
        return gen.E(FLOAT64, x, h)

    def dE(x):
        return gen.dE(FLOAT64, x, h)

    x = complex(z) if is_complex(z) else float(z)
    try:
        s = newton.solve(newton.plain(E, dE), x, FLOAT64, 1e-13, order=1, max_steps=steps,
                         what="float64 Newton for a guard root")
    except newton.NotConverged:
        return None, steps, ctx.inf
    value = ctx.mpc(s.z) if isinstance(s.z, complex) else ctx.mpf(s.z)
    return value, s.steps, ctx.mpf(1e-13) * max(1, abs(value))


def _extra_digits(cp, sf):
    """Digits lost to the nearly double root: log10(1/|ε|)/2."""
    eps = abs(cp.sf_crit - sf)
    return 0 if eps >= 1 else int(-cp.ctx.log10(eps) / 2) + 2


def _correct_all(cp, sf, predicted, dps, n, accuracy, cost):
    """Corrected roots (None where the corrector failed), iterations and error bounds.

    Labels 1 … max(n, 2) are corrected to ``dps + GUARD`` (+ the near-S_c digits);
    labels beyond, which only place the guard circle, in float64
    (:func:`_correct_float`).
    """
    ctx = cp.ctx
    full = dps + GUARD + _extra_digits(cp, sf)
    with ctx.workdps(full):
        h = gen.he(ctx, sf)
    out, its, bounds = [], [], []
    for k, z in enumerate(predicted):
        if k == 1 and is_complex(z):
            out.append(None if out[0] is None else ctx.conj(out[0]))
            its.append(its[0])
            bounds.append(bounds[0])
            continue
        if k >= max(n, 2):
            root, it, bound = _correct_float(ctx, float(h), z, cost)
        else:
            root, it, bound = _correct(ctx, h, z, full, accuracy[k], cost)
        out.append(root)
        its.append(it)
        bounds.append(bound)
    return out, tuple(its), bounds


def _order_key(z):
    return (z.real, -z.imag)


def _winding_number(h, centre, radius, nodes, cost, max_nodes=1 << 14):
    """Winding number of E around the circle, in float64 (:data:`eigen.float64.FLOAT64`).

    The sum of the principal phase increments of E between consecutive nodes; an
    arc is bisected until its increment is below π/4 *and* agrees to π/4 with the
    trapezoidal estimate Im ∫ E'/E dλ from the end points (so that a whole turn of
    the phase between two nodes, invisible to the principal value, is caught).
    Starts from max(16, 8·count) nodes; |E| on the circle is checked to stay above
    10^-8 of its terms.  Vectorised: one NumPy call per refinement sweep.
    """
    def values(theta):
        lam = centre + radius * np.exp(1j * theta)
        cost.float_evaluations += lam.size
        e, de = gen.E(FLOAT64, lam, h), gen.dE(FLOAT64, lam, h)
        scale = np.abs(gen.E_inertia(FLOAT64, lam, h)) + np.abs(gen.E_slope(FLOAT64, lam, h))
        if not np.all(np.isfinite(e)) or np.any(np.abs(e) < 1e-8 * scale):
            raise _GuardFailure("a root lies close to the guard circle")
        return e, de * 1j * (lam - centre) / e  # d(log E)/dθ

    theta = np.linspace(0, 2 * np.pi, nodes + 1)[:-1]
    e, g = values(theta)
    while True:
        e1, g1 = np.roll(e, -1), np.roll(g, -1)
        dtheta = np.diff(np.append(theta, 2 * np.pi))
        delta = np.angle(e1 / e)
        estimate = 0.5 * (g + g1).imag * dtheta
        bad = (np.abs(delta) > math.pi / 4) | (np.abs(delta - estimate) > math.pi / 4)
        if not bad.any():
            break
        if theta.size + bad.sum() > max_nodes:
            raise _GuardFailure("winding number of E did not resolve on the guard circle")
        mid = theta[bad] + dtheta[bad] / 2
        em, gm = values(mid)
        order = np.argsort(np.concatenate([theta, mid]))
        theta = np.concatenate([theta, mid])[order]
        e, g = np.concatenate([e, em])[order], np.concatenate([g, gm])[order]
    return round(float(np.sum(delta)) / (2 * math.pi))


class _GuardFailure(Exception):
    """The guard could not decide the count (the step is rejected)."""


def _guard(ctx, sf, predicted, corrected, cost):
    """The reason the step must be rejected, or '' when it passes (module docstring)."""
    if any(z is None for z in corrected):
        return "corrector did not converge"
    for k, (p, z) in enumerate(zip(predicted, corrected, strict=True)):
        sep = min(abs(p - q) for j, q in enumerate(predicted) if j != k)
        if abs(z - p) > sep / 4:
            return f"root {k + 1} moved {ctx.nstr(abs(z - p), 3)} from its prediction"
    if sorted(corrected, key=_order_key) != list(corrected):
        return "roots out of label order"
    m = len(corrected)
    x = (corrected[m - 2].real + corrected[m - 1].real) / 2
    centre, radius = 3 * x / 8, 5 * x / 8
    if any(abs(z - centre) >= radius * ctx.mpf("0.98") for z in corrected[:-1]):
        return "a tracked root lies outside the guard circle"
    try:
        count = _winding_number(float(gen.he(ctx, sf)), float(centre), float(radius),
                                max(16, 8 * m), cost)
    except _GuardFailure as exc:
        return str(exc)
    if count != m - 1:
        return f"argument principle counts {count} roots where {m - 1} are tracked"
    return ""


def _checked_root(cp, sf, check_h, n, z, dps, its, bound, cost):
    """Root ``n`` with its second-precision error estimate: |E/E'| with the generated
    E and dE/dλ (not the corrector's Taylor recurrence) at ``dps + 2·GUARD`` digits,
    with h_e* ``check_h`` read again from the exact S_f* at that precision, and at least
    the corrector's own bound."""
    ctx = cp.ctx
    with ctx.workdps(dps + 2 * GUARD + _extra_digits(cp, sf)):
        kf = KFunction(check_h, ctx)
        e, slope, scale = kf.checked(z)
        err = max(abs(e / slope), bound)
        residual = abs(e) / scale
        cost.add(kf)
    if err > ctx.mpf(10) ** (-dps) * abs(z):
        raise CheckFailed(f"root {n} at S_f* = {ctx.nstr(sf, 12)} failed its "
                          f"second-precision check (error {ctx.nstr(err, 3)}); raise dps")
    return Root(n=n, value=z, error=err, residual=residual, newton_steps=its)


def _grid_point(cp, exact, sf, lams, its, bounds, n, dps, cost):
    """The checked roots at the grid value ``sf`` (the exact value ``exact``)."""
    check_h = thickness(exact, dps + 3 * GUARD + _extra_digits(cp, sf), cp.ctx)
    roots = tuple(_checked_root(cp, sf, check_h, k + 1, lams[k], dps, its[k], bounds[k], cost)
                  for k in range(n))
    return PathPoint(sf=sf, h=thickness(exact, dps + 2 * GUARD, cp.ctx), dps=dps,
                     roots=roots, ctx=cp.ctx, check_h=check_h)


def _cold_start(cp, sf, exact, m, dps, cost):
    """History [(s, roots)] from find_roots at ``sf`` (the exact value ``exact``), or at
    S_c ∓ 2·margin if ``sf`` is too close to the double root for a fresh root search."""
    start, given = sf, exact
    if abs(cp.sf_crit - sf) < _COLD_MARGIN:
        start = given = cp.sf_crit + (2 if sf > cp.sf_crit else -2) * _COLD_MARGIN
    rs = find_roots(given, m, dps, ctx=cp.ctx)
    cost.evaluations += rs.evaluations
    cost.derivative_evaluations += rs.derivative_evaluations
    cost.float_evaluations += rs.float_evaluations
    return start, [(rs.sf, rs.values())], rs.evaluations


def _accuracy(ctx, errors, ratio, order):
    """Estimated correct digits of each prediction: the relative predictor errors
    observed on the last accepted step, scaled by (step ratio)^{order+1}.  Only the
    first corrector precision depends on it (the stopping rule does not)."""
    out = []
    for d in errors:
        d = d * ratio ** (order + 1)
        out.append(1 if d == 0 or d >= ctx.mpf("0.1") else int(-ctx.log10(d)))
    return out


class _Stepper:
    """Accepted history, step size and step log of one continuation run."""

    def __init__(self, cp, history, dps, n, step, guard, cost):
        self.cp, self.history, self.dps, self.n, self.step = cp, history, dps, n, step
        self.guard, self.cost, self.log, self.ctx = guard, cost, [], cp.ctx
        self.bounds = [self.ctx.mpf(0)] * len(history[-1][1])
        self.errors, self.last_step = [self.ctx.mpf(1)] * len(history[-1][1]), None

    @property
    def sf(self):
        return self.history[-1][0]

    def attempt(self, target):
        """One step towards ``target`` (not beyond); returns iterations or None."""
        sign = 1 if target > self.sf else -1
        rest = abs(target - self.sf)
        # land on the grid point rather than leave a sliver before it
        size = rest if rest <= STRETCH * self.step else min(self.step, rest / 2)
        new = target if size == rest else self.sf + sign * size
        predicted, order = _predict(self.cp, self.history, new)
        ratio = abs(new - self.sf) / self.last_step if self.last_step else 1
        ctx = self.ctx
        accuracy = _accuracy(ctx, self.errors, ratio, order)
        corrected, its, bounds = _correct_all(self.cp, new, predicted, self.dps, self.n,
                                              accuracy, self.cost)
        reason = _guard(ctx, new, predicted, corrected, self.cost) if self.guard else ""
        errors = ([abs(z - p) / max(1, abs(z)) for z, p in zip(corrected, predicted, strict=True)]
                  if all(z is not None for z in corrected) else None)
        error = max(errors) if errors else ctx.inf
        self.log.append(StepRecord(self.sf, new, not reason, reason, its, error))
        if reason:
            self.step /= 2
            if self.step < _MIN_STEP * min(1, self.sf - 1):
                raise CheckFailed(f"continuation step fell below {_MIN_STEP}·min(1, S_f* − 1) "
                                  f"at S_f* = {ctx.nstr(self.sf, 12)}: {reason}")
            return None
        if not self.guard and any(z is None for z in corrected):
            corrected = [p if z is None else z for z, p in zip(corrected, predicted, strict=True)]
        self.last_step = abs(new - self.sf)
        self.history = (self.history + [(new, corrected)])[-(MAX_ORDER + 2):]
        self.bounds, self.errors = bounds, errors or self.errors
        floor = ctx.mpf(10) ** -self.dps
        factor = (ctx.mpf(PREDICTOR_TARGET) / max(error, floor)) ** (ctx.mpf(1) / (order + 1))
        self.step *= min(2, max(ctx.mpf("0.5"), factor))
        return its

    def advance(self, target):
        """Steps until ``target`` is reached; the iterations of the last step."""
        its = (0,) * len(self.history[-1][1])
        while self.sf != target:
            its = self.attempt(target) or its
        return its


def _parse_grid(sf_values):
    """The grid as exact values (:func:`eigen.validate.check_sf`), each above 1 and
    strictly monotone (compared exactly)."""
    grid = [check_sf(s, "every S_f* of the grid") for s in sf_values]
    if not grid:
        raise InputError("the S_f* grid is empty")
    diffs = [b.fraction - a.fraction for a, b in zip(grid, grid[1:], strict=False)]
    if not (all(d > 0 for d in diffs) or all(d < 0 for d in diffs)):
        raise InputError("the S_f* grid must be strictly monotone")
    return grid


def _critical(ctx, grid, dps):
    """The double root, to :data:`CRITICAL_DPS` digits unless a grid point is so close
    to S_c that more are needed (S_c only enters τ, the predictor and the labels); its
    numbers taken into ``ctx``."""
    cp = find_critical(min(dps, CRITICAL_DPS), ctx=ctx)
    with ctx.workdps(dps + GUARD):
        if dps > CRITICAL_DPS and any(abs(s - cp.sf_crit) < ctx.mpf(10) ** (20 - CRITICAL_DPS)
                                      for s in grid):
            cp = find_critical(dps, ctx=ctx)
    return cp


def track(sf_values, n, dps=30, *, first_step=None, guard=True, ctx=None):
    """λ_1 … λ_n at every S_f* of the monotone grid ``sf_values``, by continuation.

    The grid values are read exactly (every digit given, :func:`eigen.validate.check_sf`);
    the steps in S_f* are taken with the digits that S_f* − 1 cancels on top of the
    working precision, so a grid at S_f* = 1 + 1e-40 keeps all of them.

    ``first_step`` is the initial step in S_f* (default: the first grid spacing, or
    1/20); ``guard=False`` disables the guard (for demonstrations only).
    Labels follow :mod:`eigen.roots` at every point, continued through S_c.
    ``ctx`` is the private ``mpmath.MPContext`` to compute in (precision raised for the
    work and restored) and the context of the numbers; with ``None`` the work runs in a
    new private context and the numbers are handed over in the global one
    (:func:`eigen.accuracy.hand_over`).  The global precision is neither read nor changed.
    """
    dps, n = check_dps(dps), check_count(n)
    return in_context(lambda c: _track(sf_values, n, dps, first_step, guard, c), ctx, dps)


def _track(sf_values, n, dps, first_step, guard, ctx):
    exact = _parse_grid(sf_values)
    # S_f* arithmetic (the steps) keeps dps + GUARD digits of S_f* − 1 however close to 1
    with ctx.workdps(dps + GUARD + max(e.cancelled_digits() for e in exact)):
        grid = [ctx.convert(e.at(dps + 2 * GUARD)) for e in exact]
        cp = _critical(ctx, grid, dps)
        cost = _Cost(evaluations=cp.evaluations)
        m = max(n, 3) + 1
        start, history, cold = _cold_start(cp, grid[0], exact[0], m, dps, cost)
        spacing = abs(grid[1] - grid[0]) if len(grid) > 1 else ctx.mpf(1) / 20
        step = ctx.mpf(first_step) if first_step is not None else spacing
        if step <= 0:
            raise InputError(f"first_step must be positive, got {first_step}")
        stepper = _Stepper(cp, history, dps, n, step, guard, cost)
        points = []
        for e, sf in zip(exact, grid, strict=True):
            its = stepper.advance(sf) if sf != start else (0,) * m
            points.append(_grid_point(cp, e, sf, stepper.history[-1][1], its, stepper.bounds,
                                      n, dps, cost))
        return Path(dps=dps, n=n, points=tuple(points), steps=tuple(stepper.log),
                    evaluations=cost.evaluations,
                    derivative_evaluations=cost.derivative_evaluations,
                    cold_start_evaluations=cold, sf_crit=cp.sf_crit,
                    float_evaluations=cost.float_evaluations)
