"""Entrainment stage in closed form, paper (3.2)-(3.16).

Nothing here finds roots or integrates: the stage is the exact Bagnold
similarity solution and its time is the generalised arcsine G_{5/4}
(3.13)-(3.14), inverted for S*(t*) by a bracketed solver.
"""

from dataclasses import dataclass, field

from slump.eigen.accuracy import Accuracy
from slump.eigen.estimate import Estimate, closed_form, rounding
from slump.series.model.state import State
from slump.symbolic import generated as gen

#: the orbit is solved for w = 1 - Ŝ'² while w ≤ W_SWITCH (early times), for Ŝ' after.
W_SWITCH = "0.5"


@dataclass(frozen=True)
class Entrainment:
    """Closed forms of the entrainment stage for one S_f* > 1.

    ``sf`` is S_f* with every digit the user gave (an mpf of its own precision, see
    :meth:`slump.eigen.inputs.ExactReal.at`; a float on the float64 backend): the
    closed forms take S_f* - 1 from it exactly, so a weak avalanche S_f* = 1 + 1e-26
    keeps all its digits.  ``ctx`` is the private context of ``accuracy`` (FLOAT64 on
    the float64 backend); its precision is set here, never inherited.  ``ran`` (the
    avalanche's record of stages run) gets "entrainment" on first use.
    """

    sf: object
    accuracy: Accuracy
    ctx: object
    ran: list = field(default_factory=list, compare=False, repr=False)

    def _wp(self):
        if "entrainment" not in self.ran:
            self.ran.append("entrainment")
        return self.ctx.workdps(self.accuracy.working_dps)

    def _closed(self, formula):
        with self._wp():
            return closed_form(+self.ctx.mpf(formula(self.ctx, self.sf)), self.ctx)

    he = property(lambda self: self._closed(gen.he), doc="h_e* (3.7)")
    qe = property(lambda self: self._closed(gen.qe), doc="q_e* (3.9)")
    te = property(lambda self: self._closed(gen.te), doc="t_e* (3.16)")
    ue = property(lambda self: self._closed(gen.ue), doc="surface velocity at t_e* (§4)")

    def orbit_variable(self, t):
        """The point of the orbit at time t* in [0, t_e*], from (3.13).

        Returns ``(name, Estimate)``: for t* up to T_SWITCH the variable w = 1 - Ŝ'²
        (solving ½B_w(3/8, 1/2) = t̂, with no cancellation near failure), beyond it
        x = Ŝ' = (S* - 1)/(S_f* - 1) (solving t̂_e - G_{5/4}(x) = t̂).  Both by the
        Anderson–Björck bracketed method; the error estimate is the residual at a
        second precision divided by the derivative.
        """
        ctx = self.ctx
        with self._wp():
            t, sf = ctx.mpf(t), self.sf
            if t <= 0:
                return "w", Estimate(ctx.mpf(0), ctx.mpf(0))
            if t >= gen.te(ctx, sf):
                return "x", Estimate(ctx.mpf(0), ctx.mpf(0))
            name = "w" if t <= gen.t_of_w(ctx, ctx.mpf(W_SWITCH), sf) else "x"
            if name == "w":  # in σ = w^{3/8}, t* is nearly linear: relative accuracy at t → 0
                power = ctx.mpf(8) / 3
                f = lambda sg: gen.t_of_w(ctx, sg**power, sf) - t  # noqa: E731
                df = lambda sg: gen.dt_of_w(ctx, sg**power, sf) * power * sg ** (power - 1)  # noqa: E731
                top = ctx.mpf(W_SWITCH) ** (1 / power)
            else:
                f = lambda v: gen.t_of_x(ctx, v, sf) - t  # noqa: E731
                df = lambda v: -gen.dG54(ctx, v) * gen.te(ctx, sf) / gen.that_e(ctx)  # noqa: E731
                top = ctx.mpf(1)
            v = ctx.findroot(f, (ctx.mpf(0), top), solver="anderson", verify=False)
            for _ in range(3):
                v -= f(v) / df(v)
            if name == "w":
                v = v**power
        # the residual at a second precision (a private mpmath context on either backend)
        check = self.accuracy.on_mpmath().context(max(self.accuracy.dps, 15)
                                                  + 2 * self.accuracy.guard)
        vm, tm, sfm = (check.convert(a) for a in (v, t, self.sf))
        rate = abs(gen.dt_of_w(check, vm, sfm)) if name == "w" else (
            gen.dG54(check, vm) * gen.te(check, sfm) / gen.that_e(check))
        err = abs((gen.t_of_w if name == "w" else gen.t_of_x)(check, vm, sfm) - tm) / rate
        return name, Estimate(v, ctx.mpf(err) + abs(v) * rounding(ctx))

    def state_at(self, t):
        """Slope, discharge, thickness, basal shear rate and surface velocity at t*."""
        name, v = self.orbit_variable(t)
        ctx = self.ctx
        h_of, q_of = (gen.h_of_w, gen.q_of_w) if name == "w" else (gen.h_of_x, gen.q_of_x)
        with self._wp():
            sf = self.sf
            x = ctx.sqrt(1 - v.value) if name == "w" else v.value
            S = 1 + (sf - 1) * x
            h, q = h_of(ctx, v.value, sf), q_of(ctx, v.value, sf)
            us = gen.bagnold_u(ctx, 0, h)
            # sensitivities to the orbit variable, for the error estimate
            dS = (sf - 1) * (v.error if name == "x" else v.error / (2 * max(x, ctx.mpf(1) / 2)))
            rel = rounding(ctx)
            shifted = v.value + v.error if name == "w" else max(v.value - v.error, ctx.mpf(0))
            dh = abs(h) * rel + abs(h_of(ctx, shifted, sf) - h)
            dq = abs(q) * rel + abs(q_of(ctx, shifted, sf) - q)
            return State(
                t=ctx.mpf(t), stage="entrainment",
                S=Estimate(S, dS + abs(S) * rel), q=Estimate(q, dq), h=Estimate(h, dh),
                gamma_b=Estimate(ctx.sqrt(h), dh), u_s=Estimate(us, 3 * dh))
