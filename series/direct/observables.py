"""Physical quantities of direct-solver states, and states at arbitrary times.

A state is x = (w_0..w_{n-1}, S, ln H, t, P) with u = H w(η), h = H^{2/3} (see solver.py).  From it:
q = ∫_0^h u dy = h H ∫_0^1 w dη (the discharge of (2.33)), the basal shear rate
γ = -∂_y u(h) = h^{1/2} g (bounded by h^{1/2}, (2.36)) and the surface velocity u(0) = H w_0.
"""

import math
from dataclasses import dataclass

import numpy as np
from slump.eigen.errors import InputError

from .solver import ENTRAINMENT, basal_ratio


@dataclass(frozen=True)
class Observables:
    """Arrays over sample times: slope S, thickness h, discharge q, basal shear rate γ,
    surface velocity u_s and the basal stage at each time."""

    t: np.ndarray
    S: np.ndarray
    h: np.ndarray
    q: np.ndarray
    gamma: np.ndarray
    u_surface: np.ndarray
    stage: tuple

    FIELDS = ("S", "h", "q", "gamma", "u_surface")


def quantities(grid, x):
    """(S, h, q, γ, u_s) of one state."""
    n = grid.n
    S, H = x[n], math.exp(x[n + 1])
    h = H ** (2.0 / 3.0)
    q = h * H * grid.integral(x[:n])
    return S, h, q, h**0.5 * basal_ratio(grid, x), H * x[0]


def _segments(traj):
    bounds = [0] + [sw.index for sw in traj.switches] + [len(traj.sigma) - 1]
    return list(zip(bounds[:-1], bounds[1:], strict=True))


def _lagrange(nodes, at):
    weights = np.ones(len(nodes))
    for k, nk in enumerate(nodes):
        for m, nm in enumerate(nodes):
            if m != k:
                weights[k] *= (at - nm) / (nk - nm)
    return weights


def _interior_state(traj, t):
    """Cubic interpolation in σ inside the regime segment containing t (error O(Δσ^4))."""
    times = traj.states[:, -2]
    k = min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2)
    lo, hi = next((a, b) for a, b in _segments(traj) if a <= k < b)
    j = int(np.clip(k - 1, lo, max(hi - 3, lo)))
    idx = np.arange(j, min(j + 4, hi + 1))
    sig = traj.sigma[idx]

    def t_of(sigma):
        return _lagrange(sig, sigma) @ times[idx] - t

    from scipy.optimize import brentq  # SciPy on first use: fast start-up

    sigma = brentq(t_of, traj.sigma[k], traj.sigma[k + 1], xtol=1e-15, rtol=1e-15)
    return _lagrange(sig, sigma) @ traj.states[idx], traj.stages[lo]


def _similarity_state(traj, t):
    """Before the start t0: the same small-time similarity state the run started from."""
    x = traj.states[0].copy()
    x[-3] = math.log(x[-1] * t) if t > 0 else -math.inf
    x[-2] = t
    return x


def _rest_state(traj, t):
    x = np.zeros_like(traj.states[0])
    x[-4], x[-3], x[-2] = traj.arrest.S, -math.inf, t
    return x


def state_at(traj, t):
    """Interpolated state and stage at time t (0 ≤ t ≤ end of the run, or any t after arrest)."""
    t_end = traj.states[-1, -2]
    if t < 0 or (t > t_end and traj.arrest is None):
        raise InputError(f"t={t!r} outside the computed range [0, {t_end:.6g}]")
    if t < traj.t0:
        return _similarity_state(traj, t), ENTRAINMENT
    if traj.arrest is not None and t >= traj.arrest.t:
        return _rest_state(traj, t), "rest"
    if t >= t_end:
        return traj.states[-1], traj.stages[-1]
    return _interior_state(traj, t)


def sample(traj, times):
    """Observables at the given times."""
    rows, stages = [], []
    for t in times:
        x, stage = state_at(traj, float(t))
        rows.append(quantities(traj.grid, x))
        stages.append(stage)
    cols = np.array(rows, dtype=float).reshape(-1, 5).T
    return Observables(np.asarray(times, dtype=float), *cols, stage=tuple(stages))


def profile(traj, t, y):
    """u(y) at time t for depths y ≥ 0 (zero below the base y > h)."""
    x, _ = state_at(traj, float(t))
    n = traj.grid.n
    H = math.exp(x[n + 1])
    y = np.asarray(y, dtype=float)
    if H == 0.0:
        return np.zeros_like(y)
    eta = y / H ** (2.0 / 3.0)
    u = H * traj.grid.interpolate(x[:n], np.minimum(eta, 1.0))
    return np.where(eta <= 1.0, u, 0.0)
