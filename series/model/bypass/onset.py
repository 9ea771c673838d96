"""t_d*: the first zero of the full-series basal shear rate γ*(t*) (3.27).

The scan certifies that γ* stays positive before the zero it returns: on
[τ_i, τ_i + Δ] the derivative is bounded by M_i = Σ |λ_n C'_n| e^{-Re λ_n τ_i} plus
the tail, a bound valid for all later τ, so γ* ≥ γ*(τ_i) - M_i Δ > 0 there.  A
bracket [τ_i, τ_i + Δ] with a sign change is accepted only when the same kind of
bound shows γ*' < 0 on it (a single simple zero).  Overdamped cases end the
scan once mode 1 provably dominates the rest for all later times.
Before the first scan point τ_0 the truncated series is not used: γ*(0) = h_e*^{1/2}
and the scan starts where the tail is below 1e-3 h_e*^{1/2}.  For brittle slopes, where
that would take more modes than the series is allowed, the values come from the
Laplace-domain inversion (:mod:`series.model.bypass.transform`); positivity on [0, τ_1] comes from a
Bromwich bound on γ*' (:func:`initial_segment`) and the modal sums supply the
derivative bounds from τ_1 on.  Where the certified step would shrink
(γ* close to its zero) a step over which γ*' < 0 provably holds is taken instead.
"""

from dataclasses import dataclass

from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate
from slump.series.model.bypass.sums import pair_numerator

#: most scan points before the scan gives up (a certified step can shrink near a
#: double zero of γ*).
MAX_POINTS = 2000
#: Newton steps allowed in :func:`refine` (bisection safeguards them).
MAX_NEWTON = 100
#: units of the working precision in the error of t_d* for the rounding of τ and of λτ.
ROUNDING = 4


@dataclass(frozen=True)
class Onset:
    """Outcome of the zero search: ``tau`` is None when γ* > 0 for all τ > 0."""

    tau: object
    scan_points: int
    modes_used: object  # int, or None when the Laplace inversion evaluated γ*


def _derivative_bound(series, tau, order):
    m, ctx = series.modes, series.ctx
    total = sum(abs(lam) ** order * abs(P) * ctx.exp(-ctx.re(lam) * tau)
                for lam, P in zip(m.lam, m.Cprime))
    return total + series.tail("gamma", tau, derivative=order) + series.pair_bound(tau, order)


def _pair_floor(series):
    """(L, rate) with pair part of γ* ≥ L e^{-rate τ'} for all τ' ≥ 0, or None.

    With δ² ≥ 0 the bracket m_0 cosh δτ - m_1 sinh(δτ)/δ is at least m_0 when m_1 ≤ 0,
    and at least (m_0 + m_1/δ)/2 e^{-δτ} when m_1 > 0 and m_0 ≥ m_1/δ.
    """
    pair, ctx = series.pair, series.ctx
    if pair.delta2 < 0:
        return None
    m0, m1 = (ctx.re(v) for v in pair.moments(pair_numerator(pair, "gamma", 0)))
    delta = ctx.sqrt(pair.delta2)
    if m1 <= 0 and m0 > 0:
        return m0, pair.centre + delta
    if delta > 0 and m0 >= m1 / delta:
        return (m0 + m1 / delta) / 2, pair.centre + delta
    return None


def _dominated(series, tau):
    """True when the slowest part (mode 1, real with C'_1 > 0, or the confluent pair)
    exceeds all the others at every τ' ≥ τ."""
    m, ctx = series.modes, series.ctx
    if series.pair is not None:
        floor = _pair_floor(series)
        if floor is None:
            return False
        level, rate = floor
        rest = sum(abs(P) * ctx.exp(-(ctx.re(lam) - rate) * tau)
                   for lam, P in zip(m.lam, m.Cprime))
        return rest + series.tail("gamma", tau) * ctx.exp(rate * tau) < level
    if ctx.im(m.lam[0]) != 0 or ctx.re(m.Cprime[0]) <= 0:
        return False
    lam1 = ctx.re(m.lam[0])
    rest = sum(abs(P) * ctx.exp(-(ctx.re(lam) - lam1) * tau)
               for lam, P in zip(m.lam[1:], m.Cprime[1:]))
    return rest + series.tail("gamma", tau) * ctx.exp(lam1 * tau) < ctx.re(m.Cprime[0])


