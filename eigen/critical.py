"""Critical damping: the double root of the bypass root condition (paper §3.2).

For ``1 < S_f* < S_f,crit*`` the first two roots of K(λ) (3.25) are real,
``0 < λ_1 < λ_2``; above S_f,crit* they are a complex-conjugate pair.  They meet
at a double root, i.e. a solution (λ_c, S_c) of

    E(λ; S_f*) = 0,    ∂E/∂λ(λ; S_f*) = 0,

with E the entire form of K (``λ^{1/6}K = c(h)·λ·E``, :mod:`symbolic.bypass`) and
``h = h_e*(S_f*)`` (3.7).  The Jacobian ``[[E_λ, E_S], [E_λλ, E_λS]]`` is
``[[0, E_S], [E_λλ, E_λS]]`` at the solution, non-singular for a simple fold,
so Newton's method on the 2×2 system converges quadratically.

Algorithm (:func:`find_critical`):

1. Newton on (E, E_λ) in (λ, S_f*) from the seed (:data:`SEED`), the working
   precision raised up to ``dps + GUARD`` by the schedule of :mod:`eigen.newton`
   (the cost is dominated by the last one or two iterations).
2. The whole solve is repeated at ``dps + 2·GUARD`` digits; the difference is
   the error estimate of every returned number (a second precision), and the
   residuals |E|, |E_λ| relative to the size of the terms of E are checked.
3. Local expansion.  With ε = S_c − S_f* and t = ε^{1/2} the two branches are
   λ = λ_c + μ(±t) with μ(t) = a t + b t² + c t³ + … analytic in t (the fold is
   a square-root branch point in S_f*).  Substituting into the Taylor series
   ``Σ T_ij (λ−λ_c)^i (S_f*−S_c)^j`` of E, ``T_ij = ∂^{i+j}E/∂λ^i∂S^j / (i! j!)``,
   gives ``a² = T_01/T_20`` at order t² and, at order t^{k+1},
   ``m_k = −[t^{k+1}]R / (2 T_20 a)`` for k ≥ 2 (R the residual series with m_k = 0).

Labels follow :mod:`eigen.roots` (ascending real part, a conjugate pair as
α + iβ, α − iβ): below S_c, λ_1 = λ_c − a t + b t² − c t³, above it λ_1 is the
member with positive imaginary part; see :func:`puiseux_pair`.
"""

import functools
from dataclasses import dataclass, field

from slump.symbolic import generated as gen

from . import newton
from .accuracy import GLOBAL, GUARD, check_dps, hand_over, in_context, private_context
from .errors import CheckFailed

_MAX_NEWTON = 40
#: seed of Newton's method: S_c ≈ 1.4976 from the paper (§3.2), λ_c ≈ 1.98 read
#: off a 15-digit run.  Strings, so no float caps the precision.
SEED = ("1.98", "1.4976")
#: number of Puiseux coefficients a, b, c returned (orders t, t², t³).
PUISEUX_TERMS = 3


@dataclass
class _System:
    """The derivatives ∂^{i+j}E/∂λ^i∂S^j at the current precision of ``ctx``, counting
    evaluations; a derivative asked for again at the same point and precision (E_λ in
    Newton's function and Jacobian, E and E_λ for the residual) is not evaluated again."""

    ctx: object
    evaluations: int = field(default=0)
    _values: dict = field(default_factory=dict)

    def d(self, i, j, lam, sf):
        key = (i, j, lam, sf, self.ctx.prec)
        if key not in self._values:
            self.evaluations += 1
            self._values[key] = getattr(gen, f"E_sf_{i}{j}")(self.ctx, lam, sf)
        return self._values[key]


@dataclass(frozen=True)
class CriticalPoint:
    """The double root (λ_c, S_c) and the local expansion of λ_{1,2}.

    ``puiseux`` holds (a, b, c) of λ_{1,2} ≈ λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2},
    ε = S_c − S_f*; every ``*_error`` is the difference from a second solve at
    ``dps + 2·GUARD`` digits plus that solve's own error (:func:`_difference_bound`).
    ``residual`` is max(|E|, |E_λ|·λ_c) relative to the terms of E; ``evaluations``
    counts evaluations of E or one of its derivatives.
    The numbers belong to context ``ctx`` (:func:`find_critical`); the cached points
    are shared between threads and never change.
    """

    dps: int
    sf_crit: object
    lambda_crit: object
    he_crit: object
    puiseux: tuple
    sf_error: object
    lambda_error: object
    he_error: object
    puiseux_error: tuple
    residual: object
    newton_steps: int
    evaluations: int
    ctx: object = None


