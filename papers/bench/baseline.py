"""A straightforward one-avalanche solver: the yardstick of the speed comparison.

What a careful first implementation would do, with none of the library's shortcuts
(the same generated expressions from :mod:`symbolic`, so only the algorithms differ):

1. *Roots*, cold start: mpmath.findroot (Newton with dE/dλ) on E from asymptotic
   seeds, one root at a time — λ(j_{n-1}) (zeros of the inertia term) for n ≥ 3 and
   λ(j_1)(1 + i) for the complex pair (λ_2 = conj λ_1); no count, no check.
2. *Projections* by quadrature: C_n = B((1,u_0), φ_n)/B(φ_n, φ_n) with the bilinear
   form B((S,u),(T,v)) = −ST/(8h) + ∫_0^1 uv dη, both integrals by mpmath.quad
   (tanh-sinh); C'_n = C_n·(h^{1/2} + λ_n²/(8h^{1/2})) (3.28).
3. *t_d** by scanning γ*(τ) = Re Σ C'_n e^{-λ_n τ} on a grid of step :data:`SCAN_STEP`
   for the first sign change, then bisection; S_d*, q_d* are the series there.
4. *φ, ψ* (3.35) by mpmath.quad of the profile u = Re Σ C_n e^{-λ_n τ_d} f_n(η) and of
   its η-derivative: φ = ∫u²/ū², ψ = ∫η^{1/2}u_η²/ū², ū = ∫u.
5. *Detrainment* (3.32), (3.36), (3.37) in t* by scipy's solve_ivp, default method
   RK45, rtol = the target, atol = target·1e-3, with a terminal event at h* =
   target^{2/3} (h* → 0 at arrest; the neglected time is of order target).

Working precision: ``ceil(-log10 rtol) + 5`` digits; N = :data:`MODES` modes (the
truncation error at τ_d ≈ 0.52 for S_f* = 3 is far below 1e-12 with 10 modes, see
``modes.csv``), on a private mpmath context.  Runtime at rtol = 1e-12: about 20 s.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from slump.eigen.float64 import FLOAT64
from slump.eigen.roots import bessel_zeros, kappa_to_lambda
from slump.symbolic import generated as gen

from .common import context

MODES = 10
SCAN_STEP = "0.01"


@dataclass(frozen=True)
class BaselineResult:
    """The Table 2 quantities of one avalanche (mpmath numbers or floats)."""

    td: object
    Sd: object
    qd: object
    phi: object
    psi: object
    ta: object
    Sa: object


def cold_roots(sf, n, dps, ctx=None):
    """λ_1..λ_n by findroot (Newton) from asymptotic seeds, one at a time, on ``ctx``
    (default: a new private context at ``dps`` digits)."""
    ctx = ctx or context(dps)
    h = gen.he(ctx, ctx.mpf(sf))

    def f(z):
        return gen.E(ctx, z, h)

    def df(z):
        return gen.dE(ctx, z, h)

    seeds = [kappa_to_lambda(ctx.mpf(j), h) for j in bessel_zeros(n)]
    pair = ctx.findroot(f, seeds[0] * ctx.mpc(1, 1), solver="newton", df=df)
    rest = [ctx.findroot(f, s, solver="newton", df=df) for s in seeds[1:n - 1]]
    return [pair, ctx.conj(pair), *rest]


def bilinear(ctx, h, S, u, T, v):
    """B((S,u),(T,v)) = −ST/(8h) + ∫_0^1 u v dη by ``ctx.quad``."""
    return -S * T / (8 * h) + ctx.quad(lambda eta: u(eta) * v(eta), [0, 1])


def quadrature_C(ctx, lam, h):
    """C_n = B((1,u_0), φ_n)/B(φ_n, φ_n) by quadrature, φ_n = (1, f_n)."""
    def fn(eta):
        return gen.f_mode(ctx, eta, lam, h)

    def u0(eta):
        return gen.u0(ctx, eta, h)

    return bilinear(ctx, h, 1, u0, 1, fn) / bilinear(ctx, h, 1, fn, 1, fn)


def _series(ctx, lams, weights, tau):
    return ctx.re(sum(w * ctx.exp(-lam * tau) for lam, w in zip(lams, weights)))


def _onset(ctx, lams, Cp):
    """First zero of γ*(τ) by a scan of step SCAN_STEP and bisection."""
    step = ctx.mpf(SCAN_STEP)
    tau = step
    while _series(ctx, lams, Cp, tau + step) > 0:
        tau += step
        if tau > 50:
            raise RuntimeError("baseline: no zero of the basal shear rate before τ = 50")
    return ctx.findroot(lambda t: _series(ctx, lams, Cp, t), (tau, tau + step),
                        solver="bisect")


def _shape(ctx, lams, C, h, tau):
    amps = [c * ctx.exp(-lam * tau) for c, lam in zip(C, lams)]

    def u(eta):
        return ctx.re(sum(a * gen.f_mode(ctx, eta, lam, h) for a, lam in zip(amps, lams)))

    def du(eta):
        return ctx.re(sum(a * gen.df_mode(ctx, eta, lam, h) for a, lam in zip(amps, lams)))

    ub = ctx.quad(u, [0, 1])
    return (ctx.quad(lambda e: u(e) ** 2, [0, 1]) / ub**2,
            ctx.quad(lambda e: ctx.sqrt(e) * du(e) ** 2, [0, 1]) / ub**2)


def _detrain(td, Sd, h, ubd, phi, psi, rtol):
    """(t_a*, S_a*) by RK45 in t* to the event h* = rtol^{2/3}."""
    phi, psi, h_stop = float(phi), float(psi), rtol ** (2 / 3)

    def rhs(t, y):
        S, hh, ub = y
        return [gen.detr_dS_dt(FLOAT64, hh, ub), gen.detr_dh_dt(FLOAT64, S, hh, ub, phi, psi),
                gen.detr_dub_dt(FLOAT64, S, hh, ub, phi, psi)]

    def thin(t, y):
        return y[1] - h_stop

    thin.terminal, thin.direction = True, -1
    sol = solve_ivp(rhs, (float(td), float(td) + 100), [float(Sd), float(h), float(ubd)],
                    rtol=rtol, atol=rtol * 1e-3, events=thin)
    if not sol.t_events[0].size:
        raise RuntimeError(f"baseline: RK45 did not reach h* = {h_stop:g}: {sol.message}")
    return sol.t_events[0][0], sol.y_events[0][0][0]


def solve(sf, rtol=1e-12):
    """The Table 2 quantities of S_f* = ``sf`` to about ``rtol``, the straightforward way."""
    dps = math.ceil(-math.log10(rtol)) + 5
    ctx = context(dps)
    sfm = ctx.mpf(sf)
    h, te = gen.he(ctx, sfm), gen.te(ctx, sfm)
    lams = cold_roots(sf, MODES, dps, ctx)
    C = [quadrature_C(ctx, lam, h) for lam in lams]
    Cp = [c * (ctx.sqrt(h) + lam**2 / (8 * ctx.sqrt(h))) for c, lam in zip(C, lams)]
    tau = _onset(ctx, lams, Cp)
    Sd = _series(ctx, lams, C, tau)
    qd = _series(ctx, lams, [lam * c / 8 for lam, c in zip(lams, C)], tau)
    phi, psi = _shape(ctx, lams, C, h, tau)
    ta, Sa = _detrain(te + tau, Sd, h, qd / h, phi, psi, rtol)
    return BaselineResult(td=te + tau, Sd=Sd, qd=qd, phi=phi, psi=psi, ta=np.float64(ta),
                          Sa=np.float64(Sa))
