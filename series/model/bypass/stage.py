"""The bypass stage, paper §3.2: from t_e* to the first zero t_d* of γ*, and the state there.

From the end of entrainment the layer keeps h* = h_e* while S*, u* relax by the modal
series (3.22)-(3.28) (:mod:`series.model.bypass.modal` evaluates it).  The stage ends at the first
zero of the basal shear rate, t_d* = t_e* + τ_d (3.29)-(3.30), certified by the scan
of :mod:`series.model.bypass.onset` (``variant="exact"``) or by the paper's two-term shortcut
(``variant="paper"``, :mod:`series.model.bypass.paper`).  At t_d* it hands S_d*, q_d* and the shape
factors φ, ψ (3.35) of u_d* to detrainment, each with its error estimate.
"""

import math
from functools import cached_property

from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate, closed_form
from slump.series.model.bypass import onset as onset_search
from slump.series.model.bypass import paper
from slump.series.model.bypass.modal import MODES_MAX_MPMATH, Evaluators, modes_used
from slump.series.model.bypass.shape import (
    shape_estimates,
    shape_factors,
    shape_from_sums,
    shape_rates,
)
from slump.series.model.bypass.sums import Series
from slump.series.model.bypass.transform import Transform
from slump.series.model.state import State
from slump.symbolic import generated as gen

#: bypass times below which a state is the initial state (3.21) with a drift error.
BYPASS_START = "1e-12"
#: digits of the certified scan for the first zero of γ* (its bounds need few).
SCAN_DPS = 20
#: the scan starts at τ_0 = 10^-3 (the tail there must be below τ_0 h_e*^{1/2}).
SCAN_START = "1e-3"


