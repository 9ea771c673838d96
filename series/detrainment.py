"""Detrainment stage to arrest: (3.32), (3.36), (3.37) in arrest variables.

Integrating in t* runs into the singular arrival h*, ū* → 0.  Instead the
independent variable is ξ = ln ū* (ū* decreases strictly while S* < 0 and φ < 2)
and the state is (t*, S*, w) with w = h*^{3/2}/ū*; the right-hand sides (from
:mod:`symbolic.detrainment`) are regular, and arrest is the attracting fixed point
w → w* = 5ψ/(S_a*(5-4φ)) reached as ξ → -∞ at the rate 5(4φ-5)/(3φ) (needs φ > 5/4).
The integration runs over s = ξ_d - ξ ∈ [0, L] with L chosen so that the
neglected tail is below the target; the tail of t* is added from the local
expansion ū*' → (3/5)S_a*, dt*/dξ ≈ ū*/ū*'.

Integrators: Gragg–Bulirsch–Stoer extrapolation in mpmath (:mod:`series.ode`) at
dps > 15, or SciPy's DOP853 at dps ≤ 15; either way the result is computed twice
(two tolerances) and the difference is the error estimate.
"""

from dataclasses import dataclass

import mpmath
import numpy as np
from scipy.integrate import solve_ivp

from eigen.errors import CheckFailed
from symbolic import generated as gen

from .estimate import Estimate
from .ode import integrate as integrate_ode

_FLOAT_DPS = 15


@dataclass(frozen=True)
class DetrainmentStart:
    """Initial conditions (3.38) and the frozen shape factors."""

    td: object
    Sd: object
    he: object
    ubd: object
    phi: object
    psi: object


@dataclass(frozen=True)
class Trajectory:
    """A solved detrainment stage: ``at(s)`` gives (t*, S*, w) at s = ln(ū_d/ū)."""

    start: DetrainmentStart
    length: object
    at: object
    ta: object
    Sa: object


def _rhs(start, ctx):
    phi, psi, xi_d = start.phi, start.psi, ctx.log(start.ubd)

    def F(s, y):
        t, S, w = y
        ub = ctx.exp(xi_d - s)
        return [-gen.arrest_dt_dxi(ctx, S, w, ub, phi, psi),
                -gen.arrest_dS_dxi(ctx, S, w, ub, phi, psi),
                -gen.arrest_dw_dxi(ctx, S, w, phi, psi)]
    return F


def _length(start, digits):
    """Range of s after which e^{-rate·s} and ū/ū_d are below 10^-digits."""
    rate = gen.arrest_rate(mpmath.mp, start.phi)
    return mpmath.log(10) * (digits + 3) / min(1, rate)


def _finish(start, length, y_end):
    """Arrest time and slope from the end state plus the local tail of t*."""
    t_end, S_end, w_end = y_end
    ub_end = start.ubd * mpmath.exp(-length)
    tail = ub_end / -gen.arrest_dub_dt(mpmath.mp, S_end, w_end, start.phi, start.psi)
    return start.td + t_end + tail, S_end


def _solve_mpmath(start, digits):
    ctx = mpmath.mp
    length = _length(start, digits)
    w0 = start.he ** (ctx.mpf(3) / 2) / start.ubd
    sol = integrate_ode(_rhs(start, ctx), 0, [ctx.mpf(0), start.Sd, w0], length,
                        ctx.mpf(10) ** (-digits))
    ta, Sa = _finish(start, length, sol.ys[-1])
    return Trajectory(start, length, sol, ta, Sa)


class _FloatCtx:
    exp = staticmethod(np.exp)
    log = staticmethod(np.log)

    @staticmethod
    def mpf(v):
        return float(v)


def _solve_float(start, rtol):
    fstart = DetrainmentStart(*(float(v) for v in (start.td, start.Sd, start.he, start.ubd,
                                                    start.phi, start.psi)))
    length = float(_length(start, 15))
    y0 = [0.0, fstart.Sd, fstart.he ** 1.5 / fstart.ubd]
    sol = solve_ivp(_rhs(fstart, _FloatCtx), (0.0, length), y0, method="DOP853",
                    rtol=rtol, atol=rtol * 1e-2, dense_output=True)
    if not sol.success:
        raise CheckFailed(f"detrainment integration failed: {sol.message}")
    with mpmath.workdps(20):
        ta, Sa = _finish(start, mpmath.mpf(length), [mpmath.mpf(v) for v in sol.y[:, -1]])
    return Trajectory(start, length, lambda s: [mpmath.mpf(v) for v in sol.sol(float(s))],
                      ta, Sa)


def check_start(start):
    """The arrest analysis needs S_d* < 0, ū_d* > 0 and 5/4 < φ < 2."""
    if not (start.Sd < 0 and start.ubd > 0):
        raise CheckFailed("detrainment starts with S_d* >= 0 or q_d* <= 0: no finite arrest")
    if not mpmath.mpf(5) / 4 < start.phi < 2:
        raise CheckFailed(f"φ = {mpmath.nstr(start.phi, 6)} outside (5/4, 2): the arrest "
                          "variables are not monotone; no local analysis for this case")


def integrate(start, dps):
    """Integrate to arrest twice; return (trajectory, t_a* Estimate, S_a* Estimate)."""
    check_start(start)
    if dps <= _FLOAT_DPS:
        coarse, fine = _solve_float(start, 1e-11), _solve_float(start, 1e-13)
        floor = mpmath.mpf(10) ** -13
    else:
        with mpmath.workdps(dps + 10):
            coarse = _solve_mpmath(start, dps + 2)
            fine = _solve_mpmath(start, dps + 5)
        floor = mpmath.mpf(10) ** (-dps - 3)
    ta = Estimate(fine.ta, abs(fine.ta - coarse.ta) + floor * abs(fine.ta))
    Sa = Estimate(fine.Sa, abs(fine.Sa - coarse.Sa) + floor * abs(fine.Sa))
    return fine, ta, Sa


def state_at(trajectory, t):
    """(S*, h*, ū*) at time t* in [t_d*, t_a*) by solving t*(s) = t on the trajectory."""
    start = trajectory.start
    target = mpmath.mpf(t) - start.td
    s = mpmath.findroot(lambda s: trajectory.at(s)[0] - target,
                        (mpmath.mpf(0), mpmath.mpf(trajectory.length)), solver="anderson")
    _, S, w = trajectory.at(s)
    ub = start.ubd * mpmath.exp(-s)
    return S, (w * ub) ** (mpmath.mpf(2) / 3), ub
