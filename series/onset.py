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
    return total + series.tail("gamma", tau, derivative=order)


def _dominated(series, tau):
    """True when mode 1 (real, C'_1 > 0) exceeds all others at every τ' ≥ τ."""
    m, ctx = series.modes, series.ctx
    if ctx.im(m.lam[0]) != 0 or ctx.re(m.Cprime[0]) <= 0:
        return False
    lam1 = ctx.re(m.lam[0])
    rest = sum(abs(P) * ctx.exp(-(ctx.re(lam) - lam1) * tau)
               for lam, P in zip(m.lam[1:], m.Cprime[1:]))
    return rest + series.tail("gamma", tau) * ctx.exp(lam1 * tau) < ctx.re(m.Cprime[0])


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