class Bypass:
    """The bypass stage of one avalanche (lazy: the roots are found when first needed).

    Parameters: the exact S_f* ``sf``, the ``accuracy`` and private ``ctx``, the
    :class:`~series.model.regime.Regime`, the :class:`~series.model.entrainment.Entrainment` stage
    it starts from, the ``variant`` ("exact" or "paper") and the record ``ran``.
    """

    def __init__(self, sf, accuracy, ctx, regime, entrainment, variant, ran):
        self.accuracy, self.ctx, self.regime, self.variant = accuracy, ctx, regime, variant
        self.entrainment, self._ran = entrainment, ran
        self.evaluators = Evaluators(sf, entrainment, accuracy, ctx, regime, ran)

    def _wp(self):
        return self.ctx.workdps(self.accuracy.working_dps)

    def computed(self, name):
        """Whether the quantity ``name`` ("onset", "td", "Sd", "qd", "shape") has been
        computed (asking would not run the stage)."""
        return name in vars(self)  # where functools.cached_property keeps what it computed

    def _onset_wp(self, tau):
        """The working digits plus those τ has before the point: the sums at t_d* take
        exponentials of λτ, whose rounding grows with τ (near S_c, τ_d ~ π/β is large:
        1.5e15 with S_c given to 30 digits)."""
        extra = math.ceil(math.log10(tau)) if tau > 1 else 0
        return self.ctx.workdps(self.accuracy.working_dps + extra)

    # --- the onset of detrainment ------------------------------------------------------
    @cached_property
    def onset(self):
        """The certified first zero τ_d of γ* (an :class:`~series.model.bypass.onset.Onset`; its
        ``tau``
        is None when γ* > 0 for all τ > 0).  A zero must exist exactly when the regime is
        underdamped; CheckFailed when the computation says otherwise."""
        if "bypass" not in self._ran:
            self._ran.append("bypass")
        found = self._paper_onset() if self.variant == "paper" else self._exact_onset()
        if (found.tau is None) != (self.regime.name == "overdamped"):
            raise CheckFailed(f"the {self.regime.name} regime with "
                              f"{'no' if found.tau is None else 'a'} zero of γ*: S_f* is "
                              "too close to critical damping for these digits; raise dps")
        return found

    def _paper_onset(self):
        with self.ctx.workdps(self.accuracy.working_dps):
            return paper.paper_onset(self.evaluators, self.accuracy, self.regime.name)

    def _exact_onset(self):
        ev, ctx = self.evaluators, self.ctx
        # the confluent pair's δ² must be resolved to its sign: scan at full precision
        scan_dps = (SCAN_DPS if not ev.float64 and not self.regime.confluent else None)
        with ctx.workdps(scan_dps or self.accuracy.working_dps):
            h = self.entrainment.he.value
            tau0 = ctx.mpf(SCAN_START)
            values = ev.at(tau0, tau0 * ctx.sqrt(h), scan_dps)
            if isinstance(values, Transform):  # brittle slope: certify [0, τ_1] first
                scan_series = ev.series_of(MODES_MAX_MPMATH, scan_dps)
                start = onset_search.initial_segment(values, tau0)
            else:
                scan_series, start, values = values, tau0, None
            bracket, points = onset_search.scan(scan_series, start,
                                                onset_search.scan_limit(scan_series), values)
        if bracket is None:
            return onset_search.Onset(None, points, scan_series.modes.N)
        with self._onset_wp(bracket[1]):
            s = ev.at(bracket[0], ev.tol())
            tau = onset_search.refine(s, tuple(ctx.mpf(b) for b in bracket),
                                      self.accuracy.working_dps)
        return onset_search.Onset(tau, points, modes_used(s))

    @property
    def detrains(self):
        """Whether γ* has a first zero (the stage ends and detrainment follows)."""
        return self.onset.tau is not None

    @cached_property
    def at_onset(self):
        """What S_d*, q_d*, φ, ψ and u_d* are sampled from at t_d*: the converged series or
        the Laplace inversion (exact variant), the two-term series (paper variant)."""
        if self.variant == "paper":
            return Series(self.evaluators.modes(paper.PAPER_MODES), truncated=True)
        with self._onset_wp(self.onset.tau.value):
            return self.evaluators.at(self.onset.tau.value, self.evaluators.tol())

    def _sampled(self, kind):
        """S or q at t_d*, its error widened by the rate times the error of τ_d."""
        s, tau = self.at_onset, self.onset.tau
        with self._onset_wp(tau.value):
            est = s.estimate(kind, tau.value)
            rate = abs(s.value(kind, tau.value, derivative=1))
            return Estimate(est.value, est.error + rate * tau.error)

    @cached_property
    def td(self):
        """t_d* = t_e* + τ_d (3.29)-(3.30)."""
        te, tau = self.entrainment.te, self.onset.tau
        with self._wp():
            td = te.value + tau.value
            return Estimate(td, te.error + tau.error + self.ctx.eps * abs(td))

    @cached_property
    def Sd(self):
        """S_d* = S*(t_d*)."""
        return self._sampled("S")

    @cached_property
    def qd(self):
        """q_d* = q*(t_d*)."""
        return self._sampled("q")

    @cached_property
    def shape(self):
        """(φ, ψ) (3.35) of u_d*, with errors from more modes, from the error of t_d*
        (times the rates dφ/dτ, dψ/dτ) and from those of the coefficients."""
        s, tau = self.at_onset, self.onset.tau
        with self._onset_wp(tau.value):
            if isinstance(s, Transform):
                return self._transform_shape(s, tau)
            base = shape_estimates(s, tau.value)
            more = shape_factors(self._more_modes(s), tau.value)
            rates = shape_rates(s, tau.value)
            coeff = 4 * self._amplitude_error(s, tau.value)
            out = []
            for k in ("phi", "psi"):
                b = getattr(base, k)
                out.append(Estimate(b.value, abs(getattr(more, k) - b.value) + b.error
                                    + abs(getattr(rates, k)) * tau.error
                                    + closed_form(b.value, self.ctx).error
                                    + coeff * abs(b.value)))
            return tuple(out)

    def _onset_shift(self, tau):
        """The shift of t_d* whose effect, scaled by τ_d's error, bounds that error's effect."""
        return max(tau.error, abs(tau.value) * self.ctx.mpf(10) ** (-self.accuracy.dps // 2))

    def _transform_shape(self, transform, tau):
        """φ, ψ from the Laplace-domain sums, plus the effect of the onset's error."""
        base = shape_from_sums(self.ctx, transform.h, *transform.sums(tau.value))
        step = self._onset_shift(tau)
        shifted = shape_from_sums(self.ctx, transform.h, *transform.sums(tau.value + step))
        return tuple(Estimate(b.value, b.error + abs(m.value - b.value) * tau.error / step)
                     for b, m in zip((base.phi, base.psi), (shifted.phi, shifted.psi)))

    def _amplitude_error(self, s, tau):
        """Relative error of the modal amplitudes c_n = C_n e^{-λ_n τ}, weighted by |c_n|.

        φ and ψ are ratios of quadratic forms in the c_n, so their relative error is
        at most about twice this per form (the caller multiplies by 4).
        """
        m, ctx = s.modes, self.ctx
        amps = [abs(C * ctx.exp(-lam * tau)) for lam, C in zip(m.lam, m.C)]
        errs = [a * (eC / abs(C) + eL * tau) for a, C, eC, eL
                in zip(amps, m.C, m.C_error, m.lam_error)]
        return sum(errs) / sum(amps)

    def _more_modes(self, s):
        """The same series with four more modes (the truncation check of φ, ψ)."""
        if s.truncated:
            return s
        return self.evaluators.series_of(s.modes.N + 4 + (2 if s.pair else 0))

    # --- states ------------------------------------------------------------------------
    def state_at(self, t):
        """The state at t* in [t_e*, t_d*] from the series; within BYPASS_START of t_e* the
        initial state (3.21) instead (the series converges there only like λ_n^{-2}), with
        the drift over that interval, bounded by the rates at t_e*, as its error."""
        ctx, te = self.ctx, self.entrainment.te
        with self._wp():
            t = ctx.mpf(t)
            tau = t - te.value
            if tau <= ctx.mpf(BYPASS_START) * (1 + te.value):
                return self._initial_state(t, tau)
            tol = self.evaluators.tol()
            s = self.evaluators.at(tau, tol, best_effort=True)
            values = {k: s.estimate(k, tau) for k in ("S", "q", "gamma")}
            us = s.profile(0, tau)
            return State(t=t, stage="bypass", S=values["S"], q=values["q"],
                         h=self.entrainment.he, gamma_b=values["gamma"],
                         u_s=Estimate(us, values["q"].error * 10 + tol))

    def _initial_state(self, t, tau):
        """The state at t_e*: S* = 1, h* = h_e*, γ* = h_e*^{1/2}, Bagnold profile (3.21)."""
        start = self.entrainment.state_at(self.entrainment.te.value)
        drift = tau * (8 * start.q.value + 1)  # |dS*/dt*| = 8 q*, |du*/dt*| ≤ |S*| + ...
        widen = lambda est: est.with_error(drift)  # noqa: E731
        return State(t=t, stage="bypass", S=widen(start.S), q=widen(start.q), h=start.h,
                     gamma_b=widen(start.gamma_b), u_s=widen(start.u_s))

    def profile(self, etas, t):
        """u*(η, t*) at the depths ``etas`` for t* in the bypass stage (3.23)."""
        ctx = self.ctx
        with self._wp():
            tau = ctx.mpf(t) - self.entrainment.te.value
            if not tau > 0:
                h = self.entrainment.he.value
                return [gen.u0(ctx, ctx.mpf(e), h) for e in etas]
            s = self.evaluators.at(tau, self.evaluators.tol(), best_effort=True)
            return [s.profile(ctx.mpf(e), tau) for e in etas]

    def onset_profile(self, etas):
        """u_d*(η) at t_d* from the evaluator of the onset (the detrainment profile shape)."""
        s, tau = self.at_onset, self.onset.tau.value
        with self._onset_wp(tau):
            return [s.profile(self.ctx.mpf(e), tau) for e in etas]

