"""One spectral solve of the full problem: bypass from t_e* to the first zero of γ, then
detrainment to arrest, with the Radau IIA steps of :mod:`series.direct.radau_step`.

The full problem coincides with the exact similarity solution (3.2)–(3.16) until t_e*, so the
run starts there from the Bagnold state (:meth:`LayerModel.bagnold_state`, t_e* and h_e* from
the closed forms at the run's digits) and integrates the bypass stage too: its S*, q* are then
checked against the eigen-series of §3.2.  Step sizes follow the embedded error estimate
(tolerance ``tol``); a step is shortened to land on

- the first zero of g = γ_b/h^{1/2} (the switch to detrainment, (2.11)): the root of
  g(step(h)) in h, found on float64 trial steps (Anderson–Björck) and completed by a
  first-order correction in the run's arithmetic, δσ = -g/g_σ;
- each requested sample time t*: the root of t(step(h)) - t*, likewise.

Arrest is the end of the stretched time (σ → ∞, h^{3/2} = H → 0 exponentially in σ).  The run
stops once H/H_s is below :func:`stop_ratio` *and* the extrapolated arrest
t_a ≈ t + H/|P|, S_a ≈ S - 3 q H/|P| (the leading term of the expansion
H = |P|(t_a - t)(1 + δ) about arrest, q = H^{5/3}∫w dη) has stopped changing between two
steps to within 4 ulps; the last change is the tail's error estimate.  δ decays slowly
(measured at S_f* = 3: 2.8e-3 at H/H_s = 1e-4, 6.8e-4 at 1e-12, 2.2e-4 at 1e-28), which is why
the stop is decided by the convergence of the extrapolation, not by a fixed H.
"""

import math
import time
from dataclasses import dataclass, field, replace
from functools import partial

from slump.eigen.errors import CheckFailed, InputError
from slump.series.model.avalanche import Avalanche

from .arith import Doubles, arithmetic
from .chebyshev import NODES_MAX, NODES_MIN, collocation
from .radau import STAGES, radau_tableau
from .radau_step import RadauStepper
from .spectral_model import BYPASS, DETRAINMENT, LayerModel, Observables

#: step-size controller: safety factor and the bounds of one change.
SAFETY, FAC_MIN, FAC_MAX = 0.9, 0.2, 4.0
#: guard digits of the collocation matrices and Radau coefficients beyond the run's.
GUARD = 10
#: g may exceed its entrainment bound 1 by this much in bypass (rounding near t_e*).
BOUND_SLACK = 1e-9
#: tolerances accepted.
TOL_MIN, TOL_MAX = 1e-30, 1e-3


@dataclass(frozen=True)
class SpectralResolution:
    """``nodes`` Chebyshev intervals in ζ, time tolerance ``tol``, Radau ``stages``."""

    nodes: int
    tol: float
    stages: int = 7

    def __str__(self):
        return f"n={self.nodes} tol={self.tol:g} s={self.stages}"


@dataclass(frozen=True)
class SpectralControls:
    """Precision (``dps`` None: doubles), give-up time, first step, step budget, and the
    H/H_s below which the run may stop (None: :func:`stop_ratio`; the run goes on until
    the extrapolated arrest has converged in any case)."""

    dps: int | None = None
    t_max: float = 40.0
    first_step: float = 1e-4
    max_steps: int = 200_000
    stop_ratio: float | None = None


@dataclass(frozen=True)
class Sample:
    """The observables at a requested time ``t`` (exported: floats, or mpf of the run's
    private context), its stage, and the state ``x`` in the run's arithmetic."""

    t: float
    stage: str
    values: Observables
    x: object = field(repr=False)


@dataclass(frozen=True)
class Arrest:
    """t_a*, S_a* extrapolated from the last state, with the last change of the
    extrapolation as their error estimates, and H/H_s where the run stopped."""

    t: object
    S: object
    t_error: float
    S_error: float
    stop: float


