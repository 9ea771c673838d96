"""One avalanche from failure to arrest (paper §3), as a lazy facade over its stages.

An :class:`Avalanche` reads S_f* exactly once (every digit given), decides the
accuracy once (one :class:`~slump.eigen.accuracy.Accuracy` and its private context)
and builds the stages of §3 once from them:

* §3.1 entrainment (:class:`~series.model.entrainment.Entrainment`): closed forms, t ≤ t_e*;
* §3.2 bypass (:class:`~series.model.bypass.stage.Bypass`): the modal series until the first
  zero t_d* of γ*, or for ever when overdamped (:mod:`series.model.regime`);
* §3.3 detrainment (:class:`~series.model.detrainment.stage.Detrainment`): to arrest at t_a*.

Nothing is computed at construction: each stage runs the first time one of its
quantities is asked for, and :attr:`Avalanche.ran` lists what has run.  Reading a
quantity never changes an input, so the order of the questions does not matter.
``variant="exact"`` (default) takes t_d* as the first zero of the full-series γ*;
``variant="paper"`` reproduces the shortcuts the paper's Table 2 used
(:mod:`series.model.bypass.paper`).

Accuracy is asked for as ``dps`` (decimal digits, mpmath backend) or as a relative
tolerance ``rtol`` (:meth:`Accuracy.of`: float64 for rtol ≥ 1e-12 when S_f* - 1 survives
rounding to float64, mpmath otherwise).  :func:`solve` checks the achieved errors
against ``rtol`` and escalates to the next accuracy when they miss it.
"""

import math

import numpy as np
from slump.eigen.accuracy import DPS_MIN, Accuracy, check_rtol
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.estimate import Estimate
from slump.eigen.float64 import FLOAT64
from slump.eigen.inputs import read_real
from slump.eigen.validate import check_excess
from slump.series.model.bypass.stage import Bypass
from slump.series.model.detrainment.stage import Detrainment
from slump.series.model.entrainment import Entrainment
from slump.series.model.regime import Regime
from slump.series.model.samples import ProfileSample, Samples
from slump.series.model.state import State
from slump.series.model.text_table import table_text
from slump.symbolic import generated as gen

VARIANTS = ("exact", "paper")
QUANTITIES = ("he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")


#: largest S_f* the float64 backend is trusted with: on brittle slopes its estimates of
#: φ, ψ fall short (true/claimed 0.85 at S_f* = 25, 1.5 at 33, 7.6 at 120; tests of the
#: float64 grid in tests/test_float64_grid.py).
FLOAT64_SF_MAX = 25


def choose_accuracy(exact, dps=None, rtol=None):
    """:meth:`Accuracy.of` ``(dps, rtol)``, on the mpmath backend when S_f* - 1 of the exact
    S_f* would not survive rounding to float64 to rtol/10 (weak avalanches S_f* → 1+) and
    above :data:`FLOAT64_SF_MAX` (brittle slopes)."""
    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    if accuracy.backend == "float64":
        excess = float(exact.at(FLOAT64.dps) - 1)
        weak = 0 < excess and FLOAT64.eps / excess > accuracy.rtol / 10
        if weak or exact.compare(FLOAT64_SF_MAX) > 0:
            return accuracy.on_mpmath()
    return accuracy


