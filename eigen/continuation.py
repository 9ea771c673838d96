"""Continuation of the roots λ_1 … λ_N of K(λ) (3.25) along S_f*, through critical damping.

Algorithm (:func:`track`), on a grid of S_f* values that the steps land on exactly:

* *Start.*  A cold start (:func:`eigen.roots.find_roots`) at the first grid point
  gives m = max(N, 3) + 1 roots: labels 1…m−1 are tracked, root m is a sentinel
  that keeps the counting circle of the guard away from the next root.
* *Predictor.*  Roots 3…m are real, simple and analytic in S_f*; they are
  extrapolated by the polynomial through the last accepted points (order up to
  :data:`MAX_ORDER`).  The pair λ_1, λ_2 has a square-root branch point at the
  double root (λ_c, S_c) (:mod:`eigen.critical`), but with ε = S_c − S_f* both
  members are values of one function λ_c + μ(τ), μ analytic in τ, at τ = ∓√ε
  (ε > 0) or τ = ±i√(−ε) (ε < 0).  The pair is therefore predicted in τ: the
  Puiseux terms a τ + b τ² + c τ³ plus the polynomial through the remainder of the
  accepted points (both members, and τ = 0) — one smooth rule on both sides of S_c
  and across it.
* *Corrector.*  Newton's method on E (real arithmetic for real roots; above S_c
  only λ_1 is corrected and λ_2 = conj λ_1, E being real on the real axis), stopped
  when the quadratic-convergence bound q·|step|² is below the tolerance, with
  q = Σ_{j≠k} 1/|λ_k − λ_j| (= |E''/2E'| at λ_k by the Hadamard product of E,
  an entire function of order 1/2).  Near S_c the precision is raised by
  log10(1/|ε|)/2 digits (the conditioning of the nearly double root).
* *Guard* (every step, unless ``guard=False``): each corrector converged; each
  root moved from its prediction by less than a quarter of its distance to the
  nearest other prediction; the roots are in label order (real roots cannot pass
  each other without colliding); and the winding number of E on the circle through
  −X/4 and X, X midway between λ_{m−1} and λ_m, equals m − 1 (argument principle,
  cheap version: phases of E only, in float64, bisected until each increment is
  below π/4).  A failed guard halves the step; too small a step raises CheckFailed.
* *Step control.*  The step is scaled by (target/δ)^{1/(p+1)} (between 1/2 and 2),
  δ the observed relative predictor error, p the order of the extrapolation.
* *Checks.*  At each grid point every root gets an error estimate |E/E'| at
  ``dps + 2·GUARD`` digits (a second precision) and must be accurate to 10^{-dps}.
"""

import cmath
import math
from dataclasses import dataclass

import mpmath

from symbolic import generated as gen

from .critical import find_critical
from .errors import CheckFailed, InputError
from .float64 import FLOAT64
from .kfunc import KFunction
from .roots import Root, find_roots
from .validate import check_count, check_dps, check_sf

GUARD = 10
#: highest order of the polynomial predictor.
MAX_ORDER = 5
_MAX_CORRECTOR = 8
#: the step control aims at a relative predictor error 10^{-(dps+GUARD)/TARGET_SHARE}
#: (about three Newton iterations), but not below TARGET_FLOOR.
TARGET_SHARE = 6
TARGET_FLOOR = mpmath.mpf("1e-7")
#: grid points closer than this to S_c are not used for a cold start.
_COLD_MARGIN = mpmath.mpf("0.01")
_MIN_STEP = mpmath.mpf("1e-12")


@dataclass(frozen=True)
class PathPoint:
    """The first N roots at one grid value (duck-compatible with RootSet for
    :func:`series.projection.project`: ``sf``, ``h``, ``dps``, ``roots``)."""

    sf: mpmath.mpf
    h: mpmath.mpf
    dps: int
    roots: tuple

    def values(self):
        return [r.value for r in self.roots]


@dataclass(frozen=True)
class StepRecord:
    """One attempted step: corrector iterations per tracked root, predictor error."""

    sf_from: mpmath.mpf
    sf_to: mpmath.mpf
    accepted: bool
    reason: str
    iterations: tuple
    predictor_error: mpmath.mpf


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
    sf_crit: mpmath.mpf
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
        return mpmath.mpf(sum(its)) / len(its) if its else mpmath.mpf(0)


