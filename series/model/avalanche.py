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
from slump.series.quantities import frames, names
from slump.symbolic import generated as gen

VARIANTS = ("exact", "paper")
QUANTITIES = names.MILESTONES
#: largest time t* accepted (time since failure; the command line's limit too).
TIME_MAX = 10**7
#: what the samples and profiles of a certified avalanche are.
CERTIFIED_SAMPLES = ("estimates: states at given times are not certified (the milestones "
                     "are)")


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


def read_time(t, name="t"):
    """A time t* as an ExactReal (numbers of any accepted type, :func:`read_real`) in
    [0, :data:`TIME_MAX`], or InputError."""
    exact = read_real(t, name)
    if exact.sign < 0 or exact.compare(TIME_MAX) > 0:
        raise InputError(f"{name} must lie in [0, {TIME_MAX:.0e}] (time since failure t*), "
                         f"got {exact}")
    return exact


def read_times(times, name="times"):
    """A scalar or 1-D array-like of times as (ExactReals, whether a scalar was given)."""
    if times is None:
        raise InputError(f"{name} must be a number or a 1-D array of numbers, got None")
    try:
        array = np.asarray(times, dtype=object)
    except ValueError as exc:  # a ragged list
        raise InputError(f"{name} must be a number or a 1-D array of numbers ({exc})") from None
    if array.ndim > 1:
        raise InputError(f"{name} must be a number or a 1-D array of numbers, got an array "
                         f"of shape {array.shape}")
    if array.size == 0:
        raise InputError(f"{name} must hold at least one time, got an empty array")
    return [read_time(t, name) for t in np.atleast_1d(array)], array.ndim == 0


def read_depths(eta):
    """Relative depths η = y*/h* as a 1-D float array in [0, 1], or InputError."""
    try:
        etas = np.atleast_1d(np.asarray(eta, dtype=float))
    except (TypeError, ValueError) as exc:
        raise InputError(f"eta must be a number or a 1-D array of numbers in [0, 1] "
                         f"({exc})") from None
    if np.iscomplexobj(np.asarray(eta)) or etas.ndim != 1 or etas.size == 0:
        raise InputError("eta must be a real number or a non-empty 1-D array of numbers in "
                         "[0, 1]")
    if not np.all((etas >= 0) & (etas <= 1)):  # NaN fails both
        raise InputError("eta (η = y*/h*) must lie in [0, 1]")
    return etas