@dataclass(frozen=True)
class SpectralRun:
    """One solve: start (t_e*, h_e*), the switch (t_d*, S_d*, q_d*; None if none), the
    arrest, the samples, and the work done (steps, rejected, Newton iterations, LU
    factorisations, seconds)."""

    sf: object
    resolution: SpectralResolution
    dps: int | None
    te: object
    he: object
    td: object
    Sd: object
    qd: object
    arrest: Arrest | None
    samples: tuple = field(repr=False)
    final: Observables = field(repr=False)
    model: LayerModel = field(repr=False)
    steps: int = 0
    rejected: int = 0
    newton: int = 0
    factorisations: int = 0
    seconds: float = 0.0
    message: str = ""

    @property
    def switched(self):
        return self.td is not None

    def profile(self, sample, y):
        """u(y) at the depths ``y`` at a :class:`Sample` of this run (exported numbers)."""
        arith = self.model.arith
        with arith.active():
            return [arith.export(u) for u in self.model.profile(sample.x, y)]


DEFAULT_CONTROLS = SpectralControls()


def check_resolution(res):
    """InputError unless ``res`` is a usable :class:`SpectralResolution`."""
    if not (isinstance(res.nodes, int) and NODES_MIN <= res.nodes <= NODES_MAX):
        raise InputError(f"nodes must be an integer in [{NODES_MIN}, {NODES_MAX}], "
                         f"got {res.nodes!r}")
    if not (isinstance(res.tol, float) and TOL_MIN <= res.tol <= TOL_MAX):
        raise InputError(f"tol must be a float in [{TOL_MIN:g}, {TOL_MAX:g}], got {res.tol!r}")
    if res.stages not in STAGES:
        raise InputError(f"stages must be one of {STAGES}, got {res.stages!r}")


def stop_ratio(arith):
    """H/H_s below which the run may stop, 10^(-0.6 D) for D digits: a floor only (the
    run goes on until the extrapolated arrest has converged, which at S_f* = 3 takes
    H/H_s ~ 1e-15 in doubles)."""
    return 10.0 ** (-0.6 * arith.digits)


def solve_spectral(sf, resolution, times=(), controls=None):
    """Solve from t_e* to arrest; land on every time in ``times`` after t_e*.

    Parameters
    ----------
    sf : str, float, int or ExactReal
        S_f* (> 1), read exactly.
    resolution : SpectralResolution
    times : sequence of float
        Sample times t*; those in (t_e*, t_a*) are returned as :class:`Sample` states.
    controls : SpectralControls

    Returns
    -------
    SpectralRun
    """
    check_resolution(resolution)
    controls = controls or DEFAULT_CONTROLS
    started = time.perf_counter()
    arith = arithmetic(controls.dps)
    digits = max(30, arith.digits + GUARD)
    av = Avalanche(sf, dps=digits)
    if av.regime == "none":
        raise InputError(f"S_f* = {av.exact} <= 1: no avalanche, nothing to solve")
    colloc = collocation(resolution.nodes, digits)
    tableau = radau_tableau(resolution.stages, digits)
    te, he = av.entrainment.te.value, av.entrainment.he.value
    with arith.active():
        model = LayerModel(colloc, arith.number(av.sf), arith)
        fmodel = model if controls.dps is None else LayerModel(colloc, float(av.sf), Doubles())
        stepper = RadauStepper(model, fmodel, tableau, resolution.tol)
        run = _Integration(model, stepper, controls, sorted(float(t) for t in times))
        run.start(model.bagnold_state(he, te))
        run.stage_loop(BYPASS)
        if run.switch is not None:
            run.stage_loop(DETRAINMENT)
        out = arith.export
        td, Sd, qd = (out(v) for v in run.switch) if run.switch else (None, None, None)
        arrest = run.arrest and replace(run.arrest, t=out(run.arrest.t), S=out(run.arrest.S))
        final = _sample(run.x, model, float(run.x[model.T]), run.stage).values
    return SpectralRun(
        sf=av.sf, resolution=resolution, dps=controls.dps, te=out(arith.number(te)),
        he=out(arith.number(he)), td=td, Sd=Sd, qd=qd, arrest=arrest,
        samples=tuple(run.samples), final=final, model=model, steps=run.steps,
        rejected=run.rejected,
        newton=stepper.iterations, factorisations=stepper.factorisations,
        seconds=time.perf_counter() - started, message=run.message)


