"""One avalanche from failure to arrest, as a lazy solution object per S_f*.

Nothing is computed at construction: each stage runs the first time one of its
quantities is asked for, and :attr:`Avalanche.ran` lists what has run (the
entrainment closed forms never trigger the root finder; t_d* never triggers the
integrator).  ``mode="exact"`` (default) takes t_d* as the first zero of the
full-series basal shear rate with as many modes as the requested accuracy
needs; ``mode="paper"`` reproduces the shortcuts the paper's Table 2 used (see
:mod:`series.paper`).

Accuracy is asked for either as ``dps`` (decimal digits, mpmath path) or as a
relative tolerance ``rtol``: for ``rtol ≥ 1e-12`` the float64 path (NumPy/SciPy on
the same generated expressions) is used, below it the mpmath path with
``dps = ceil(-log10 rtol) + 3``.  :func:`solve` checks the achieved errors
against ``rtol`` and escalates to the next path when they miss it.
"""

import math
from functools import cached_property, lru_cache

import mpmath
import numpy as np
from slump.eigen import find_roots
from slump.eigen.critical import find_critical
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.estimate import Estimate as Ball
from slump.eigen.float64 import FLOAT64
from slump.eigen.pair import build_pair
from slump.eigen.projection import project
from slump.eigen.validate import DPS_MIN, check_dps, check_rtol, check_sf
from slump.symbolic import generated as gen

from . import onset as onset_search
from .bypass import Series
from .detrainment import DetrainmentStart, integrate
from .entrainment import Entrainment
from .estimate import Estimate, exact
from .samples import ProfileSample, Samples
from .shape import shape_factors, shape_from_sums
from .state import State
from .text_table import table_text
from .transform import Transform

GUARD = 10
MODES_START, MODES_MAX = 8, 256
#: largest modal series the mpmath path sums (roots cost ~N dps² each); where more
#: modes would be needed the Laplace-domain inversion (series.transform) is used.
MODES_MAX_MPMATH = 64
#: |S_f* - S_c| below which the pair is summed in confluent form (C_1,2 ~ |S_f* - S_c|^{-1/2}).
PAIR_WINDOW = mpmath.mpf("1e-3")
#: bypass times below which a state is the initial state (3.21) with a drift error.
BYPASS_START = mpmath.mpf("1e-12")
#: S_f,crit* to 5 digits, only to decide whether to look for the exact value.
SF_CRIT_APPROX = 1.4976
SCAN_DPS = 20
MODES = ("exact", "paper")
#: smallest rtol the float64 path is trusted with.
FLOAT64_RTOL = 1e-12
DEFAULT_DPS = 20

QUANTITIES = ("he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")


def _float64_resolves(sf, rtol):
    """Whether S_f* - 1 survives rounding S_f* to float64 to rtol/10 (weak avalanches
    S_f* → 1+ go to the mpmath path)."""
    try:
        excess = float(mpmath.mpmathify(sf) - 1)
    except (TypeError, ValueError):
        return True  # the constructor's own check reports the bad input
    return excess <= 0 or FLOAT64.eps / excess <= float(rtol) / 10


@lru_cache(maxsize=8)
def critical_point(dps):
    """S_c and λ_c at ``dps`` digits (cached: it depends on nothing else)."""
    return find_critical(dps)