def scan_limit(series):
    """τ beyond which a zero must have appeared: four periods of the slowest complex pair
    (for S_f* ≳ 400 real diffusion modes lie below it, so it need not be λ_1, λ_2)."""
    ctx = series.ctx
    if series.pair is not None:
        beta2 = -series.pair.delta2
        if beta2 > 0:
            return 4 * ctx.pi / ctx.sqrt(beta2)
        return 50 / series.pair.centre
    oscillating = [lam for lam in series.modes.lam if ctx.im(lam) != 0]
    if oscillating:
        return 4 * ctx.pi / abs(ctx.im(oscillating[0]))
    return 50 / ctx.re(series.modes.lam[0])


def _pair_alone(series, tau):
    """True when modes n ≥ 3 and the tail are negligible next to the pair at τ."""
    ctx = series.ctx
    rest = sum(abs(P) * ctx.exp(-ctx.re(lam) * tau)
               for lam, P in zip(series.modes.lam, series.modes.Cprime))
    rest += series.tail("gamma", tau)
    m0, m1 = series.pair.moments(pair_numerator(series.pair, "gamma", 0))
    scale = (abs(m0) + abs(m1) / ctx.sqrt(abs(series.pair.delta2) + ctx.eps)) * ctx.exp(
        -series.pair.centre * tau)
    return rest < scale * ctx.eps ** 2


def _pair_zero(series, tau):
    """First zero after τ of the pair bracket m_0 cos βτ - m_1 sin(βτ)/β (δ² = -β² < 0).
    (When βτ is below the rounding of the phase, near π for m_1 < 0, the ceiling can land
    one period early, on a zero ≤ τ: the next one is taken.)"""
    ctx, pair = series.ctx, series.pair
    m0, m1 = (ctx.re(v) for v in pair.moments(pair_numerator(pair, "gamma", 0)))
    beta = ctx.sqrt(-pair.delta2)
    phase = ctx.atan2(m0 * beta, m1)  # zero where tan(βτ) = m0 β / m1
    k = ctx.ceil((beta * tau - phase) / ctx.pi)
    if phase + k * ctx.pi <= beta * tau:
        k += 1
    return (phase + k * ctx.pi) / beta


def _certified_step(series, values, tau, g, short):
    """A step over which γ* provably keeps its sign or has at most one (simple) zero.

    Positivity: γ* ≥ (γ*(τ) - err) - M_1 Δ > 0 for Δ = margin/(2M_1).  When that step is
    below ``short`` and γ*' < 0 is certain, monotonicity takes over: γ*' ≤ γ*'(τ) + M_2 Δ
    stays negative for Δ = |γ*'(τ)|/(2M_2), so γ* has at most one zero on the step.
    """
    margin = g.value - g.error
    if margin <= 0:
        raise CheckFailed("γ* vanishes within its error bound before a sign change; raise dps")
    bound = _derivative_bound(series, tau, 1)
    if not series.ctx.isfinite(bound):
        raise CheckFailed(f"no finite bound on γ*' at τ = {series.ctx.nstr(tau, 5)}")
    step = margin / (2 * bound)
    if step < short:
        slope = _gamma_at(values, tau, derivative=1)
        if slope.value + slope.error < 0:
            step = max(step, -(slope.value + slope.error) / (2 * _derivative_bound(series, tau, 2)))
    return step


def _gamma_at(values, tau, derivative=0):
    """γ*(τ) or γ*'(τ) with its error.  At τ = 0 exactly: h_e*^{1/2} (3.17) and 0 (the
    initial profile (3.21b) is steady for S* = 1, so u*_t = 0 there)."""
    if tau == 0:
        return Estimate(values.ctx.sqrt(values.h) if derivative == 0 else values.ctx.mpf(0), 0)
    return values.estimate("gamma", tau, derivative)