class _Integration:
    """Mutable state of one solve; :func:`solve_spectral` reads its results."""

    def __init__(self, model, stepper, controls, times):
        self.model, self.stepper, self.controls = model, stepper, controls
        self.times, self.samples = times, []
        self.steps = self.rejected = 0
        self.switch = self.arrest = None
        self.message = "running"
        ratio = controls.stop_ratio or stop_ratio(model.arith)
        self.log_stop = math.log(ratio * model.f_hs)
        self.exponent = -1.0 / (stepper.tab.stages + 1)

    def start(self, x):
        self.x, self.h = x, self.controls.first_step
        t0 = float(x[self.model.T])
        self.times = [t for t in self.times if t > t0]

    # --- the loop of one stage --------------------------------------------------------
    def stage_loop(self, stage):
        """Steps in ``stage`` until the switch (bypass), arrest (detrainment) or t_max."""
        self.stage, self.tails, self.restart = stage, [], True
        while True:
            trial = self._trial(self.h)
            if trial is None:
                continue
            proposal = self.h * min(FAC_MAX, max(FAC_MIN, SAFETY * max(trial.error, 1e-10)
                                                  ** self.exponent))
            if self._advance(trial):
                return
            self.h = proposal
            if self._finished():
                return

    def _trial(self, h):
        """A step of length h, or None after shrinking h (Newton failure or error > 1)."""
        if self.steps + self.rejected >= self.controls.max_steps:
            raise CheckFailed(f"{self.controls.max_steps} steps without reaching arrest "
                              f"(t = {float(self.x[self.model.T]):.6g}); loosen tol")
        if h < 1e-14:
            raise CheckFailed(f"step size underflow at t = {float(self.x[self.model.T]):.6g} "
                              f"({self.stage})")
        trial = self.stepper.step(self.x, h, self.stage, restart=self.restart)
        if trial is not None and trial.error <= 1.0:
            return trial
        self.rejected += 1
        shrink = FAC_MIN if trial is None else max(FAC_MIN, SAFETY * trial.error ** self.exponent)
        self.h = h * (0.5 if trial is None else shrink)
        return None

    def _advance(self, trial):
        """Accept ``trial`` or a shorter step landing on a switch or sample; True when the
        stage ends here."""
        m = self.model
        pending = self.times[0] if self.times else None
        if self.stage == BYPASS and float(m.basal_ratio(trial.x)) < 0:
            h_e, step, x_e = self._land(self._g_of, trial)
            if pending is None or float(x_e[m.T]) <= pending:
                self._accept(x_e, step.speed)
                self._begin_detrainment(h_e)
                return True
            trial = None
        if pending is not None and (trial is None or float(trial.x[m.T]) >= pending):
            _, step, x_t = self._land(partial(self._t_of, target=pending), trial)
            self._accept(step.x, step.speed)
            self.samples.append(_sample(x_t, m, pending, self.stage))
            self.times.pop(0)
            return False
        self._accept(trial.x, trial.speed)
        return False

    def _accept(self, x, speed):
        m = self.model
        self.steps += 1
        self.restart = False
        self.x = x
        self.x[m.P] = m.arith.number(speed) if self.stage == DETRAINMENT else self.x[m.P]
        self._check_bounds()
        if self.stage == DETRAINMENT:
            self.tails.append(_tail(m, x))

    def _check_bounds(self):
        m, x = self.model, self.x
        if self.stage == BYPASS and float(m.basal_ratio(x)) > 1 + BOUND_SLACK:
            raise CheckFailed(f"g = γ_b/h^(1/2) = {float(m.basal_ratio(x)):.6g} > 1 in bypass "
                              f"at t = {float(x[m.T]):.6g}: entrainment would resume, which "
                              "the spectral solver does not follow; use --method bdf2")
        if self.stage == DETRAINMENT and float(x[m.P]) > 0:
            raise CheckFailed(f"the layer thickens again in detrainment at t = "
                              f"{float(x[m.T]):.6g} (dH/dt = {float(x[m.P]):.3g} > 0), which "
                              "the spectral solver does not follow; use --method bdf2")

    def _begin_detrainment(self, h):
        m = self.model
        S, q = self.x[m.S], m.observables(self.x).q
        self.switch = (self.x[m.T], S, q)
        self.x = self.x.copy()
        self.x[m.P] = m.arith.number(m.consistent_speed(m.arith.to_float(self.x)))
        self.h = min(h, self.controls.first_step)

    def _finished(self):
        m, x = self.model, self.x
        if self.stage == DETRAINMENT and float(x[m.LOGH]) <= self.log_stop \
                and len(self.tails) >= 2:
            (ta0, Sa0), (ta1, Sa1) = self.tails[-2], self.tails[-1]
            dt, dS = abs(float(ta1 - ta0)), abs(float(Sa1 - Sa0))
            eps = m.arith.eps
            if dt <= 4 * eps * abs(float(ta1)) and dS <= 4 * eps * max(abs(float(Sa1)), 1):
                self.arrest = Arrest(ta1, Sa1, dt, dS, math.exp(float(x[m.LOGH])) / m.f_hs)
                self.message = "arrest"
                return True
        if float(x[m.T]) >= self.controls.t_max:
            self.message = f"t_max={self.controls.t_max:g} reached without arrest"
            return True
        return False

    # --- landing -------------------------------------------------------------------------
    def _g_of(self, x):
        """(value, σ-rate) of g = γ_b/h^{1/2} at state x."""
        m = self.model
        return m.basal_ratio(x), m.basal_ratio(m.rhs(x, self.stage))

    def _t_of(self, x, target):
        """(value, σ-rate) of t - target at state x."""
        m = self.model
        return x[m.T] - m.arith.number(target), m.rhs(x, self.stage)[m.T]

    def _land(self, quantity, trial):
        """The step in (0, self.h] at whose end ``quantity`` (x -> (value, σ-rate)) vanishes:
        (h, the step, its end corrected to first order in the run's arithmetic).  ``trial``
        is the full step of length self.h (None: it is taken again in doubles)."""
        def fun(x):
            return float(quantity(x)[0])

        h_hi = self.h
        f_hi = fun(trial.x) if trial is not None else fun(self._float_step(h_hi))
        h = _root(lambda hh: fun(self._float_step(hh)), 0.0, fun(self.x), h_hi, f_hi)
        step = self.stepper.step(self.x, h, self.stage, restart=self.restart)
        if step is None:
            raise CheckFailed(f"the landing step failed at t = {float(self.x[self.model.T]):.6g}")
        value, rate = quantity(step.x)
        F, P = self.model.rhs(step.x, self.stage), self.model.P
        x = step.x.copy()
        x[:P] = x[:P] - value / rate * F[:P]
        return h, step, x

    def _float_step(self, h):
        step = self.stepper.step(self.x, h, self.stage, refine=False,
                                 restart=self.restart)
        if step is None:
            raise CheckFailed(f"a landing trial step failed at t = "
                              f"{float(self.x[self.model.T]):.6g}")
        return step.x


