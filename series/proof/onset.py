"""t_d*: the first zero of γ*(t*) (3.27) after t_e*, proven in ball arithmetic.

With τ = t* − t_e* and γ* summed over every mode by :class:`series.proof.sums.BallSeries`
(certified modes plus a proven enclosure of all the others):

1. *Isolation (interval Newton).*  Newton's method on the midpoints gives τ̃; on
   X = [τ̃ − r, τ̃ + r], if γ*'(X) < 0 and N(X) = τ̃ − γ*(τ̃)/γ*'(X) lies inside X, then
   X holds exactly one zero of γ*, and it lies in N(X) (the enclosure returned; the
   step is repeated once on N(X) to tighten it).
2. *No earlier zero.*  From τ = 0 (γ*(0) = h_e*^{1/2} > 0) a scan proves γ* > 0 on
   consecutive intervals I = [a, b]: on I, γ* ≥ head(m) − |head'(I)|(b − a)/2 − T_γ e^{−Ra}
   (mean value form for the certified modes, the one-sided tail for the others), and
   the step grows or halves with the margin.  Where the steps start to shrink (γ*
   close to its zero), γ*' < 0 is proven instead on [a, sup X] (mean value form with
   γ*''), so γ* decreases from γ*(a) > 0 to its only zero there.
"""

from dataclasses import dataclass

import flint
from flint import arb
from slump.eigen.arb import interval
from slump.eigen.errors import CheckFailed

#: most positivity steps (and monotonicity pieces) before the scan gives up.
MAX_STEPS = 6000
#: Newton steps on the midpoints.
MAX_NEWTON = 80
#: half-widths tried for the interval Newton box, as multiples of the first guess.
_WIDENINGS = (4, 2**12, 2**24)
#: pieces allowed for one monotonicity proof.
_MONOTONE_BUDGET = 400


@dataclass(frozen=True)
class ProvenOnset:
    """τ_d = t_d* − t_e* in the ball ``tau`` (the only zero of γ* there and the first
    after τ = 0); γ* > 0 was proven on [0, ``monotone_from``] in ``steps`` intervals and
    γ*' < 0 on [``monotone_from``, sup tau] in ``pieces`` intervals."""

    tau: arb
    monotone_from: arb
    steps: int
    pieces: int


def _mean_value(series, kind, lo, hi, derivative):
    """Ball of the certified modes' d^k/dτ^k of ``kind`` over [lo, hi] (mean value form)."""
    mid = ((lo + hi) / 2).mid()
    spread = series.head(kind, interval(lo, hi), derivative + 1).abs_upper() * (hi - lo) / 2
    return series.head(kind, arb(mid), derivative) + arb(0, spread)


def _gamma_lower(series, lo, hi):
    """A lower bound of γ* on [lo, hi]."""
    head = _mean_value(series, "gamma", lo, hi, 0)
    return head.lower() - series.excess["gamma"] * (-series.R * lo).exp()


def _slope_upper(series, lo, hi):
    """An upper bound of γ*' on [lo, hi] (the exterior part of γ*' is ≥ 0)."""
    head = _mean_value(series, "gamma", lo, hi, 1)
    return head.upper() + series.tail("gamma", arb(lo), 1).upper()


def newton_zero(series, guess):
    """The zero of the certified modes' γ* near ``guess`` by Newton on the midpoints, to
    about the working precision (it stops when the steps no longer shrink)."""
    tau, last = arb(guess), None
    for _ in range(MAX_NEWTON):
        step = (series.head("gamma", tau).mid() / series.head("gamma", tau, 1).mid()).mid()
        if last is not None and abs(step) >= last and abs(step) <= tau * _NEWTON_FLOOR():
            return tau
        tau, last = (tau - step).mid(), abs(step)
        if not tau > 0:
            raise CheckFailed("Newton's method for the zero of γ* left τ > 0")
    raise CheckFailed(f"Newton's method for the zero of γ* did not converge from τ = {guess}")


def _NEWTON_FLOOR():
    """Relative step size reached by Newton's method on midpoints (a quarter of the bits)."""
    return arb(2) ** (-(3 * flint.ctx.prec) // 4)


def isolate(series, tau):
    """Interval Newton about the point ``tau`` (module step 1): the ball of the zero."""
    g0 = series.value("gamma", tau)
    slope = series.head("gamma", tau, 1)
    if not slope < 0:
        raise CheckFailed(f"γ*' < 0 is not proven at the zero of γ* near τ = {tau.mid()}: "
                          "not a downward crossing, so not the first zero")
    first = 4 * g0.abs_upper() / slope.abs_lower() + tau * arb(2) ** (16 - flint.ctx.prec)
    for widen in _WIDENINGS:
        r = first * widen
        X = interval(tau - r, tau + r)
        N = _newton_step(series, tau, g0, X)
        if N is not None:
            again = _newton_step(series, arb(N.mid()), series.value("gamma", arb(N.mid())), N)
            return again if again is not None else N
    raise CheckFailed(f"interval Newton did not isolate the zero of γ* near τ = {tau.mid()}")


def _newton_step(series, tau, g0, X):
    """N(X) when it lies in the interior of X and γ*'(X) < 0, else None."""
    slope = series.value("gamma", X, 1)
    if not slope < 0:
        return None
    N = tau - g0 / slope
    return N if X.contains_interior(N) else None


def _decreasing(series, lo, hi, budget):
    """Number of pieces proving γ*' < 0 on [lo, hi], or None if ``budget`` is not enough."""
    stack, pieces = [(lo, hi)], 0
    while stack:
        a, b = stack.pop()
        pieces += 1
        if pieces > budget:
            return None
        if _slope_upper(series, a, b) < 0:
            continue
        m = ((a + b) / 2).mid()
        stack += [(m, b), (a, m)]
    return pieces


def _monotone_start(series, X):
    """(a, pieces): the smallest a = sup X − d·2^k found with γ*' < 0 proven on [a, sup X]."""
    best, used = X.lower(), 0
    reach = X.upper() - X.lower()
    while True:
        reach = reach * 4
        a = X.upper() - reach
        if not a > 0:
            return best, used
        pieces = _decreasing(series, a, X.upper(), _MONOTONE_BUDGET)
        if pieces is None:
            return best, used
        best, used = a, pieces


def first_zero(series, guess):
    """The proven first zero τ_d of γ* (3.27) after τ = 0 (t_d* = t_e* + τ_d).

    Parameters
    ----------
    series : BallSeries
        γ* over every mode (:mod:`series.proof.sums`), at the current flint precision.
    guess : float
        An approximation of τ_d; the proof does not depend on it.

    Returns
    -------
    ProvenOnset

    Raises
    ------
    CheckFailed
        When the zero near ``guess`` is not a downward crossing or γ* cannot be proven
        positive before it (an earlier zero, or S_f* so close to S_c that the scan is
        too long).
    """
    X = isolate(series, newton_zero(series, guess))
    end, pieces = _monotone_start(series, X)
    a, step, steps = arb(0), end / 64, 0
    while True:
        steps += 1
        if steps > MAX_STEPS:
            raise CheckFailed(f"γ* > 0 could not be proven before τ_d in {MAX_STEPS} steps "
                              f"(reached τ = {a.mid()} of {X.mid()}); S_f* may be too close "
                              "to S_c for a certified scan")
        b = a + step if a + step < end else end
        if _gamma_lower(series, a, b) > 0:
            if b is end:
                return ProvenOnset(tau=X, monotone_from=end, steps=steps, pieces=pieces)
            a, step = b, step * 3 / 2
        else:
            step = step / 2
