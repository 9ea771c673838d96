"""Direct solution of the moving-boundary problem (2.33)–(2.37) with the basal rule (2.10)–(2.12).

No stage formula, Bagnold ansatz, eigenfunction or detrainment closure is used: the layer is
mapped to η = y/h(t), the velocity is scaled as u = h^{3/2} w(η, t), and the slope S, the
cube-of-root thickness H = h^{3/2} and time t are integrated together with w.  The basal speed
P = dH/dt = (3/2) h^{1/2} dh/dt is an algebraic unknown fixed at every step by the basal rule.
In these variables (2.34) reads

    H ∂_t w = S - P w + (2/3) P η ∂_η w + ∂_η(η^{1/2} ∂_η w),     ∂_η w(0) = 0,  w(1) = 0,

(2.33) reads dS/dt = -8 H^{8/3} ∫_0^1 w dη (H is carried as ln H, which stays smooth and needs
no positivity safeguard where H decays exponentially in σ), and the basal bounds (2.36) become
0 ≤ g ≤ 1 with g = -∂_η w(1) = γ / h^{1/2}.  The complementarity conditions (2.10)–(2.12) are an
active set:

- entrainment: g = 1 with P ≥ 0,   bypass: P = 0 with 0 ≤ g ≤ 1,   detrainment: g = 0 with P ≤ 0;

the solver switches whenever the inactive inequality of the current set would be violated,
landing exactly on the switching time, so it needs no knowledge of the stage sequence.

Time is stretched as dt/dσ = H / H_s (H_s = (S_f - 1)^{3/4}, a fixed scale).  This resolves both
singular ends with uniform steps in σ: the start from rest, where h ∝ t^{2/3}, and the arrest,
where h ∝ (t_a - t)^{2/3} (a finite-time extinction of the detraining layer).  The run starts at
H = start_ratio · H_s from the small-time similarity state (S frozen at S_f, whose error is
O(t0^{8/3}) in S) and stops at H = stop_ratio · H_s, where t_a and S_a are extrapolated with the
extinction law H ∝ (t_a - t).  Steps are BDF2 in σ (variable-step form for the step that lands on
a switch, backward Euler to restart after it), solved by Newton's method on the coupled system.
"""

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np
from slump.eigen.errors import CheckFailed, InputError

from .grid import Grid, make_grid

ENTRAINMENT = "entrainment"
BYPASS = "bypass"
DETRAINMENT = "detrainment"


@dataclass(frozen=True)
class Resolution:
    """``n`` intervals in s = η^{3/4} and step ``dsigma`` in the stretched time σ."""

    n: int
    dsigma: float

    def refined(self, factor=2):
        """Both spacings divided by ``factor`` (the design order is 2 in each)."""
        return Resolution(self.n * factor, self.dsigma / factor)


@dataclass(frozen=True)
class Controls:
    """Start, stop and safety settings; their effect is shown to vanish in the tests."""

    start_ratio: float = 1e-3
    stop_ratio: float = 1e-9
    t_max: float = 40.0
    newton_tol: float = 1e-12
    newton_max: int = 25
    progress: bool = False


@dataclass(frozen=True)
class Switch:
    """A change of basal regime at time ``t``, index ``index`` of the stored states."""

    before: str
    after: str
    t: float
    index: int


@dataclass(frozen=True)
class DirectArrest:
    """Arrest (h → 0) extrapolated from the last state with the extinction law H ∝ t_a - t."""

    t: float
    S: float
    t_tail: float
    S_tail: float


@dataclass(frozen=True)
class Trajectory:
    """Stored states of one direct run; ``states[k] = (w_0..w_{n-1}, S, ln H, t, P)``."""

    sf: float
    resolution: Resolution
    controls: Controls
    grid: Grid = field(repr=False)
    sigma: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    stages: tuple = field(repr=False)
    switches: tuple
    arrest: DirectArrest | None
    complete: bool
    message: str
    newton_iterations: int

    @property
    def scale(self):
        """H_s = (S_f - 1)^{3/4}, the fixed scale of dt/dσ = H/H_s."""
        return (self.sf - 1.0) ** 0.75

    @property
    def t0(self):
        """Start time of the run (small-time similarity state before it)."""
        return float(self.states[0, -2])

    def switch(self, before, after):
        """The first switch from stage ``before`` to ``after``, or None."""
        for sw in self.switches:
            if sw.before == before and sw.after == after:
                return sw
        return None