@dataclass
class _Cost:
    evaluations: int = 0
    derivative_evaluations: int = 0
    float_evaluations: int = 0

    def add(self, kf):
        self.evaluations += kf.evaluations
        self.derivative_evaluations += kf.derivative_evaluations


def _lagrange(nodes, values, x):
    total = 0
    for i, (xi, yi) in enumerate(zip(nodes, values, strict=True)):
        weight = 1
        for j, xj in enumerate(nodes):
            if j != i:
                weight *= (x - xj) / (xi - xj)
        total += weight * yi
    return total


def tau_of(cp, sf):
    """τ of λ_1 at S_f* (see the module docstring); λ_2 sits at −τ."""
    eps = cp.sf_crit - sf
    return -mpmath.sqrt(eps) if eps >= 0 else mpmath.mpc(0, mpmath.sqrt(-eps))


def _puiseux_mu(cp, tau):
    return sum(c * tau ** (k + 1) for k, c in enumerate(cp.puiseux))


def _pair_interpolant(cp, history):
    """τ ↦ λ_c + μ(τ): Puiseux terms plus the polynomial through the remainder at
    the nodes ±τ_i of the recent accepted points and at τ = 0."""
    nodes, rests = [mpmath.mpf(0)], [mpmath.mpf(0)]
    for s_i, lams in history[-(MAX_ORDER + 1):]:
        tau = tau_of(cp, s_i)
        for node, lam in ((tau, lams[0]), (-tau, lams[1])):
            nodes.append(node)
            rests.append(lam - cp.lambda_crit - _puiseux_mu(cp, node))
    return lambda tau: cp.lambda_crit + _puiseux_mu(cp, tau) + _lagrange(nodes, rests, tau)


def _predict(cp, history, sf):
    """Predicted values of all tracked roots at ``sf``, and the predictor order."""
    pair, tau = _pair_interpolant(cp, history), tau_of(cp, sf)
    if cp.sf_crit - sf >= 0:
        lams = [mpmath.re(pair(tau)), mpmath.re(pair(-tau))]
    else:
        lam1 = pair(tau)
        lams = [lam1, mpmath.conj(lam1)]
    recent = history[-(MAX_ORDER + 1):]
    nodes = [s for s, _ in recent]
    lams += [_lagrange(nodes, [values[k] for _, values in recent], sf)
             for k in range(2, len(history[-1][1]))]
    return lams, len(recent) - 1


def _newton_constant(lams, k):
    """q ≈ |E''/(2E')| at λ_k from the Hadamard product over the known roots."""
    return sum(1 / abs(lams[k] - lam) for j, lam in enumerate(lams) if j != k)


def _correct(kf, z, q, tol):
    """Newton on E from ``z``; returns (root, iterations) or (None, iterations)."""
    for it in range(1, _MAX_CORRECTOR + 1):
        step = kf.E(z) / kf.dE(z)
        z -= step
        if q * abs(step) ** 2 <= tol * max(1, abs(z)):
            return z, it
    return None, _MAX_CORRECTOR


def _extra_digits(cp, sf):
    """Digits lost to the nearly double root: log10(1/|ε|)/2."""
    eps = abs(cp.sf_crit - sf)
    return 0 if eps >= 1 else int(-mpmath.log10(eps) / 2) + 2


def _correct_all(cp, sf, predicted, dps, cost):
    """Corrected roots (None where Newton failed) and iterations per root."""
    with mpmath.workdps(dps + GUARD + _extra_digits(cp, sf)):
        kf = KFunction(gen.he(mpmath.mp, sf))
        tol = mpmath.mpf(10) ** (-(dps + GUARD - 3))
        out, its = [], []
        for k, z in enumerate(predicted):
            if k == 1 and isinstance(z, mpmath.mpc):
                out.append(None if out[0] is None else mpmath.conj(out[0]))
                its.append(0)
                continue
            root, it = _correct(kf, z, 2 * _newton_constant(predicted, k), tol)
            out.append(root)
            its.append(it)
        cost.add(kf)
    return out, tuple(its)


def _order_key(z):
    return (mpmath.re(z), -mpmath.im(z))