def _root(f, a, fa, b, fb, rtol=4 * Doubles.eps):
    """A root of f in [a, b] with f(a) f(b) ≤ 0 by the Anderson–Björck method."""
    if fa == 0:
        return a
    if fb == 0:
        return b
    if fa * fb > 0:
        raise CheckFailed("a landing bracket does not change sign")
    for _ in range(200):
        c = b - fb * (b - a) / (fb - fa)
        if not a < c < b and not b < c < a:
            c = 0.5 * (a + b)
        fc = f(c)
        if fc == 0 or abs(b - a) <= rtol * max(abs(c), 1e-300):
            return c
        if fc * fb < 0:
            a, fa = b, fb
        else:
            m = 1 - fc / fb
            fa *= m if m > 0 else 0.5
        b, fb = c, fc
    return c


def _sample(x, model, t, stage):
    obs = model.observables(x)
    out = model.arith.export
    return Sample(t=t, stage=stage, values=Observables(*(out(getattr(obs, k))
                                                          for k in Observables.FIELDS)), x=x)


def _tail(model, x):
    """(t_a, S_a) extrapolated from state x by the leading term of the expansion about arrest."""
    a = model.arith
    H, P = a.exp(x[model.LOGH]), x[model.P]
    tail = H / (-P)
    q = model.observables(x).q
    return x[model.T] + tail, x[model.S] - 3 * q * tail