def _rhs(grid, x, hs):
    """σ-derivatives of (w, S, ln H, t) at state ``x``."""
    n = grid.n
    w, S, L, P = x[:n], x[n], x[n + 1], x[n + 3]
    fw = (S - P * w + (2.0 / 3.0) * P * grid.advection(w) + grid.laplacian(w)) / hs
    fS = -8.0 * math.exp(8.0 * L / 3.0) * grid.integral(w) / hs
    return np.concatenate((fw, [fS, P / hs, math.exp(L) / hs]))


def _newton_blocks(grid, x, hs, b):
    """Blocks of I - b ∂(rhs)/∂x: tridiagonal w-w block in banded storage, border columns
    (S, ln H, t, P) of the w rows, border rows (S, ln H, t) and their corner."""
    n = grid.n
    w, L, P = x[:n], x[n + 1], x[n + 3]
    c = b / hs
    band = np.zeros((3, n))
    band[0, 1:] = -c * (grid.lap_upper[:-1] + (2.0 / 3.0) * P * grid.adv_upper[:-1])
    band[1] = 1.0 - c * (grid.lap_diag - P)
    band[2, :-1] = -c * (grid.lap_lower[1:] + (2.0 / 3.0) * P * grid.adv_lower[1:])
    cols = np.zeros((n, 4))
    cols[:, 0] = -c
    cols[:, 3] = -c * (-w + (2.0 / 3.0) * grid.advection(w))
    rows = np.zeros((3, n))
    rows[0] = 8.0 * c * math.exp(8.0 * L / 3.0) * grid.volume
    corner = np.eye(3, 4)
    corner[0, 1] = c * (64.0 / 3.0) * math.exp(8.0 * L / 3.0) * grid.integral(w)
    corner[1, 3] = -c
    corner[2, 1] = -c * math.exp(L)
    return band, cols, rows, corner


def basal_ratio(grid, x):
    """g = γ / h^{1/2} = -∂_η w(1), the basal shear rate over its bound (2.36)."""
    return -grid.base_slope(x[: grid.n])


def _constraint(grid, x, stage):
    """Residual and gradient of the active basal condition of ``stage`` ((2.10)–(2.12))."""
    n = grid.n
    row = np.zeros(n + 4)
    if stage == BYPASS:
        row[n + 3] = 1.0
        return x[n + 3], row
    row[n - 2], row[n - 1] = (-c for c in grid.base_stencil)
    target = 1.0 if stage == ENTRAINMENT else 0.0
    return basal_ratio(grid, x) - target, row


#: inequalities that must stay ≥ 0 in each stage, and the stage entered when one reaches 0.
_SLACKS = {
    ENTRAINMENT: ((lambda g, x: x[-1], BYPASS),),
    BYPASS: (
        (lambda g, x: 1.0 - basal_ratio(g, x), ENTRAINMENT),
        (lambda g, x: basal_ratio(g, x), DETRAINMENT),
    ),
    DETRAINMENT: ((lambda g, x: -x[-1], BYPASS),),
}


def _bdf_coefficients(delta, previous):
    """(a_n, a_{n-1}, b) of x_{n+1} = a_n x_n + a_{n-1} x_{n-1} + b f(x_{n+1}).

    Backward Euler when ``previous`` is None, else variable-step BDF2 with ratio Δ/Δ_prev.
    """
    if previous is None:
        return 1.0, 0.0, delta
    r = delta / previous
    return (1 + r) ** 2 / (1 + 2 * r), -(r**2) / (1 + 2 * r), delta * (1 + r) / (1 + 2 * r)


