"""Entrainment stage in closed form, paper (3.2)-(3.16).

Nothing here finds roots or integrates: the stage is the exact Bagnold
similarity solution and its time is the generalised arcsine G_{5/4}
(3.13)-(3.14), inverted for S*(t*) by a bracketed solver.
"""

from dataclasses import dataclass

import mpmath

from symbolic import generated as gen

from .estimate import Estimate, exact
from .state import State

GUARD = 10


@dataclass(frozen=True)
class Entrainment:
    """Closed forms of the entrainment stage for one S_f* > 1 at ``dps`` digits."""

    sf: object
    dps: int

    def _ctx(self):
        return mpmath.workdps(self.dps + GUARD)

    @property
    def he(self):
        """h_e* (3.7)."""
        with self._ctx():
            return exact(gen.he(mpmath.mp, self.sf), self.dps + GUARD)

    @property
    def qe(self):
        """q_e* (3.9)."""
        with self._ctx():
            return exact(gen.qe(mpmath.mp, self.sf), self.dps + GUARD)

    @property
    def te(self):
        """t_e* (3.16)."""
        with self._ctx():
            return exact(gen.te(mpmath.mp, self.sf), self.dps + GUARD)

    @property
    def ue(self):
        """Surface velocity at t_e* (§4)."""
        with self._ctx():
            return exact(gen.ue(mpmath.mp, self.sf), self.dps + GUARD)

    def orbit_variable(self, t):
        """Ŝ' = (S* - 1)/(S_f* - 1) at time t* in [0, t_e*], from (3.13).

        Solves t_of_x(x) = t on [0, 1] by the Anderson–Björck bracketed method; the
        error estimate is the residual divided by dt/dx at a second precision.
        """
        with self._ctx():
            t = mpmath.mpf(t)
            if t <= 0:
                return Estimate(mpmath.mpf(1), mpmath.mpf(0))
            if t >= gen.te(mpmath.mp, self.sf):
                return Estimate(mpmath.mpf(0), mpmath.mpf(0))
            f = lambda x: gen.t_of_x(mpmath.mp, x, self.sf) - t  # noqa: E731
            x = mpmath.findroot(f, (mpmath.mpf(0), mpmath.mpf(1)), solver="anderson")
        with mpmath.workdps(self.dps + 2 * GUARD):
            slope = gen.dG54(mpmath.mp, x) * gen.te(mpmath.mp, self.sf) / gen.that_e(mpmath.mp)
            err = abs(f(x)) / slope
        return Estimate(x, err + abs(x) * mpmath.mpf(10) ** (-self.dps - GUARD))

    def state_at(self, t):
        """Slope, discharge, thickness, basal shear rate and surface velocity at t*."""
        x = self.orbit_variable(t)
        with self._ctx():
            ctx = mpmath.mp
            S = 1 + (self.sf - 1) * x.value
            h = gen.h_of_S(ctx, S, self.sf)
            q = gen.q_of_S(ctx, S, self.sf)
            us = gen.bagnold_u(ctx, 0, h)
            # sensitivities to the orbit variable, for the error estimate
            dS = (self.sf - 1) * x.error
            rel = mpmath.mpf(10) ** (-self.dps - GUARD)
            dh = abs(h) * rel + (abs(gen.h_of_S(ctx, S + dS, self.sf) - h) if dS else 0)
            dq = abs(q) * rel + (abs(gen.q_of_S(ctx, S + dS, self.sf) - q) if dS else 0)
            return State(
                t=mpmath.mpf(t), stage="entrainment",
                S=Estimate(S, dS + abs(S) * rel), q=Estimate(q, dq), h=Estimate(h, dh),
                gamma=Estimate(mpmath.sqrt(h), dh), u_surface=Estimate(us, 3 * dh))
