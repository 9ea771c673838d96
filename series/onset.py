"""t_d*: the first zero of the full-series basal shear rate γ*(t*) (3.27).

The scan certifies that γ* stays positive before the zero it returns: on
[τ_i, τ_i + Δ] the derivative is bounded by M_i = Σ |λ_n C'_n| e^{-Re λ_n τ_i} plus
the tail, a bound valid for all later τ, so γ* ≥ γ*(τ_i) - M_i Δ > 0 there.  A
bracket [τ_i, τ_i + Δ] with a sign change is accepted only when the same kind of
bound shows γ*' < 0 on it (a single simple zero).  Overdamped cases end the
scan once mode 1 provably dominates the rest for all later times.
Before the first scan point τ_0 the truncated series is not used: γ*(0) = h_e*^{1/2}
and the scan starts where the tail is below 1e-3 h_e*^{1/2}.
"""

from dataclasses import dataclass

from eigen.errors import CheckFailed

from .bypass import pair_numerator
from .estimate import Estimate


@dataclass(frozen=True)
class Onset:
    """Outcome of the zero search: ``tau`` is None when γ* > 0 for all τ > 0."""

    tau: object
    scan_points: int
    modes_used: int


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
    """τ beyond which a zero must have appeared: four periods of the slowest pair."""
    ctx = series.ctx
    if series.pair is not None:
        beta2 = -series.pair.delta2
        if beta2 > 0:
            return 4 * ctx.pi / ctx.sqrt(beta2)
        return 50 / series.pair.centre
    lam1 = series.modes.lam[0]
    return 4 * (ctx.pi / abs(ctx.im(lam1)) if ctx.im(lam1) else 50 / ctx.re(lam1))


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
    """First zero after τ of the pair bracket m_0 cos βτ - m_1 sin(βτ)/β (δ² = -β² < 0)."""
    ctx, pair = series.ctx, series.pair
    m0, m1 = (ctx.re(v) for v in pair.moments(pair_numerator(pair, "gamma", 0)))
    beta = ctx.sqrt(-pair.delta2)
    phase = ctx.atan2(m0 * beta, m1)  # zero where tan(βτ) = m0 β / m1
    k = ctx.ceil((beta * tau - phase) / ctx.pi)
    return (phase + k * ctx.pi) / beta


def scan(series, tau_start, tau_max):
    """Walk from ``tau_start`` to the first sign change of γ*, certifying positivity."""
    ctx = series.ctx
    tau, points = ctx.mpf(tau_start), 0
    g = series.value("gamma", tau)
    min_step = (tau_max - tau) / 4000
    while tau < tau_max:
        points += 1
        if _dominated(series, tau):
            return None, points
        if series.pair is not None and series.pair.delta2 < 0 and _pair_alone(series, tau):
            zero = _pair_zero(series, tau)
            width = zero * ctx.mpf(10) ** (-ctx.dps // 2)
            return (zero - width, zero + width), points
        M = _derivative_bound(series, tau, 1)
        margin = g - series.tail("gamma", tau)
        if margin <= 0:
            raise CheckFailed("γ* vanishes within its truncation error before a sign change")
        step = max(margin / (2 * M), min_step)
        g_next = series.value("gamma", tau + step)
        if g_next < 0:
            slope_at = series.value("gamma", tau, derivative=1)
            if slope_at + _derivative_bound(series, tau, 2) * step >= 0:
                raise CheckFailed("cannot certify a simple first zero of γ*; raise dps")
            return (tau, tau + step), points
        tau, g = tau + step, g_next
    raise CheckFailed(f"γ* has no sign change up to τ = {ctx.nstr(tau_max, 5)}")


def refine(series, bracket, dps):
    """The zero of γ* in ``bracket`` at ``dps`` digits, with its error estimate."""
    ctx = series.ctx
    f = lambda tau: series.value("gamma", tau)  # noqa: E731
    tau = ctx.findroot(f, bracket, solver="anderson")
    for _ in range(3):
        tau -= f(tau) / series.value("gamma", tau, derivative=1)
    slope = abs(series.value("gamma", tau, derivative=1))
    err = (abs(f(tau)) + series.estimate("gamma", tau).error) / slope
    return Estimate(tau, err + abs(tau) * ctx.mpf(10) ** (-dps))