@dataclass
class _Stepper:
    """Implicit steps of one run: grid, scale and counters."""

    grid: Grid
    hs: float
    controls: Controls
    iterations: int = 0

    def step(self, x, x_prev, delta, previous, stage):
        """Solve one BDF step of size ``delta`` from ``x`` in ``stage`` by Newton's method."""
        a0, a1, b = _bdf_coefficients(delta, previous if x_prev is not None else None)
        base = a0 * x[:-1] + (a1 * x_prev[:-1] if x_prev is not None else 0.0)
        y = x.copy()
        for _ in range(self.controls.newton_max):
            self.iterations += 1
            dy = self._newton_update(y, base, b, stage)
            if not np.all(np.isfinite(dy)):
                break
            y += dy
            if np.max(np.abs(dy)) <= self.controls.newton_tol * (1.0 + np.max(np.abs(y))):
                return y
        raise CheckFailed(
            f"Newton did not converge at t={x[-2]:.6g} ({stage}, step {delta:.3g}); "
            "try a smaller --dsigma"
        )

    def _newton_update(self, y, base, b, stage):
        """Newton correction: banded solve of the w block, then the 4x4 Schur complement."""
        n = self.grid.n
        residual = y[:-1] - base - b * _rhs(self.grid, y, self.hs)
        band, cols, rows, corner = _newton_blocks(self.grid, y, self.hs, b)
        r_c, grad = _constraint(self.grid, y, stage)
        border = np.vstack((np.hstack((rows, corner)), grad))
        from scipy.linalg import solve_banded  # SciPy on first use: fast start-up

        solved = solve_banded((1, 1), band, np.column_stack((residual[:n], cols)))
        schur = border[:, n:] - border[:, :n] @ solved[:, 1:]
        rhs = -np.append(residual[n:], r_c) + border[:, :n] @ solved[:, 0]
        dz = np.linalg.solve(schur, rhs)
        return np.concatenate((-solved[:, 0] - solved[:, 1:] @ dz, dz))


def initial_state(grid, sf, controls):
    """Small-time similarity state at H = start_ratio·H_s: u = (2/3)(h^{3/2} - y^{3/2}) with
    S frozen at S_f, so h^{1/2} dh/dt = S_f - 1 ((3.4) at S = S_f; error O(t0^{8/3}) in S).
    """
    hs = (sf - 1.0) ** 0.75
    H0 = controls.start_ratio * hs
    P0 = 1.5 * (sf - 1.0)
    w = (2.0 / 3.0) * (1.0 - grid.s**2)
    return np.concatenate((w, [sf, math.log(H0), H0 / P0, P0]))


def _arrest(grid, x):
    """Extrapolate to h = 0 with H ≈ -P (t_a - t), q ∝ (t_a - t)^{5/3} (self-similar extinction)."""
    n = grid.n
    S, H, t, P = x[n], math.exp(x[n + 1]), x[n + 2], x[n + 3]
    if P >= 0:
        raise CheckFailed(f"layer not thinning at the stop (dH/dt = {P:.3g} >= 0)")
    tail = -H / P
    q = H ** (5.0 / 3.0) * grid.integral(x[:n])
    return DirectArrest(t=t + tail, S=S - 3.0 * q * tail, t_tail=tail, S_tail=3.0 * q * tail)


class _Progress:
    """A single self-overwriting stderr line, at most a few updates a second."""

    def __init__(self, enabled, label):
        self.enabled, self.label, self.last = enabled, label, 0.0

    def show(self, x, stage, steps, final=False):
        now = time.monotonic()
        if not self.enabled or (now - self.last < 0.5 and not final):
            return
        self.last = now
        end = "\n" if final else ""
        print(f"\r{self.label} t={x[-2]:.5f} {stage:<11s} steps={steps}", end=end,
              file=sys.stderr, flush=True)


def _check_input(sf, resolution):
    if not (isinstance(sf, (int, float)) and math.isfinite(sf) and sf > 1.0):
        raise InputError(f"S_f must be a finite number > 1 (no avalanche otherwise), got {sf!r}")
    if not (math.isfinite(resolution.dsigma) and resolution.dsigma > 0):
        raise InputError(f"dsigma must be positive, got {resolution.dsigma!r}")


DEFAULT_CONTROLS = Controls()