class Avalanche:
    """The semi-analytic solution of paper §3 for one failure slope S_f*.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf, float or NumPy number
        S_f*, read exactly (:func:`slump.eigen.inputs.read_real`).
    dps, rtol : optional
        Digits or relative tolerance (not both; default 20 digits).
    variant : {"exact", "paper"}
        The variant (see the module docstring).
    certificate : optional
        A proof of the milestones (:func:`slump.series.proof.avalanche.certify_avalanche`):
        they are then its balls (``certified`` is True, every error a proven radius, and
        ``basis`` says what each rests on); states, samples and profiles stay estimates.
    asked : Accuracy, optional
        The accuracy the user asked for, whose :attr:`~slump.eigen.accuracy.Accuracy.digits`
        the quantities print (default: the one computed with).
    """

    def __init__(self, sf, dps=None, variant="exact", rtol=None, *, certificate=None,
                 asked=None):
        if variant not in VARIANTS:
            raise InputError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")
        self.exact = read_real(sf, names.SF)
        check_excess(self.exact)  # the bypass stage finds roots: S_f* - 1 ≥ 1e-300
        self.accuracy = choose_accuracy(self.exact, dps, rtol)
        self.asked = asked or self.accuracy
        self.ctx = self.accuracy.context()
        #: S_f* with all the digits given on top of the working precision (an mpf).
        self.sf = self.exact.at(self.accuracy.working_dps)
        self.variant = variant
        self.certificate = certificate
        self.ran = ["certificate"] if certificate is not None else []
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
    digits = property(lambda self: self.asked.digits, doc="significant digits printed")
    certified = property(lambda self: self.certificate is not None,
                         doc="whether the milestones are proven (their errors proven radii)")

    @property
    def basis(self):
        """{quantity: what its proof rests on} (empty when not certified)."""
        return {} if self.certificate is None else dict(self.certificate.basis)

    @property
    def regime(self):
        """"none" (S_f* ≤ 1), "overdamped" (S_f* ≤ S_c) or "underdamped" (S_f* > S_c),
        decided on the exact S_f* (:mod:`series.model.regime`)."""
        if self.certificate is not None:
            return self.certificate.regime
        return self._regime.name

    @property
    def confluent(self):
        """Whether λ_1, λ_2 are summed in confluent form (|S_f* - S_c| ≤ 1e-3)."""
        return self.regime != "none" and self._regime.confluent

    def _quantity(self, name, compute):
        """The milestone ``name``: the certificate's ball, or ``compute()``; printing the
        digits asked for."""
        est = self.certificate.quantities.get(name) if self.certificate else compute()
        return None if est is None else est.asked(self.digits)

    # --- §3.1 entrainment -------------------------------------------------------------
    def _entrained(self, name):
        return self._quantity(name, lambda: None if self.entrainment is None
                              else getattr(self.entrainment, name))

    he = property(lambda self: self._entrained(names.HE), doc="h_e* (3.7)")
    te = property(lambda self: self._entrained(names.TE), doc="t_e* (3.16)")
    qe = property(lambda self: self._entrained(names.QE), doc="q_e* (3.9)")

    # --- §3.2 bypass ------------------------------------------------------------------
    @property
    def onset(self):
        """The :class:`~series.model.bypass.onset.Onset` of detrainment (None with no avalanche)."""
        return None if self.bypass is None else self.bypass.onset

    @property
    def detrains(self):
        """Whether the avalanche reaches detrainment (γ* has a first zero)."""
        if self.certificate is not None:
            return True
        return self.bypass is not None and self.bypass.detrains

    def _at_onset(self, name, pick=None):
        def compute():
            if not self.detrains:
                return None
            return pick(self.bypass.shape) if pick else getattr(self.bypass, name)

        return self._quantity(name, compute)

    td = property(lambda self: self._at_onset(names.TD), doc="t_d* = t_e* + τ_d (3.29)")
    Sd = property(lambda self: self._at_onset(names.SD), doc="S_d* = S*(t_d*)")
    qd = property(lambda self: self._at_onset(names.QD), doc="q_d* = q*(t_d*)")
    phi = property(lambda self: self._at_onset(names.PHI, lambda shape: shape[0]),
                   doc="φ (3.35a) of u_d*")
    psi = property(lambda self: self._at_onset(names.PSI, lambda shape: shape[1]),
                   doc="ψ (3.35b) of u_d*")

    # --- §3.3 detrainment -------------------------------------------------------------
    def _arrest(self, name, overdamped):
        def compute():
            if self.bypass is None:
                return None
            if not self.detrains:
                return Estimate(overdamped, 0)
            return getattr(self.detrainment, name)

        return self._quantity(name, compute)

    ta = property(lambda self: self._arrest(names.TA, self.ctx.inf),
                  doc="t_a*: finite when underdamped, ∞ when overdamped, None with no "
                      "avalanche")
    Sa = property(lambda self: self._arrest(names.SA, self.ctx.mpf(0)),
                  doc="S_a*: the arrest slope (0 in the overdamped limit t → ∞)")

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
    def _time(self, t, name="t"):
        """A time t* (any accepted number, :func:`read_time`) in this avalanche's context."""
        exact = read_time(t, name)
        if self.backend == "float64":
            return float(exact)
        with self.ctx.workdps(self.accuracy.working_dps):
            return self.ctx.mpf(exact.at(self.accuracy.working_dps))

    def _stage(self, t):
        if self.bypass is None:
            return "rest"
        if t <= self.te.value:
            return "entrainment"
        if not self.detrains or t <= self.td.value:
            return "bypass"
        return "detrainment" if t < self.ta.value else "rest"

    def stage_at(self, t):
        """Which stage holds at time t* ≥ 0 (compared at the working precision)."""
        return self._stage(self._time(t))

    def state_at(self, t):
        """The :class:`~series.model.state.State` at time t* ≥ 0 (an estimate, also for a
        certified avalanche)."""
        return self._state(self._time(t)).asked(self.digits)

    def _state(self, t):
        stage = self._stage(t)
        if stage == "entrainment":
            return self.entrainment.state_at(t)
        if stage == "bypass":
            return self.bypass.state_at(t)
        if stage == "detrainment":
            return self.detrainment.state_at(t)
        zero = Estimate(self.ctx.mpf(0), self.ctx.mpf(0))
        S = self.Sa if self.detrains else Estimate(self.sf, 0)
        return State(t=t, stage="rest", S=S, q=zero, h=zero, gamma_b=zero, u_s=zero)

    def _note(self):
        return CERTIFIED_SAMPLES if self.certified else ""

    def sample(self, times):
        """The states at an array of times t* (arrays in, arrays out).

        Parameters
        ----------
        times : number or 1-D array-like
            Times since failure, each in [0, 1e7] (numbers of any accepted type).

        Returns
        -------
        Samples
            ``t``, ``stage`` and, each with a ``<name>_error`` array, ``S``, ``h``, ``q``,
            ``gamma_b`` (basal shear rate γ_b*) and ``u_s`` (surface velocity) as float64
            arrays; ``states`` keeps the full-precision States; ``to_pandas()``,
            ``to_xarray()``.
        """
        exact, _ = read_times(times)
        states = [self._state(self._time(t)).asked(self.digits) for t in exact]
        return Samples.of(states, note=self._note())

    def profile(self, eta, t):
        """The velocity profile u*(η, t*) at depths η = y*/h* ∈ [0, 1] (an array) and a
        time t* (or an array of times: one profile per time).

        Entrainment: the Bagnold profile (3.2); bypass: the modal series (3.23) (or its
        Laplace-domain inversion); detrainment: the self-similar profile (3.31)
        u*(η, t*) = u_d*(η) ū*/ū_d*; at rest 0.  Returns a :class:`ProfileSample`.
        """
        etas = read_depths(eta)
        exact, scalar = read_times(t, "t")
        rows = [self._profile(etas, self._time(x)) for x in exact]
        stage = np.array([r[0] for r in rows])
        u = np.array([r[1] for r in rows])
        err = np.array([r[2] for r in rows])
        times = np.array([float(x) for x in exact])
        if scalar:
            return ProfileSample(t=float(times[0]), stage=str(stage[0]), eta=etas, u=u[0],
                                 u_error=err[0], note=self._note())
        return ProfileSample(t=times, stage=stage, eta=etas, u=u, u_error=err,
                             note=self._note())

    def _profile(self, etas, t):
        """(stage, u, u_error) as float lists at the time ``t`` (a number of the context)."""
        state, ctx = self._state(t), self.ctx
        etas = [float(e) for e in etas]
        err = [state.u_s.error for _ in etas]
        if state.stage == "entrainment":
            with ctx.workdps(self.accuracy.working_dps):
                h = state.h.value
                u = [gen.bagnold_u(ctx, ctx.mpf(e), h) for e in etas]
                err = [3 * state.h.error * ctx.sqrt(h) for _ in etas]
        elif state.stage == "bypass":
            u = self.bypass.profile(etas, t)
        elif state.stage == "detrainment":
            u = self.detrainment.profile(etas, state.u_s.value)
        else:
            u = [0 for _ in etas]
        return state.stage, [float(v) for v in u], [float(e) for e in err]

    # --- as a table ---------------------------------------------------------------------
    def _rows(self):
        """(name, Estimate or None) of every milestone computed so far."""
        return [(k, getattr(self, k)) for k in QUANTITIES if self._computed(k)]

    def to_pandas(self):
        """The milestones as a DataFrame indexed by name: value, error (floats; ∞ for an
        overdamped t_a*), the long name and whether the error is proven (needs pandas)."""
        pd = frames.pandas()
        rows = [(k, e) for k in QUANTITIES if (e := getattr(self, k)) is not None]
        frame = pd.DataFrame({
            "value": [float(e.value) for _, e in rows],
            "error": [float(e.error) for _, e in rows],
            "long_name": [names.QUANTITIES[k].long_name for k, _ in rows],
            names.PROVEN: [self.certified for _ in rows]}, index=[k for k, _ in rows])
        frame.index.name = names.NAME
        return frame

    def to_xarray(self):
        """The milestones as a CF-style Dataset of scalars, each with ``<name>_error``
        (needs xarray)."""
        variables = {}
        for k in QUANTITIES:
            est = getattr(self, k)
            if est is not None:
                variables[k] = ((), float(est.value))
                variables[names.error_of(k)] = ((), float(est.error))
        return frames.dataset({}, variables, sf=self.exact.text, regime=self.regime,
                              variant=self.variant, certified=int(self.certified))

    def __repr__(self):
        """The quantities computed so far (asking for the others would run their stages)."""
        rows = []
        for k in QUANTITIES:
            shown = (_shown(getattr(self, k)) if self._computed(k) else "(not computed)")
            rows.append([k, shown] + ([self.basis.get(k, "")] if self.certified else []))
        header = ["quantity", "value ± error"] + (["proven by"] if self.certified else [])
        head = (f"Avalanche(sf={self.exact}, {self.backend}, dps={self.dps}, "
                f"variant={self.variant!r}, regime={self.regime!r}"
                f"{', certified: every ± is a proven radius' if self.certified else ''})")
        return head + "\n" + table_text(rows, header)

    def _computed(self, name):
        """Whether ``name`` is available without running a stage that has not run."""
        if self.certified or self.bypass is None or name in (names.HE, names.TE, names.QE):
            return True
        if not self.bypass.computed("onset"):
            return False
        if not self.detrains:
            return True
        if name in (names.TA, names.SA):
            return self.detrainment.computed()
        return self.bypass.computed({names.PHI: "shape", names.PSI: "shape"}.get(name, name))


def _shown(est):
    return "-" if est is None else str(est)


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
    failures, asked = [], Accuracy.of(rtol=rtol)
    for kwargs in attempts:
        av = Avalanche(sf, variant=variant, asked=asked, **kwargs)
        try:
            achieved = [e for e in av.errors().values() if e is not None]
        except CheckFailed as exc:  # e.g. the float64 backend inside the confluent window
            failures.append(f"{av.backend}: {exc}")
            continue
        if all(e <= rtol for e in achieved):
            return av
        failures.append(f"{av.backend}: best relative error {max(achieved):.2e}")
    raise CheckFailed(f"could not meet rtol = {rtol:g} ({'; '.join(failures)})")
