"""The detrainment stage, paper §3.3: from t_d* to arrest at t_a*, S_a*.

The layer thins with the self-similar profile (3.31) of u_d* frozen, its depth-averaged
velocity and thickness following (3.32), (3.36), (3.37) from the start (3.38) that the
bypass stage hands over (t_d*, S_d*, h_e*, ū_d* = q_d*/h_e*, φ, ψ); the integration to
arrest is :func:`series.model.detrainment.arrest.integrate`.
"""

from functools import cached_property

from slump.eigen.estimate import closed_form
from slump.series.model.detrainment import arrest as detrainment
from slump.series.model.state import State


class Detrainment:
    """The detrainment stage after a :class:`~series.model.bypass.stage.Bypass` stage that
    detrains (lazy: integrated on first use; ``ran`` gets "detrainment")."""

    def __init__(self, bypass, accuracy, ctx, ran):
        self.bypass, self.accuracy, self.ctx, self._ran = bypass, accuracy, ctx, ran

    def computed(self):
        """Whether the arrest has been integrated (asking for t_a*, S_a* would not run it)."""
        return "arrest" in vars(self)  # where functools.cached_property keeps it

    @cached_property
    def start(self):
        """The initial conditions (3.38) with their errors."""
        b = self.bypass
        he = b.entrainment.he
        with self.ctx.workdps(self.accuracy.working_dps):
            return detrainment.DetrainmentStart(td=b.td, Sd=b.Sd, he=he, ubd=b.qd / he,
                                                phi=b.shape[0], psi=b.shape[1])

    @cached_property
    def arrest(self):
        """The :class:`~series.model.detrainment.arrest.Arrest`: t_a*, S_a* with input errors
        propagated."""
        start = self.start
        self._ran.append("detrainment")
        return detrainment.integrate(start, self.accuracy, self.ctx)

    ta = property(lambda self: self.arrest.ta, doc="t_a*: arrest time")
    Sa = property(lambda self: self.arrest.Sa, doc="S_a*: arrest slope")

    def state_at(self, t):
        """The state at t* in (t_d*, t_a*): S*, h*, ū* from the arrest run, γ* = 0 and the
        surface velocity of the frozen profile u_d*(0) ū*/ū_d*."""
        S, h, ub = self.arrest.state_at(t)
        b, ctx = self.bypass, self.ctx
        with ctx.workdps(self.accuracy.working_dps):
            u_top = b.onset_profile([0])[0] / (b.qd.value / b.entrainment.he.value)
            return State(t=ctx.mpf(t), stage="detrainment", S=S, q=h * ub, h=h,
                         gamma_b=closed_form(ctx.mpf(0), ctx), u_s=ub * u_top)

    def profile(self, etas, u_surface):
        """u*(η, t*) = u_d*(η) u*(0, t*)/u_d*(0) (3.31), given the surface velocity."""
        shape = self.bypass.onset_profile([0, *etas])
        with self.ctx.workdps(self.accuracy.working_dps):
            ratio = u_surface / shape[0]
            return [u * ratio for u in shape[1:]]