def solve(sf, resolution, controls=DEFAULT_CONTROLS):
    """Integrate from failure to arrest (or to ``t_max``) and return the stored Trajectory.

    An interrupt (Ctrl-C) returns the states computed so far with ``complete=False``.
    """
    _check_input(sf, resolution)
    grid = make_grid(resolution.n)
    run = _Run(grid, float(sf), resolution, controls)
    try:
        run.integrate()
        complete = run.message == "arrest"
    except KeyboardInterrupt:
        run.message = f"interrupted at t={run.x[-2]:.6g}"
        complete = False
    run.progress.show(run.x, run.stage, len(run.sigma), final=True)
    return run.trajectory(complete)


class _Run:
    """Mutable state of one integration; ``trajectory()`` freezes it."""

    def __init__(self, grid, sf, resolution, controls):
        self.grid, self.sf, self.resolution, self.controls = grid, sf, resolution, controls
        self.hs = (sf - 1.0) ** 0.75
        self.log_stop = math.log(controls.stop_ratio * self.hs)
        self.stepper = _Stepper(grid, self.hs, controls)
        self.x = initial_state(grid, sf, controls)
        self.x_prev, self.previous = None, None
        self.stage = ENTRAINMENT
        self.sigma, self.states, self.stages = [0.0], [self.x.copy()], [self.stage]
        self.switches, self.arrest, self.message = [], None, "running"
        label = f"slump direct sf={sf:g} n={resolution.n} dsigma={resolution.dsigma:g}"
        self.progress = _Progress(controls.progress, label)

    def integrate(self):
        delta = self.resolution.dsigma
        while True:
            x_new = self.stepper.step(self.x, self.x_prev, delta, self.previous, self.stage)
            violated = self._violated(x_new)
            if violated:
                self._land(delta, violated)
            else:
                self._accept(x_new, delta)
            self.progress.show(self.x, self.stage, len(self.sigma))
            if self.stage == DETRAINMENT and self.x[-3] <= self.log_stop:
                self.arrest, self.message = _arrest(self.grid, self.x), "arrest"
                return
            if self.x[-2] >= self.controls.t_max:
                self.message = f"t_max={self.controls.t_max:g} reached without arrest"
                return

    def _violated(self, x_new):
        return [(fn, nxt) for fn, nxt in _SLACKS[self.stage] if fn(self.grid, x_new) < 0]

    def _accept(self, x_new, delta):
        self.x_prev, self.x, self.previous = self.x, x_new, delta
        self._store()

    def _store(self):
        self.sigma.append(self.sigma[-1] + self.previous)
        self.states.append(self.x.copy())
        self.stages.append(self.stage)

    def _land(self, delta, violated):
        """Shorten the step to end exactly on the earliest switch, then restart there."""
        landings = [(self._landing_step(fn, delta), nxt) for fn, nxt in violated]
        d_star, nxt = min(landings, key=lambda item: item[0])
        x_new = self.stepper.step(self.x, self.x_prev, d_star, self.previous, self.stage)
        self.x, self.previous = x_new, d_star
        self._store()
        self.switches.append(Switch(self.stage, nxt, float(x_new[-2]), len(self.states) - 1))
        self.stage, self.x_prev, self.previous = nxt, None, None
        self.stages[-1] = nxt

    def _landing_step(self, fn, delta):
        def slack(d):
            if d == 0.0:
                return fn(self.grid, self.x)
            y = self.stepper.step(self.x, self.x_prev, d, self.previous, self.stage)
            return fn(self.grid, y)

        if fn(self.grid, self.x) <= 0.0:
            raise CheckFailed(
                f"basal regime chatters at t={self.x[-2]:.6g} ({self.stage}); "
                "try a finer resolution"
            )
        from scipy.optimize import brentq

        return brentq(slack, 0.0, delta, xtol=1e-14 * delta, rtol=4 * np.finfo(float).eps)

    def trajectory(self, complete):
        return Trajectory(
            sf=self.sf,
            resolution=self.resolution,
            controls=self.controls,
            grid=self.grid,
            sigma=np.array(self.sigma),
            states=np.array(self.states),
            stages=tuple(self.stages),
            switches=tuple(self.switches),
            arrest=self.arrest,
            complete=complete,
            message=self.message,
            newton_iterations=self.stepper.iterations,
        )