def _winding_number(h, centre, radius, cost, max_depth=12):
    """Winding number of E around the circle, in float64 (:data:`eigen.float64.FLOAT64`):
    the sum of principal phase increments, each bisected until below π/4 (cheap
    argument principle; |E| on the circle is checked to stay above 10^-8 of its terms)."""
    def value(theta):
        cost.float_evaluations += 1
        lam = complex(centre + radius * cmath.exp(1j * theta))
        e = gen.E(FLOAT64, lam, h)
        scale = abs(gen.E_inertia(FLOAT64, lam, h)) + abs(gen.E_slope(FLOAT64, lam, h))
        if abs(e) < 1e-8 * scale:
            raise _GuardFailure("a root lies close to the guard circle")
        return e

    def phase_sum(t0, e0, t1, e1, depth):
        delta = cmath.phase(e1 / e0)
        if abs(delta) <= math.pi / 4:
            return delta
        if depth == 0:
            raise _GuardFailure("winding number of E did not resolve on the guard circle")
        tm = (t0 + t1) / 2
        em = value(tm)
        return phase_sum(t0, e0, tm, em, depth - 1) + phase_sum(tm, em, t1, e1, depth - 1)

    nodes = 16
    thetas = [2 * math.pi * j / nodes for j in range(nodes + 1)]
    values = [value(t) for t in thetas[:-1]]
    values.append(values[0])
    total = sum(phase_sum(thetas[j], values[j], thetas[j + 1], values[j + 1], max_depth)
                for j in range(nodes))
    return round(total / (2 * math.pi))


class _GuardFailure(Exception):
    """The guard could not decide the count (the step is rejected)."""


def _guard(sf, predicted, corrected, cost):
    """The reason the step must be rejected, or '' when it passes (module docstring)."""
    if any(z is None for z in corrected):
        return "corrector did not converge"
    for k, (p, z) in enumerate(zip(predicted, corrected, strict=True)):
        sep = min(abs(p - q) for j, q in enumerate(predicted) if j != k)
        if abs(z - p) > sep / 4:
            return f"root {k + 1} moved {mpmath.nstr(abs(z - p), 3)} from its prediction"
    if sorted(corrected, key=_order_key) != list(corrected):
        return "roots out of label order"
    m = len(corrected)
    x = (mpmath.re(corrected[m - 2]) + mpmath.re(corrected[m - 1])) / 2
    centre, radius = 3 * x / 8, 5 * x / 8
    if any(abs(z - centre) >= radius * mpmath.mpf("0.98") for z in corrected[:-1]):
        return "a tracked root lies outside the guard circle"
    try:
        count = _winding_number(float(gen.he(mpmath.mp, sf)), float(centre), float(radius), cost)
    except _GuardFailure as exc:
        return str(exc)
    if count != m - 1:
        return f"argument principle counts {count} roots where {m - 1} are tracked"
    return ""


def _checked_root(cp, sf, n, z, dps, its, cost):
    """Root ``n`` with its second-precision error estimate (``dps + 2·GUARD`` digits)."""
    with mpmath.workdps(dps + 2 * GUARD + _extra_digits(cp, sf)):
        kf = KFunction(gen.he(mpmath.mp, sf))
        err = abs(kf.E(z) / kf.dE(z))
        residual = abs(kf.E(z)) / kf.scale(z)
        cost.add(kf)
    if err > mpmath.mpf(10) ** (-dps) * abs(z):
        raise CheckFailed(f"root {n} at S_f* = {mpmath.nstr(sf, 12)} failed its "
                          f"second-precision check (error {mpmath.nstr(err, 3)}); raise dps")
    return Root(n=n, value=z, error=err, residual=residual, newton_steps=its)


def _grid_point(cp, sf, lams, its, n, dps, cost):
    roots = tuple(_checked_root(cp, sf, k + 1, lams[k], dps, its[k], cost) for k in range(n))
    return PathPoint(sf=sf, h=gen.he(mpmath.mp, sf), dps=dps, roots=roots)


def _cold_start(cp, sf, m, dps, cost):
    """History [(s, roots)] from find_roots at ``sf``, or at S_c ∓ 2·margin if ``sf``
    is too close to the double root for a fresh root search."""
    start = sf
    if abs(cp.sf_crit - sf) < _COLD_MARGIN:
        start = cp.sf_crit + (2 if sf > cp.sf_crit else -2) * _COLD_MARGIN
    rs = find_roots(start, m, dps)
    cost.evaluations += rs.evaluations
    cost.derivative_evaluations += rs.derivative_evaluations
    cost.float_evaluations += rs.float_evaluations
    return start, [(rs.sf, rs.values())], rs.evaluations