def initial_segment(transform, tau_max):
    """τ_1 ≤ ``tau_max`` with γ* > 0 on [0, τ_1] certified: γ*(0) = h_e*^{1/2} and
    γ*(τ) ≥ h_e*^{1/2} - B(τ_1) τ_1 with the Bromwich bound B of
    :meth:`series.model.bypass.transform.Transform.slope_bound` (the modal bounds are infinite at
    τ = 0, where the series converges only like λ_n^{-1})."""
    ctx = transform.ctx
    g0, tau1 = ctx.sqrt(transform.h), ctx.mpf(tau_max)
    for _ in range(40):
        if transform.slope_bound(tau1) * tau1 < g0 / 2:
            return tau1
        tau1 /= 2
    raise CheckFailed("cannot certify γ* > 0 near the start of bypass")


def scan(series, tau_start, tau_max, values=None):
    """Walk from ``tau_start`` to the first sign change of γ*, certifying positivity.

    ``values`` (default: ``series``) gives γ*, γ*' with their errors, e.g. a
    :class:`series.model.bypass.transform.Transform` at short times; ``series`` always gives the
    bounds M_1, M_2 on |γ*'|, |γ*''| (modal sums with tails, valid for all later τ).
    """
    ctx, values = series.ctx, values or series
    tau, points = ctx.mpf(tau_start), 0
    g = _gamma_at(values, tau)
    short = (tau_max - tau) / 4000
    while tau < tau_max:
        points += 1
        if points > MAX_POINTS:
            raise CheckFailed(f"the certified scan of γ* stalls at τ = {ctx.nstr(tau, 8)} "
                              f"after {MAX_POINTS} steps")
        if _dominated(series, tau):
            return None, points
        if series.pair is not None and series.pair.delta2 < 0 and _pair_alone(series, tau):
            zero = _pair_zero(series, tau)
            width = zero * ctx.mpf(10) ** (-ctx.dps // 2)
            return (zero - width, zero + width), points
        step = _certified_step(series, values, tau, g, short)
        g_next = _gamma_at(values, tau + step)
        if g_next.value < 0:
            slope_at = _gamma_at(values, tau, derivative=1)
            upper = slope_at.value + slope_at.error + _derivative_bound(series, tau, 2) * step
            if upper >= 0:
                raise CheckFailed("cannot certify a simple first zero of γ*; raise dps")
            return (tau, tau + step), points
        tau, g = tau + step, g_next
    raise CheckFailed(f"γ* has no sign change up to τ = {ctx.nstr(tau_max, 5)}")


def refine(series, bracket, dps):
    """The zero of γ* in ``bracket`` at ``dps`` digits, with its error estimate.

    Newton's method safeguarded by bisection: γ* > 0 left of the zero and γ*' < 0 on the
    bracket (certified by :func:`scan`), so the sign of γ* keeps the bracket.  Value and
    slope come from the same evaluation (cached nodes for a Laplace inversion).

    The error is a-posteriori: (|γ*(τ)| + its error bound)/|γ*'(τ)| (the residual and
    what the series' estimate says of it: tails, coefficient and root errors, the pair's
    quadrature and δ²), plus :data:`ROUNDING` units of the working precision in τ (its
    rounding, and that of the products λτ whose exponentials the sums take).
    """
    ctx = series.ctx
    lo, hi = bracket
    tau, tol = (lo + hi) / 2, abs(hi) * max(ctx.mpf(10) ** (-dps - 2), 4 * ctx.eps)
    for _ in range(MAX_NEWTON):
        g = series.value("gamma", tau)
        lo, hi = (tau, hi) if g > 0 else (lo, tau)
        step = g / series.value("gamma", tau, derivative=1)
        if abs(step) < tol:
            tau -= step
            break
        tau = tau - step if lo < tau - step < hi else (lo + hi) / 2
    else:
        raise CheckFailed(f"Newton's method for the zero of γ* did not converge in {MAX_NEWTON} "
                          "steps")
    slope = abs(series.value("gamma", tau, derivative=1))
    estimate = series.estimate("gamma", tau)
    err = (abs(estimate.value) + estimate.error) / slope
    return Estimate(tau, err + ROUNDING * ctx.eps * abs(tau))