class Avalanche:
    """The semi-analytic solution of paper §3 for one failure slope S_f*.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf or float
        S_f*, read exactly (:func:`slump.eigen.inputs.read_real`).
    dps, rtol : optional
        Digits or relative tolerance (not both; default 20 digits).
    variant : {"exact", "paper"}
        The variant (see the module docstring).
    """

    def __init__(self, sf, dps=None, variant="exact", rtol=None):
        if variant not in VARIANTS:
            raise InputError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")
        self.exact = read_real(sf, "S_f*")
        check_excess(self.exact)  # the bypass stage finds roots: S_f* - 1 ≥ 1e-300
        self.accuracy = choose_accuracy(self.exact, dps, rtol)
        self.ctx = self.accuracy.context()
        #: S_f* with all the digits given on top of the working precision (an mpf).
        self.sf = self.exact.at(self.accuracy.working_dps)
        self.variant = variant
        self.ran = []
        self._regime = Regime(self.exact, self.accuracy, self.ran)
        self.entrainment = self.bypass = self.detrainment = None
        if self.exact.compare(1) > 0:
            stage_sf = float(self.sf) if self.backend == "float64" else self.sf
            self.entrainment = Entrainment(stage_sf, self.accuracy, self.ctx, self.ran)
            self.bypass = Bypass(self.exact, self.accuracy, self.ctx, self._regime,
                                 self.entrainment, variant, self.ran)
            self.detrainment = Detrainment(self.bypass, self.accuracy, self.ctx, self.ran)

    # --- what was asked for --------------------------------------------------------------
    backend = property(lambda self: self.accuracy.backend,
                       doc='"float64" or "mpmath": what computes the numbers.')
    dps = property(lambda self: self.accuracy.dps, doc="digits asked for")
    rtol = property(lambda self: self.accuracy.rtol, doc="relative tolerance asked for")

    @property
    def regime(self):
        """"none" (S_f* ≤ 1), "overdamped" (S_f* ≤ S_c) or "underdamped" (S_f* > S_c),
        decided on the exact S_f* (:mod:`series.model.regime`)."""
        return self._regime.name

    @property
    def confluent(self):
        """Whether λ_1, λ_2 are summed in confluent form (|S_f* - S_c| ≤ 1e-3)."""
        return self.regime != "none" and self._regime.confluent

    # --- §3.1 entrainment -------------------------------------------------------------
    def _entrained(self, name):
        return None if self.entrainment is None else getattr(self.entrainment, name)

    he = property(lambda self: self._entrained("he"), doc="h_e* (3.7)")
    te = property(lambda self: self._entrained("te"), doc="t_e* (3.16)")
    qe = property(lambda self: self._entrained("qe"), doc="q_e* (3.9)")

    # --- §3.2 bypass ------------------------------------------------------------------
    @property
    def onset(self):
        """The :class:`~series.model.bypass.onset.Onset` of detrainment (None with no avalanche)."""
        return None if self.bypass is None else self.bypass.onset

    @property
    def detrains(self):
        """Whether the avalanche reaches detrainment (γ* has a first zero)."""
        return self.bypass is not None and self.bypass.detrains

    def _at_onset(self, name):
        return getattr(self.bypass, name) if self.detrains else None

    td = property(lambda self: self._at_onset("td"), doc="t_d* = t_e* + τ_d (3.29)")
    Sd = property(lambda self: self._at_onset("Sd"), doc="S_d* = S*(t_d*)")
    qd = property(lambda self: self._at_onset("qd"), doc="q_d* = q*(t_d*)")
    phi = property(lambda self: self.bypass.shape[0] if self.detrains else None,
                   doc="φ (3.35a) of u_d*")
    psi = property(lambda self: self.bypass.shape[1] if self.detrains else None,
                   doc="ψ (3.35b) of u_d*")

    # --- §3.3 detrainment -------------------------------------------------------------
    @property
    def ta(self):
        """t_a*: finite when underdamped, ∞ when overdamped, None with no avalanche."""
        if self.bypass is None:
            return None
        return self.detrainment.ta if self.detrains else Estimate(self.ctx.inf, 0)

    @property
    def Sa(self):
        """S_a*: the arrest slope (0 in the overdamped limit t → ∞)."""
        if self.bypass is None:
            return None
        return self.detrainment.Sa if self.detrains else Estimate(self.ctx.mpf(0), 0)

    def errors(self):
        """Relative error estimate of every computed scalar (None where not defined).

        The ratio is formed in mpmath, so a value far below the doubles' range (S_a*
        ~ 1e-685 just above S_c) keeps its relative error; a zero value has relative
        error 0 when exact and ``inf`` otherwise.
        """
        out = {}
        for k in QUANTITIES:
            est = getattr(self, k)
            if est is None or est.value == self.ctx.inf:
                out[k] = None
            elif est.value == 0:
                out[k] = 0.0 if est.error == 0 else math.inf
            else:
                out[k] = float(est.error / abs(est.value))
        return out

    # --- states -------------------------------------------------------------------------
    def _time(self, t):
        with self.ctx.workdps(self.accuracy.working_dps):
            t = self.ctx.mpf(t)
        if t < 0:
            raise InputError(f"t* must be ≥ 0 (time since failure), got {self.ctx.nstr(t, 8)}")
        return t

    def stage_at(self, t):
        """Which stage holds at time t* ≥ 0 (compared at the working precision)."""
        t = self._time(t)
        if self.bypass is None:
            return "rest"
        if t <= self.te.value:
            return "entrainment"
        if not self.detrains or t <= self.td.value:
            return "bypass"
        return "detrainment" if t < self.ta.value else "rest"

    def state_at(self, t):
        """The :class:`~series.model.state.State` at time t* ≥ 0."""
        stage, t = self.stage_at(t), self._time(t)
        if stage == "entrainment":
            return self.entrainment.state_at(t)
        if stage == "bypass":
            return self.bypass.state_at(t)
        if stage == "detrainment":
            return self.detrainment.state_at(t)
        zero = Estimate(self.ctx.mpf(0), self.ctx.mpf(0))
        S = self.Sa if self.detrains else Estimate(self.sf, 0)
        return State(t=t, stage="rest", S=S, q=zero, h=zero, gamma=zero, u_surface=zero)

    def sample(self, times):
        """The states at an array of times t* (arrays in, arrays out).

        Returns
        -------
        Samples
            ``t``, ``stage`` and, each with an ``*_error`` array, ``S``, ``q``, ``h``,
            ``gamma`` (basal shear rate γ*) and ``u_surface`` as float64 arrays;
            ``states`` keeps the full-precision :class:`~slump.series.model.state.State` objects.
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
        state, ctx = self.state_at(t), self.ctx
        err = [state.u_surface.error for _ in etas]
        if state.stage == "entrainment":
            with ctx.workdps(self.accuracy.working_dps):
                h = state.h.value
                u = [gen.bagnold_u(ctx, ctx.mpf(e), h) for e in etas]
                err = [3 * state.h.error * ctx.sqrt(h) for _ in etas]
        elif state.stage == "bypass":
            u = self.bypass.profile(etas, t)
        elif state.stage == "detrainment":
            u = self.detrainment.profile(etas, state.u_surface.value)
        else:
            u = [0 for _ in etas]
        return ProfileSample(t=float(t), stage=state.stage, eta=np.array(etas),
                             u=np.array([float(v) for v in u]),
                             u_error=np.array([float(e) for e in err]))

    def __repr__(self):
        """The quantities computed so far (asking for the others would run their stages)."""
        rows = [[k, _shown(getattr(self, k)) if self._computed(k) else "(not computed)"]
                for k in QUANTITIES]
        head = (f"Avalanche(S_f*={self.exact}, {self.backend}, dps={self.dps}, "
                f"variant={self.variant!r}, regime={self.regime!r})")
        return head + "\n" + table_text(rows, ["quantity", "value ± error"])

    def _computed(self, name):
        """Whether ``name`` is available without running a stage that has not run."""
        if self.bypass is None or name in ("he", "te", "qe"):
            return True
        if "onset" not in self.bypass.__dict__:
            return False
        if not self.detrains:
            return True
        if name in ("ta", "Sa"):
            return "arrest" in self.detrainment.__dict__
        return {"phi": "shape", "psi": "shape"}.get(name, name) in self.bypass.__dict__


def _shown(est):
    if est is None:
        return "-"
    return "inf" if est.value == float("inf") else str(est)


def solve(sf, rtol, variant="exact"):
    """The cheapest :class:`Avalanche` whose achieved relative errors meet ``rtol``.

    Tries the accuracy ``rtol`` selects; if any reported quantity's relative error
    estimate exceeds ``rtol`` (or a check fails) it retries on the mpmath backend with
    3, then 8, then 14 more digits than rtol asks for, and raises CheckFailed if all
    miss.
    """
    rtol = check_rtol(rtol)
    digits = math.ceil(-math.log10(rtol))
    attempts = [dict(rtol=rtol)] + [dict(dps=max(DPS_MIN, digits + extra)) for extra in (3, 8, 14)]
    failures = []
    for kwargs in attempts:
        av = Avalanche(sf, variant=variant, **kwargs)
        try:
            achieved = [e for e in av.errors().values() if e is not None]
        except CheckFailed as exc:  # e.g. the float64 backend inside the confluent window
            failures.append(f"{av.backend}: {exc}")
            continue
        if all(e <= rtol for e in achieved):
            return av
        failures.append(f"{av.backend}: best relative error {max(achieved):.2e}")
    raise CheckFailed(f"could not meet rtol = {rtol:g} ({'; '.join(failures)})")