class _Stepper:
    """Accepted history, step size and step log of one continuation run."""

    def __init__(self, cp, history, dps, step, guard, cost):
        self.cp, self.history, self.dps, self.step = cp, history, dps, step
        self.guard, self.cost, self.log = guard, cost, []

    @property
    def sf(self):
        return self.history[-1][0]

    def attempt(self, target):
        """One step towards ``target`` (not beyond); returns iterations or None."""
        sign = 1 if target > self.sf else -1
        new = target if abs(target - self.sf) <= self.step else self.sf + sign * self.step
        predicted, order = _predict(self.cp, self.history, new)
        corrected, its = _correct_all(self.cp, new, predicted, self.dps, self.cost)
        reason = _guard(new, predicted, corrected, self.cost) if self.guard else ""
        error = (max(abs(z - p) / max(1, abs(z)) for z, p in zip(corrected, predicted, strict=True))
                 if all(z is not None for z in corrected) else mpmath.inf)
        self.log.append(StepRecord(self.sf, new, not reason, reason, its, error))
        if reason:
            self.step /= 2
            if self.step < _MIN_STEP:
                raise CheckFailed(f"continuation step fell below {_MIN_STEP} at S_f* = "
                                  f"{mpmath.nstr(self.sf, 12)}: {reason}")
            return None
        if not self.guard and any(z is None for z in corrected):
            corrected = [p if z is None else z for z, p in zip(corrected, predicted, strict=True)]
        self.history = (self.history + [(new, corrected)])[-(MAX_ORDER + 2):]
        target = max(TARGET_FLOOR, mpmath.mpf(10) ** (-mpmath.mpf(self.dps + GUARD) / TARGET_SHARE))
        factor = (target / max(error, mpmath.mpf(10) ** (-self.dps))) ** (
            mpmath.mpf(1) / (order + 1))
        self.step *= min(2, max(mpmath.mpf("0.5"), factor))
        return its

    def advance(self, target):
        """Steps until ``target`` is reached; the iterations of the last step."""
        its = (0,) * len(self.history[-1][1])
        while self.sf != target:
            its = self.attempt(target) or its
        return its


def _parse_grid(sf_values, dps):
    grid = [check_sf(s, dps) for s in sf_values]
    if not grid:
        raise InputError("the S_f* grid is empty")
    if any(s <= 1 for s in grid):
        raise InputError("every S_f* of the grid must exceed 1 (no bypass stage otherwise)")
    diffs = [b - a for a, b in zip(grid, grid[1:], strict=False)]
    if not (all(d > 0 for d in diffs) or all(d < 0 for d in diffs)):
        raise InputError("the S_f* grid must be strictly monotone")
    return grid


def track(sf_values, n, dps=30, *, first_step=None, guard=True):
    """λ_1 … λ_n at every S_f* of the monotone grid ``sf_values``, by continuation.

    ``first_step`` is the initial step in S_f* (default: the first grid spacing, or
    1/20); ``guard=False`` disables the guard (for demonstrations only).
    Labels follow :mod:`eigen.roots` at every point, continued through S_c.
    """
    dps, n = check_dps(dps), check_count(n)
    with mpmath.workdps(dps + GUARD):
        grid = _parse_grid(sf_values, dps)
        cp = find_critical(dps)
        cost = _Cost(evaluations=cp.evaluations)
        m = max(n, 3) + 1
        start, history, cold = _cold_start(cp, grid[0], m, dps, cost)
        spacing = abs(grid[1] - grid[0]) if len(grid) > 1 else mpmath.mpf(1) / 20
        step = mpmath.mpf(first_step) if first_step is not None else spacing
        if step <= 0:
            raise InputError(f"first_step must be positive, got {first_step}")
        stepper = _Stepper(cp, history, dps, step, guard, cost)
        points = []
        for sf in grid:
            its = stepper.advance(sf) if sf != start else (0,) * m
            points.append(_grid_point(cp, sf, stepper.history[-1][1], its, n, dps, cost))
        return Path(dps=dps, n=n, points=tuple(points), steps=tuple(stepper.log),
                    evaluations=cost.evaluations,
                    derivative_evaluations=cost.derivative_evaluations,
                    cold_start_evaluations=cold, sf_crit=cp.sf_crit,
                    float_evaluations=cost.float_evaluations)