def _solve(system, dps):
    """(λ_c, S_c, Newton steps) at ``dps`` digits: Newton on (E, E_λ) = 0 in (λ, S_f*)
    (the 2×2 step of :func:`eigen.newton.system`), precision raised by the schedule of
    :func:`eigen.newton.solve` from the 3-digit seed, converged to 10^{3-dps}."""
    ctx, d = system.ctx, system.d
    step = newton.system(ctx, lambda z: [d(0, 0, *z), d(1, 0, *z)],
                         lambda z: [[d(1, 0, *z), d(0, 1, *z)], [d(2, 0, *z), d(1, 1, *z)]])
    s = newton.solve(step, tuple(ctx.mpf(v) for v in SEED), ctx, ctx.mpf(10) ** (3 - dps),
                     target=dps, good=3, max_steps=_MAX_NEWTON,
                     what=f"Newton's method for the double root (E = E_λ = 0) at {dps} digits")
    return s.z[0], s.z[1], s.steps


def _taylor(system, lam, sf, order):
    """T_ij = ∂^{i+j}E/∂λ^i∂S^j/(i! j!) for i + 2j ≤ order (the generated set)."""
    ctx = system.ctx
    return {(i, j): system.d(i, j, lam, sf) / (ctx.factorial(i) * ctx.factorial(j))
            for j in range(order // 2 + 1) for i in range(order - 2 * j + 1)}


def _series_mul(ctx, p, q, degree):
    out = [ctx.mpf(0)] * (degree + 1)
    for i, pi in enumerate(p):
        for j, qj in enumerate(q[: degree + 1 - i]):
            out[i + j] += pi * qj
    return out


def _residual_series(ctx, T, mu, degree):
    """Coefficients of Σ T_ij μ(t)^i (−t²)^j up to t^degree."""
    total = [ctx.mpf(0)] * (degree + 1)
    mu_power = [ctx.mpf(1)]
    for i in range(degree + 1):
        for j in range((degree - i) // 2 + 1):
            if (i, j) not in T:
                continue
            for k, coeff in enumerate(mu_power):
                if k + 2 * j <= degree:
                    total[k + 2 * j] += T[i, j] * (-1) ** j * coeff
        mu_power = _series_mul(ctx, mu_power, mu, degree)
    return total


def puiseux_coefficients(T, terms=PUISEUX_TERMS):
    """(a, b, c, …) of μ(t) = a t + b t² + … solving E(λ_c + μ, S_c − t²) = 0 (step 3),
    in the context of the numbers T_ij."""
    a_squared = T[0, 1] / T[2, 0]
    ctx = a_squared.context
    if a_squared <= 0:
        raise CheckFailed("the double root is not a fold with real roots below S_c "
                          f"(T_01/T_20 = {ctx.nstr(a_squared, 8)} <= 0)")
    mu = [ctx.mpf(0), ctx.sqrt(a_squared)]
    for k in range(2, terms + 1):
        mu.append(ctx.mpf(0))
        mu[k] = -_residual_series(ctx, T, mu, k + 1)[k + 1] / (2 * T[2, 0] * mu[1])
    return tuple(mu[1:])


def _relative_residual(system, lam, sf):
    ctx = system.ctx
    h = gen.he(ctx, sf)
    scale = abs(gen.E_inertia(ctx, lam, h)) + abs(gen.E_slope(ctx, lam, h))
    return max(abs(system.d(0, 0, lam, sf)), abs(system.d(1, 0, lam, sf)) * lam) / scale


def _one_precision(system, dps):
    with system.ctx.workdps(dps):
        lam, sf, steps = _solve(system, dps)
        T = _taylor(system, lam, sf, PUISEUX_TERMS + 1)
        coeffs = puiseux_coefficients(T)
        residual = _relative_residual(system, lam, sf)
        return lam, sf, gen.he(system.ctx, sf), coeffs, residual, steps


def find_critical(dps=30, *, ctx=None):
    """S_f,crit*, λ_c, h_e*(S_c) and the Puiseux coefficients to ``dps`` digits.

    Computed in a private context of its own, never in the global ``mpmath.mp``, and
    cached (``find_critical.cache_clear()`` empties the cache); the numbers are handed
    over exactly in ``ctx``, by default the global context
    (:func:`eigen.accuracy.hand_over`).
    Raises :class:`CheckFailed` when the two precisions disagree beyond
    10^{-dps} (relative) or the residual of E = E_λ = 0 is not small.
    """
    return hand_over(_critical_point(check_dps(dps)), GLOBAL if ctx is None else ctx)


@functools.lru_cache(maxsize=8)
def _critical_point(dps):
    """The :class:`CriticalPoint` in a private context at ``dps + GUARD`` digits."""
    ctx = private_context(dps + GUARD)
    system = _System(ctx)
    lo = _one_precision(system, dps + GUARD)
    hi = _one_precision(system, dps + 2 * GUARD)
    errors = [_difference_bound(ctx, x, y) for x, y in zip(lo[:3], hi[:3], strict=True)]
    p_errors = tuple(_difference_bound(ctx, x, y) for x, y in zip(lo[3], hi[3], strict=True))
    _check(ctx, lo, errors, p_errors, dps)
    return CriticalPoint(dps=dps, sf_crit=+lo[1], lambda_crit=+lo[0], he_crit=+lo[2],
                         puiseux=tuple(+c for c in lo[3]), sf_error=errors[1],
                         lambda_error=errors[0], he_error=errors[2],
                         puiseux_error=p_errors, residual=lo[4], newton_steps=lo[5],
                         evaluations=system.evaluations, ctx=ctx)


find_critical.cache_clear = _critical_point.cache_clear


def _difference_bound(ctx, lo, hi):
    """Error of ``lo`` from its difference to ``hi``, a solve with GUARD more digits: the
    difference plus hi's own error, below 10^-(GUARD/2) of it (at least one unit of lo's
    last digit when the two agree to it)."""
    return abs(lo - hi) * (1 + ctx.mpf(10) ** -(GUARD // 2)) or ctx.eps * abs(lo)


def _check(ctx, lo, errors, p_errors, dps):
    bound = ctx.mpf(10) ** (-dps)
    names = ("λ_c", "S_c", "h_e*(S_c)")
    for name, value, err in zip(names, lo[:3], errors, strict=True):
        if err > bound * abs(value):
            raise CheckFailed(f"{name} differs by {ctx.nstr(err, 3)} between {dps + GUARD} "
                              f"and {dps + 2 * GUARD} digits; raise dps")
    for k, (value, err) in enumerate(zip(lo[3], p_errors, strict=True)):
        if err > bound * max(1, abs(value)):
            raise CheckFailed(f"Puiseux coefficient {k + 1} failed its second-precision check")
    if lo[4] > ctx.mpf(10) ** (-(dps + GUARD // 2)):
        raise CheckFailed(f"residual {ctx.nstr(lo[4], 3)} of E = E_λ = 0 too large")


def puiseux_pair(cp, sf, terms=None, *, ctx=None):
    """λ_1, λ_2 at S_f* = ``sf`` from the local expansion about (λ_c, S_c).

    Below S_c: λ_1 = λ_c + μ(−t) < λ_2 = λ_c + μ(t), t = (S_c − S_f*)^{1/2};
    above: λ_1 = λ_c + μ(i|t|) (imaginary part a|t| > 0), λ_2 = conj(λ_1).
    Truncation error O(ε^{(terms+1)/2}).  Computed in ``ctx``, or (``None``) in a new
    private context at ``cp.dps + GUARD`` digits with the results handed over in the
    global one.
    """
    if ctx is None or ctx is GLOBAL:
        return in_context(lambda c: puiseux_pair(cp, sf, terms, ctx=c), None, cp.dps + GUARD)
    coeffs = [ctx.convert(c) for c in cp.puiseux[: terms or len(cp.puiseux)]]
    eps = ctx.convert(cp.sf_crit) - ctx.convert(sf)
    t = ctx.sqrt(eps) if eps >= 0 else ctx.mpc(0, ctx.sqrt(-eps))

    def branch(tau):
        return ctx.convert(cp.lambda_crit) + sum(c * tau ** (k + 1) for k, c in enumerate(coeffs))

    if eps >= 0:
        return ctx.re(branch(-t)), ctx.re(branch(t))
    upper = branch(t)
    return upper, ctx.conj(upper)
