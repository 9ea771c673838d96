"""Entrainment stage in closed form, paper (3.2)-(3.16).

Nothing here finds roots or integrates: the stage is the exact Bagnold
similarity solution and its time is the generalised arcsine G_{5/4}
(3.13)-(3.14), inverted for S*(t*) by a bracketed solver.
"""

from dataclasses import dataclass

import mpmath

from symbolic import generated as gen

from .estimate import Estimate, exact, rounding
from .state import State

GUARD = 10


@dataclass(frozen=True)
class Entrainment:
    """Closed forms of the entrainment stage for one S_f* > 1 at ``dps`` digits
    (``ctx = mpmath.mp``) or in float64 (``ctx = FLOAT64``)."""

    sf: object
    dps: int
    ctx: object = mpmath.mp

    def _wp(self):
        return self.ctx.workdps(self.dps + GUARD)

    def _closed(self, formula):
        with self._wp():
            return exact(formula(self.ctx, self.ctx.mpf(self.sf)), self.ctx, self.dps + GUARD)

    he = property(lambda self: self._closed(gen.he), doc="h_e* (3.7)")
    qe = property(lambda self: self._closed(gen.qe), doc="q_e* (3.9)")
    te = property(lambda self: self._closed(gen.te), doc="t_e* (3.16)")
    ue = property(lambda self: self._closed(gen.ue), doc="surface velocity at t_e* (§4)")

    def orbit_variable(self, t):
        """Ŝ' = (S* - 1)/(S_f* - 1) at time t* in [0, t_e*], from (3.13).

        Solves t_of_x(x) = t on [0, 1] by the Anderson–Björck bracketed method; the
        error estimate is the residual divided by dt/dx at a second precision.
        """
        ctx = self.ctx
        with self._wp():
            t, sf = ctx.mpf(t), ctx.mpf(self.sf)
            if t <= 0:
                return Estimate(ctx.mpf(1), ctx.mpf(0))
            if t >= gen.te(ctx, sf):
                return Estimate(ctx.mpf(0), ctx.mpf(0))
            x = ctx.findroot(lambda x: gen.t_of_x(ctx, x, sf) - t, (ctx.mpf(0), ctx.mpf(1)),
                             solver="anderson")
        with mpmath.workdps(max(self.dps, 15) + 2 * GUARD):  # residual at a second precision
            xm, tm, sfm = (mpmath.mpmathify(v) for v in (x, t, self.sf))
            slope = gen.dG54(mpmath.mp, xm) * gen.te(mpmath.mp, sfm) / gen.that_e(mpmath.mp)
            err = abs(gen.t_of_x(mpmath.mp, xm, sfm) - tm) / slope
        return Estimate(x, ctx.mpf(err) + abs(x) * rounding(ctx, self.dps + GUARD))

    def state_at(self, t):
        """Slope, discharge, thickness, basal shear rate and surface velocity at t*."""
        x = self.orbit_variable(t)
        ctx = self.ctx
        with self._wp():
            sf = ctx.mpf(self.sf)
            S = 1 + (sf - 1) * x.value
            h = gen.h_of_x(ctx, x.value, sf)
            q = gen.q_of_x(ctx, x.value, sf)
            us = gen.bagnold_u(ctx, 0, h)
            # sensitivities to the orbit variable, for the error estimate
            dS = (sf - 1) * x.error
            rel = rounding(ctx, self.dps + GUARD)
            xs = max(x.value - x.error, ctx.mpf(0))
            dh = abs(h) * rel + abs(gen.h_of_x(ctx, xs, sf) - h)
            dq = abs(q) * rel + abs(gen.q_of_x(ctx, xs, sf) - q)
            return State(
                t=ctx.mpf(t), stage="entrainment",
                S=Estimate(S, dS + abs(S) * rel), q=Estimate(q, dq), h=Estimate(h, dh),
                gamma=Estimate(ctx.sqrt(h), dh), u_surface=Estimate(us, 3 * dh))
