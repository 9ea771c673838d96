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

from dataclasses import dataclass, replace

import mpmath
from scipy.integrate import solve_ivp
from slump.eigen.errors import CheckFailed
from slump.eigen.float64 import FLOAT64
from slump.symbolic import generated as gen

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
    """A solved detrainment stage: ``at(s)`` gives (t*, S*/k, k·w) at s = ln(ū_d/ū).

    The equations are homogeneous of degree 1 in (S*, ū*) at fixed h*, so they are
    integrated for the state divided by k = |S_d*| (``start`` is that scaled state):
    values of order one on every path, even when S_d* is 1e-200 just above S_c.
    """

    start: DetrainmentStart
    length: object
    at: object
    ta: object
    Sa: object
    scale: object = 1


def _rhs(start, ctx):
    """Right-hand side in s = ln(ū_d/ū); ū = ū_d e^{-s} keeps its relative accuracy
    even when ū_d is astronomically small (just above critical damping)."""
    phi, psi, ubd = start.phi, start.psi, start.ubd

    def F(s, y):
        t, S, w = y
        ub = ubd * ctx.exp(-s)
        return [-gen.arrest_dt_dxi(ctx, S, w, ub, phi, psi),
                -gen.arrest_dS_dxi(ctx, S, w, ub, phi, psi),
                -gen.arrest_dw_dxi(ctx, S, w, phi, psi)]
    return F


def _length(start, digits):
    """Range of s after which e^{-rate·s} and ū/ū_d are below 10^-digits."""
    rate = gen.arrest_rate(mpmath.mp, mpmath.mpmathify(start.phi))
    return mpmath.log(10) * (digits + 3) / min(1, rate)


def _finish(start, length, y_end):
    """Arrest time and slope from the end state plus the local tail of t* (mpmath)."""
    t_end, S_end, w_end = (mpmath.mpmathify(v) for v in y_end)
    phi, psi = mpmath.mpmathify(start.phi), mpmath.mpmathify(start.psi)
    ub_end = mpmath.mpmathify(start.ubd) * mpmath.exp(-length)
    tail = ub_end / -gen.arrest_dub_dt(mpmath.mp, S_end, w_end, phi, psi)
    return mpmath.mpmathify(start.td) + t_end + tail, S_end


def _solve_mpmath(start, digits):
    ctx = mpmath.mp
    length = _length(start, digits)
    w0 = start.he ** (ctx.mpf(3) / 2) / start.ubd
    sol = integrate_ode(_rhs(start, ctx), 0, [ctx.mpf(0), start.Sd, w0], length,
                        ctx.mpf(10) ** (-digits))
    ta, Sa = _finish(start, length, sol.ys[-1])
    return Trajectory(start, length, sol, ta, Sa)


def _solve_float(start, rtol):
    fstart = DetrainmentStart(*(float(v) for v in (start.td, start.Sd, start.he, start.ubd,
                                                    start.phi, start.psi)))
    length = float(_length(start, 15))
    y0 = [0.0, fstart.Sd, fstart.he ** 1.5 / fstart.ubd]
    atol = [rtol * 1e-2 * (abs(v) if v else 1.0) for v in y0]  # each component relative
    sol = solve_ivp(_rhs(fstart, FLOAT64), (0.0, length), y0, method="DOP853",
                    rtol=rtol, atol=atol, dense_output=True)
    if not sol.success:
        raise CheckFailed(f"detrainment integration failed: {sol.message}")
    with mpmath.workdps(20):
        ta, Sa = _finish(start, mpmath.mpf(length), sol.y[:, -1])
    return Trajectory(start, length, lambda s: list(sol.sol(float(s))), ta, Sa)