class Avalanche:
    """The semi-analytic solution of paper §3 for one failure slope S_f*."""

    def __init__(self, sf, dps=None, mode="exact", rtol=None):
        if mode not in MODES:
            raise InputError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        if dps is not None and rtol is not None:
            raise InputError("give either dps or rtol, not both")
        self.rtol = None if rtol is None else check_rtol(rtol)
        if self.rtol is not None and self.rtol >= FLOAT64_RTOL and _float64_resolves(sf, rtol):
            self.path, self.ctx, self.dps = "float64", FLOAT64, FLOAT64.dps
        else:
            digits = DEFAULT_DPS if dps is None else dps
            if self.rtol is not None:
                digits = math.ceil(-math.log10(self.rtol)) + 3
            self.path, self.ctx, self.dps = "mpmath", mpmath.mp, check_dps(digits)
        self.mode = mode
        self.sf = check_sf(sf, self.dps)
        self._sf_input = sf
        self.ran = []
        self._rootsets = {}
        self._projections = {}
        self._pairs = {}

    @property
    def backend(self):
        """"float64" or "mpmath": what computes the numbers."""
        return self.path

    @property
    def variant(self):
        """"exact" or "paper" (the shortcuts behind the paper's Table 2)."""
        return self.mode

    @property
    def accuracy(self):
        """The :class:`~slump.eigen.accuracy.Accuracy` this avalanche is computed to."""
        from slump.eigen.accuracy import Accuracy

        return Accuracy(dps=self.dps, rtol=self.rtol, backend=self.path)

    def _mark(self, stage):
        if stage not in self.ran:
            self.ran.append(stage)

    def _wp(self):
        return self.ctx.workdps(self.dps + GUARD)

    def _tol(self):
        """Absolute tolerance for series tails and the like on this path."""
        if self.path == "float64":
            return self.ctx.mpf(self.rtol) * 1e-3
        return mpmath.mpf(10) ** (-(self.dps + GUARD))

    # --- regime and entrainment -------------------------------------------------
    @cached_property
    def regime(self):
        """"none" (S_f* ≤ 1), "overdamped" (all λ_n real: S_f* ≤ S_c) or "underdamped"
        (a complex pair: S_f* > S_c; for S_f* ≳ 400 real diffusion modes lie below it,
        so the order of the roots does not decide)."""
        if self.sf <= 1:
            return "none"
        if self._near_critical():
            return "overdamped" if self.sf <= self._critical().sf_crit else "underdamped"
        return "overdamped" if self.sf < SF_CRIT_APPROX else "underdamped"

    def _critical(self):
        self._mark("critical-point")
        return critical_point(self.dps + 2 * GUARD)

    def _near_critical(self):
        """A float64 look at whether S_f* may lie within PAIR_WINDOW of S_c."""
        return abs(float(self.sf) - SF_CRIT_APPROX) < 2 * PAIR_WINDOW

    @cached_property
    def entrainment(self):
        if self.sf <= 1:
            return None
        self._mark("entrainment")
        return Entrainment(self.sf, self.dps, self.ctx)

    def _closed(self, name):
        return None if self.entrainment is None else getattr(self.entrainment, name)

    he = property(lambda self: self._closed("he"), doc="h_e* (3.7)")
    te = property(lambda self: self._closed("te"), doc="t_e* (3.16)")
    qe = property(lambda self: self._closed("qe"), doc="q_e* (3.9)")

    # --- bypass ------------------------------------------------------------------
    @cached_property
    def confluent(self):
        """True when λ_1, λ_2 are summed in confluent form (:mod:`series.pair`):
        within PAIR_WINDOW of S_c, where |λ_1 - λ_2| ≈ 2a|S_f* - S_c|^{1/2} < 0.25 and
        C_1, C_2 would cancel to more than a digit."""
        if self.sf <= 1 or not self._near_critical():
            return False
        if abs(self.sf - self._critical().sf_crit) > PAIR_WINDOW:
            return False
        if self.path == "float64":
            raise CheckFailed("S_f* is within 1e-3 of critical damping, where the float64 "
                              "path has no confluent form; use the mpmath path")
        self._mark("confluent-pair")
        # t_d* ~ π/(a ε^{1/2}) depends on ε = S_f* - S_c, so S_f* is read again with
        # log10(1/ε) more digits: ε keeps the dps + 20 digits S_f* itself was read with
        gap = abs(self.sf - self._critical().sf_crit)
        if gap > 0 and gap < 1:
            self.sf = check_sf(self._sf_input, self.dps + int(mpmath.ceil(-mpmath.log10(gap))))
        return True

    def _find(self, n, dps, exclude_pair):
        self._mark("roots")
        if self.path == "float64":
            return find_roots(self.sf, n, path="float64")
        return find_roots(self.sf, n, dps=dps, exclude_pair=exclude_pair)

    def rootset(self, n, dps=None):
        """The first ``n`` roots (cached; a larger or more precise set serves).

        In confluent form the set holds λ_3 .. λ_n and the pair's disc.
        """
        dps = dps or self.dps + GUARD
        for (m, d), rs in self._rootsets.items():
            if m >= n and d >= dps:
                return rs
        rs = self._find(n, dps, exclude_pair=self.confluent)
        self._rootsets[(n, dps)] = rs
        return rs

    def modes(self, n, dps=None):
        """Projected modes (C_n, C'_n) of the first ``n`` roots (n ≥ 3 in confluent form)."""
        rs = self.rootset(n, dps)
        self._mark("projection")
        if id(rs) not in self._projections:
            self._projections[id(rs)] = project(rs)
        return self._projections[id(rs)].first(n - 2 if rs.pair else n)

    def _pair(self, dps):
        if dps not in self._pairs:
            rs = self.rootset(MODES_START, dps)
            self._pairs[dps] = build_pair(rs.pair, self.sf, dps - GUARD)
        return self._pairs[dps]

    def _series_of(self, n, dps=None):
        """The bypass series with ``n`` modes in all (the pair counting as two)."""
        dps = dps or self.dps + GUARD
        pair = self._pair(dps) if self.confluent else None
        return Series(self.modes(n, dps), pair=pair)

    def series(self, tau, tol, dps=None, best_effort=False, max_modes=MODES_MAX):
        """A truncated bypass series whose tails at ``tau`` (≥ 0) are below ``tol``.

        With ``best_effort`` the ``max_modes`` series is returned when no smaller one meets
        ``tol`` (its estimates then carry the larger tail); otherwise CheckFailed.
        """
        if tau < 0:
            raise InputError(f"bypass time τ = t* - t_e* must be ≥ 0, got {self.ctx.nstr(tau, 5)}")
        n = MODES_START
        while n <= max_modes:
            s = self._series_of(n, dps)
            if all(s.tail(kind, tau) <= tol for kind in ("S", "q", "gamma")):
                return s
            n *= 2
        if best_effort:
            return s
        raise CheckFailed(f"the bypass series needs more than {max_modes} modes at "
                          f"τ = {self.ctx.nstr(tau, 5)}; ask for a later time or fewer digits")

    def bypass_at(self, tau, tol, dps=None, best_effort=False):
        """What evaluates the bypass stage at ``tau``: the modal series when at most
        MODES_MAX_MPMATH modes (MODES_MAX on the float64 path) meet ``tol``, otherwise
        the Laplace-domain inversion (:class:`series.transform.Transform`, mpmath path)."""
        if self.path == "float64":
            return self.series(tau, tol, dps, best_effort)
        if not self._largest_set_fails(tau, tol):
            try:
                return self.series(tau, tol, dps, max_modes=MODES_MAX_MPMATH)
            except CheckFailed:
                pass
        return self._transform(dps)

    def _largest_set_fails(self, tau, tol):
        """True when a MODES_MAX_MPMATH-mode set computed already (at any precision: the
        tails hardly depend on it) has a tail above ``tol`` at ``tau``, so no smaller
        series can serve and no new root sets are worth finding."""
        for n, d in self._rootsets:
            if n >= MODES_MAX_MPMATH:
                s = self._series_of(n, d)
                return any(s.tail(kind, tau) > tol for kind in ("S", "q", "gamma"))
        return False

    def _transform(self, dps=None):
        self._mark("laplace-inversion")
        digits = dps or self.dps + GUARD
        with self.ctx.workdps(digits):
            return Transform(+self.he.value, digits)

    @cached_property
    def onset(self):
        """The certified first zero of γ* (None when γ* > 0 for all t > t_e*)."""
        if self.regime == "none":
            return None
        self._mark("bypass")
        if self.mode == "paper":
            from .paper import paper_onset
            return paper_onset(self)
        ctx = self.ctx
        # the confluent pair's δ² must be resolved to its sign: scan at full precision
        scan_dps = SCAN_DPS if self.path == "mpmath" and not self.confluent else None
        with ctx.workdps(scan_dps or self.dps + GUARD):
            h = self.he.value
            tau0 = ctx.mpf(10) ** -3
            values = self.bypass_at(tau0, tau0 * ctx.sqrt(h), scan_dps)
            if isinstance(values, Transform):  # brittle slope: certify [0, τ_1] first
                scan_series = self._series_of(MODES_MAX_MPMATH, scan_dps)
                start = onset_search.initial_segment(values, tau0)
            else:
                scan_series, start, values = values, tau0, None
            bracket, points = onset_search.scan(scan_series, start,
                                                onset_search.scan_limit(scan_series), values)
        if bracket is None:
            return onset_search.Onset(None, points, scan_series.modes.N)
        with self._wp():
            s = self.bypass_at(bracket[0], self._tol())
            tau = onset_search.refine(s, tuple(ctx.mpf(b) for b in bracket), self.dps)
        return onset_search.Onset(tau, points, _modes_used(s))

    @cached_property
    def _onset_evaluator(self):
        """What S_d*, q_d*, φ, ψ and u_d* are sampled from at t_d*: the converged series or
        the Laplace inversion (exact mode), the two-term series (paper mode)."""
        if self.mode == "paper":
            from .paper import PAPER_MODES
            return Series(self.modes(PAPER_MODES), truncated=True)
        with self._wp():
            return self.bypass_at(self.onset.tau.value, self._tol())

    def _at_onset(self, kind):
        if self.onset is None or self.onset.tau is None:
            return None
        s, tau = self._onset_evaluator, self.onset.tau
        with self._wp():
            est = s.estimate(kind, tau.value)
            rate = abs(s.value(kind, tau.value, derivative=1))
            return Estimate(est.value, est.error + rate * tau.error)

    @property
    def td(self):
        """t_d* = t_e* + τ_d (None without detrainment)."""
        if self.onset is None or self.onset.tau is None:
            return None
        with self._wp():
            return Estimate(self.te.value + self.onset.tau.value,
                            self.te.error + self.onset.tau.error)

    Sd = property(lambda self: self._at_onset("S"), doc="S_d* = S*(t_d*)")
    qd = property(lambda self: self._at_onset("q"), doc="q_d* = q*(t_d*)")

    @cached_property
    def shape(self):
        """φ, ψ (3.35) of u_d*, with errors from a shifted onset and more modes."""
        if self.td is None:
            return None
        s, tau = self._onset_evaluator, self.onset.tau
        if isinstance(s, Transform):
            return self._transform_shape(s, tau)
        with self._wp():
            base = shape_factors(s, tau.value)
            more = shape_factors(self._more_modes(s), tau.value)
            step = self._onset_shift(tau)
            shifted = shape_factors(s, tau.value + step)
            coeff = 4 * self._amplitude_error(s, tau.value)
            errs = [abs(getattr(more, k) - getattr(base, k))
                    + abs(getattr(shifted, k) - getattr(base, k)) * tau.error / step
                    + exact(getattr(base, k), self.ctx, self.dps + GUARD).error
                    + coeff * abs(getattr(base, k))
                    for k in ("phi", "psi")]
        return Estimate(base.phi, errs[0]), Estimate(base.psi, errs[1])

    def _onset_shift(self, tau):
        """The shift of t_d* whose effect, scaled by τ_d's error, bounds that error's effect."""
        return max(tau.error, abs(tau.value) * self.ctx.mpf(10) ** (-self.dps // 2))

    def _transform_shape(self, transform, tau):
        """φ, ψ from the Laplace-domain sums, plus the effect of the onset's error."""
        with self._wp():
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
        return self._series_of(s.modes.N + 4 + (2 if s.pair else 0))

    phi = property(lambda self: self.shape and self.shape[0], doc="φ (3.35a) of u_d*")
    psi = property(lambda self: self.shape and self.shape[1], doc="ψ (3.35b) of u_d*")

    # --- detrainment -------------------------------------------------------------
    @cached_property
    def detrainment(self):
        """(arrest, t_a*, S_a*) or None when the avalanche never detrains; ``arrest`` is the
        :class:`~series.detrainment.Arrest` (input errors propagated by its sensitivities)."""
        if self.td is None:
            return None
        self._mark("detrainment")
        ball = lambda e: Ball(e.value, e.error)  # noqa: E731
        with self._wp():
            start = DetrainmentStart(td=ball(self.td), Sd=ball(self.Sd), he=ball(self.he),
                                     ubd=ball(self.qd) / ball(self.he), phi=ball(self.phi),
                                     psi=ball(self.psi))
        arrest = integrate(start, self.accuracy, self.ctx)
        return arrest, arrest.ta, arrest.Sa

    @property
    def ta(self):
        """t_a*: finite when underdamped, ∞ when overdamped, None with no avalanche."""
        if self.regime == "none":
            return None
        if self.detrainment is None:
            return Estimate(mpmath.inf, 0)
        return self.detrainment[1]

    @property
    def Sa(self):
        """S_a*: the arrest slope (0 in the overdamped limit t → ∞)."""
        if self.regime == "none":
            return None
        if self.detrainment is None:
            return Estimate(self.ctx.mpf(0), self.ctx.mpf(0))
        return self.detrainment[2]

    def errors(self):
        """Relative error estimate of every computed scalar (None where not defined)."""
        out = {}
        for k in QUANTITIES:
            est = getattr(self, k)
            if est is None or est.value == mpmath.inf:
                out[k] = None
            else:
                out[k] = float(est.error / max(abs(est.value), mpmath.mpf(10) ** -300))
        return out

    # --- states ------------------------------------------------------------------
    def stage_at(self, t):
        """Which stage holds at time t* (compared at the working precision)."""
        with self._wp():
            t = self.ctx.mpf(t)
        if self.regime == "none" or t < 0:
            return "rest"
        if t <= self.te.value:
            return "entrainment"
        if self.td is None or t <= self.td.value:
            return "bypass"
        return "detrainment" if t < self.ta.value else "rest"

    def state_at(self, t):
        """The :class:`~series.state.State` at time t*."""
        stage = self.stage_at(t)
        with self._wp():
            t = self.ctx.mpf(t)
            if stage == "entrainment":
                return self.entrainment.state_at(t)
            if stage == "bypass":
                return self._bypass_state(t)
            if stage == "detrainment":
                return self._detrainment_state(t)
            return self._rest_state(t)

    def _bypass_state(self, t):
        """State from the series; within BYPASS_START of t_e* the initial state (3.21) is
        used instead (the series converges there only like λ_n^{-2}), with the drift
        over that interval, bounded by the rates at t_e*, as its error."""
        tau = t - self.te.value
        tol = self._tol()
        if tau <= BYPASS_START * (1 + self.te.value):
            return self._bypass_initial_state(t, tau)
        s = self.bypass_at(tau, tol, best_effort=True)
        values = {k: s.estimate(k, tau) for k in ("S", "q", "gamma")}
        us = s.profile(0, tau)
        return State(t=t, stage="bypass", S=values["S"], q=values["q"], h=self.he,
                     gamma=values["gamma"],
                     u_surface=Estimate(us, values["q"].error * 10 + tol))

    def _bypass_initial_state(self, t, tau):
        """The state at t_e*: S* = 1, h* = h_e*, γ* = h_e*^{1/2}, Bagnold profile (3.21)."""
        start = self.entrainment.state_at(self.te.value)
        drift = tau * (8 * start.q.value + 1)  # |dS*/dt*| = 8 q*, |du*/dt*| ≤ |S*| + ...
        widen = lambda est: Estimate(est.value, est.error + drift)  # noqa: E731
        return State(t=t, stage="bypass", S=widen(start.S), q=widen(start.q), h=start.h,
                     gamma=widen(start.gamma), u_surface=widen(start.u_surface))

    def _detrainment_state(self, t):
        S, h, ub = self.detrainment[0].state_at(t)
        s = self._onset_evaluator
        u_top = s.profile(0, self.onset.tau.value) / (self.qd.value / self.he.value)
        zero = exact(self.ctx.mpf(0), self.ctx, self.dps)
        return State(t=t, stage="detrainment", S=S, q=h * ub, h=h, gamma=zero,
                     u_surface=ub * u_top)

    def sample(self, times):
        """The states at an array of times t* (arrays in, arrays out).

        Returns
        -------
        Samples
            ``t``, ``stage`` and, each with an ``*_error`` array, ``S``, ``q``, ``h``,
            ``gamma`` (basal shear rate γ*) and ``u_surface`` as float64 arrays;
            ``states`` keeps the full-precision :class:`~slump.series.state.State` objects.
        """
        return Samples.of([self.state_at(t) for t in np.atleast_1d(np.asarray(times))])

    def profile(self, eta, t):
        """The velocity profile u*(η, t*) at depths η = y*/h* ∈ [0, 1] (an array).

        Entrainment: the Bagnold profile (3.2); bypass: the modal series (3.23) (or its
        Laplace-domain inversion); detrainment: the self-similar profile (3.31)
        u*(η, t*) = u_d*(η) ū*/ū_d*; at rest 0.  Returns a :class:`ProfileSample`.
        """
        etas = [float(e) for e in np.atleast_1d(np.asarray(eta, dtype=float))]
        if any(not 0 <= e <= 1 for e in etas):
            raise InputError("η must lie in [0, 1]")
        state = self.state_at(t)
        with self._wp():
            ctx = self.ctx
            if state.stage == "entrainment":
                h = state.h.value
                u = [gen.bagnold_u(ctx, ctx.mpf(e), h) for e in etas]
                err = [3 * state.h.error * ctx.sqrt(h) for _ in etas]
            elif state.stage == "bypass":
                tau = ctx.mpf(t) - self.te.value
                s = self.bypass_at(tau, self._tol(), best_effort=True) if tau > 0 else None
                if s is None:
                    u = [gen.u0(ctx, ctx.mpf(e), self.he.value) for e in etas]
                else:
                    u = [s.profile(ctx.mpf(e), tau) for e in etas]
                err = [state.u_surface.error for _ in etas]
            elif state.stage == "detrainment":
                s, tau_d = self._onset_evaluator, self.onset.tau.value
                ratio = state.u_surface.value / s.profile(0, tau_d)
                u = [s.profile(ctx.mpf(e), tau_d) * ratio for e in etas]
                err = [state.u_surface.error for _ in etas]
            else:
                u, err = [ctx.mpf(0) for _ in etas], [ctx.mpf(0) for _ in etas]
        return ProfileSample(t=float(t), stage=state.stage, eta=np.array(etas),
                             u=np.array([float(v) for v in u]),
                             u_error=np.array([float(e) for e in err]))

    def __repr__(self):
        """The quantities computed so far (asking for the others would run their stages)."""
        rows = [[k, _shown(getattr(self, k)) if self._computed(k) else "(not computed)"]
                for k in QUANTITIES]
        head = (f"Avalanche(S_f*={self._sf_input}, {self.path}, dps={self.dps}, "
                f"variant={self.mode!r}, regime={self.regime!r})")
        return head + "\n" + table_text(rows, ["quantity", "value ± error"])

    def _computed(self, name):
        """Whether ``name`` is available without running a stage that has not run."""
        needs = {"td": "onset", "Sd": "_onset_evaluator", "qd": "_onset_evaluator",
                 "phi": "shape", "psi": "shape", "ta": "detrainment", "Sa": "detrainment"}
        return name not in needs or needs[name] in self.__dict__

    def _rest_state(self, t):
        zero = Estimate(self.ctx.mpf(0), self.ctx.mpf(0))
        S = self.Sa if self.regime == "underdamped" else Estimate(self.sf, 0)
        return State(t=t, stage="rest", S=S, q=zero, h=zero, gamma=zero, u_surface=zero)


def _shown(est):
    return "-" if est is None else str(est)


def _modes_used(evaluator):
    """Modes summed by a bypass evaluator (None for the Laplace-domain inversion)."""
    return None if isinstance(evaluator, Transform) else evaluator.modes.N


def solve(sf, rtol, mode="exact"):
    """The cheapest :class:`Avalanche` whose achieved relative errors meet ``rtol``.

    Tries the path ``rtol`` selects; if any reported quantity's relative error
    estimate exceeds ``rtol`` (or a check fails) it retries on the mpmath path with
    3, then 8, then 14 more digits than rtol asks for, and raises CheckFailed if all
    miss.
    """
    rtol = check_rtol(rtol)
    digits = math.ceil(-math.log10(rtol))
    attempts = [dict(rtol=rtol)] + [dict(dps=max(DPS_MIN, digits + extra)) for extra in (3, 8, 14)]
    failures = []
    for kwargs in attempts:
        av = Avalanche(sf, mode=mode, **kwargs)
        try:
            achieved = [e for e in av.errors().values() if e is not None]
        except CheckFailed as exc:  # e.g. the float64 path inside the confluent window
            failures.append(f"{av.path}: {exc}")
            continue
        if all(e <= rtol for e in achieved):
            return av
        failures.append(f"{av.path}: best relative error {max(achieved):.2e}")
    raise CheckFailed(f"could not meet rtol = {rtol:g} ({'; '.join(failures)})")