def check_start(start):
    """The arrest analysis needs S_d* < 0, ū_d* > 0 and 5/4 < φ < 2."""
    if not (start.Sd < 0 and start.ubd > 0):
        raise CheckFailed("detrainment starts with S_d* >= 0 or q_d* <= 0: no finite arrest")
    if not 1.25 < float(start.phi) < 2:
        raise CheckFailed(f"φ = {float(start.phi):.6g} outside (5/4, 2): the arrest "
                          "variables are not monotone; no local analysis for this case")


#: DOP853 tolerance range used on the float64 path (below 1e-13 it stops improving).
FLOAT_RTOL = (1e-13, 1e-8)


def integrate(start, dps, rtol=None):
    """Integrate to arrest twice; return (trajectory, t_a* Estimate, S_a* Estimate).

    ``rtol`` selects the float64 integrator (DOP853) at that tolerance (clipped to
    FLOAT_RTOL); otherwise dps ≤ 15 uses DOP853 at 1e-13 and larger dps the GBS
    integrator at 10^-(dps+5).  The coarse run is 100 times looser; the
    difference of the two runs is the error estimate of the finer one.
    """
    check_start(start)
    k = abs(mpmath.mpmathify(start.Sd))
    scaled = replace(start, Sd=start.Sd / k, ubd=start.ubd / k)
    if rtol is not None or dps <= _FLOAT_DPS:
        fine_tol = min(max(rtol or 0, FLOAT_RTOL[0]), FLOAT_RTOL[1])
        coarse, fine = _solve_float(scaled, 100 * fine_tol), _solve_float(scaled, fine_tol)
        floor = mpmath.mpf(fine_tol)
    else:
        with mpmath.workdps(dps + 10):
            coarse = _solve_mpmath(scaled, dps + 3)
            fine = _solve_mpmath(scaled, dps + 5)
        floor = mpmath.mpf(10) ** (-dps - 3)
    ta = Estimate(fine.ta, abs(fine.ta - coarse.ta) + floor * abs(fine.ta))
    Sa = Estimate(fine.Sa * k, (abs(fine.Sa - coarse.Sa) + floor * abs(fine.Sa)) * k)
    return replace(fine, Sa=fine.Sa * k, scale=k), ta, Sa


def state_at(trajectory, t, ctx=mpmath.mp):
    """(S*, h*, ū*) at time t* in [t_d*, t_a*).

    Solves t*(s) = t on the trajectory by a bracketed secant (t* increases with s);
    beyond the integrated range (within ~10^-dps of arrest) the local arrest
    expansion ū* = -(3/5) S_a* (t_a* - t*), w = w* is used.
    """
    start, k = trajectory.start, ctx.mpf(trajectory.scale)
    target = ctx.mpf(t) - ctx.mpf(start.td)
    end_t, S_end, w_end = trajectory.at(trajectory.length)
    if target >= end_t:
        ub = -gen.arrest_dub_dt(ctx, ctx.mpf(S_end), ctx.mpf(w_end), ctx.mpf(start.phi),
                                ctx.mpf(start.psi)) * ctx.mpf(trajectory.ta - ctx.mpf(t))
        ub = max(ub, 0)
        return ctx.mpf(S_end) * k, (ctx.mpf(w_end) * ub) ** (ctx.mpf(2) / 3), ub * k
    s = ctx.findroot(lambda s: trajectory.at(s)[0] - target,
                     (ctx.mpf(0), ctx.mpf(trajectory.length)), solver="illinois", verify=False)
    return sample(trajectory, s, ctx)[1:]


def sample(trajectory, s, ctx=mpmath.mp):
    """(t*, S*, h*, ū*) at s = ln(ū_d*/ū*) on the trajectory, in the unscaled variables."""
    start, k = trajectory.start, ctx.mpf(trajectory.scale)
    t, S, w = trajectory.at(s)
    ub = ctx.mpf(start.ubd) * ctx.exp(-ctx.mpf(s))
    return (ctx.mpf(start.td) + ctx.mpf(t), ctx.mpf(S) * k, (ctx.mpf(w) * ub) ** (ctx.mpf(2) / 3),
            ub * k)
