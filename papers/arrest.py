"""The detrainment stage (3.32), (3.36)-(3.38) to arrest from any start, for the account.

``slump.avalanche`` integrates detrainment only from its own onset.  Testing how the
printed t_a*, S_a* of Table 2 could have come about needs arrest from changed inputs
(rounded φ, ψ, perturbed ū_d*, h*), other stopping rules (a threshold on h*/h_e*,
ū*/ū_d* or q*/q_e*) and fixed-step integrators.  This module is a float64
implementation written directly from the paper's equations (independent of the
library's generated right-hand sides); from the library's own onset it gives the
library's t_a*, S_a* to a few 1e-15 (docs/account.json; tests/test_account.py asserts 1e-13).

Equations ((3.32), (3.36), (3.37))::

    dS*/dt* = −8 h* ū*,
    dh*/dt* = (2/φ) ((φ − 1) h* S*/ū* + ψ/h*^{1/2}),
    dū*/dt* = ((2 − φ) S* − 2ψ ū*/h*^{3/2})/φ.

Arrest (h*, ū* → 0 in finite time) is singular in t*.  With the independent variable
s = ln(ū_d*/ū*) (ū* decreases strictly while S* < 0, φ < 2) and w = h*^{3/2}/ū*, the
state (t*, S*, w) obeys the regular system

    dt*/ds = φ ū* w/D,  dS*/ds = −8 w^{2/3} ū*^{5/3} dt*/ds,
    dw/ds = w (1 + 3((φ − 1) S* w + ψ)/D),  D = 2ψ − (2 − φ) S* w,

whose right-hand sides decay like e^{−s} while w tends to the fixed point
w* = 5ψ/(S_a*(5 − 4φ)); integrating to s = S_END leaves a tail below 1e-20.
"""

from dataclasses import dataclass, replace

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate

#: end of the integration in s = ln(ū_d*/ū*): e^{-S_END} ≈ 1e-22.
S_END = 50.0
#: tolerances of the two runs whose difference is the error estimate.
RTOL_FINE, RTOL_COARSE = 1e-13, 1e-10
#: largest accepted difference between the two runs.
CHECK = 1e-9


@dataclass(frozen=True)
class Start:
    """Initial conditions (3.38) and the frozen shape factors, as floats."""

    td: float
    Sd: float
    he: float
    ubd: float
    phi: float
    psi: float

    @classmethod
    def of(cls, av):
        """The start of a ``slump.avalanche`` result (its public quantities)."""
        he = float(av.he.value)
        return cls(float(av.td.value), float(av.Sd.value), he, float(av.qd.value) / he,
                   float(av.phi.value), float(av.psi.value))

    def with_(self, **changes):
        """The same start with some fields replaced."""
        return replace(self, **changes)


def _rhs(start):
    phi, psi, ubd = start.phi, start.psi, start.ubd

    def F(s, y):
        _, S, w = y
        ub = ubd * np.exp(-s)
        den = 2 * psi - (2 - phi) * S * w
        dt = phi * ub * w / den
        return [dt, -8 * w ** (2 / 3) * ub ** (5 / 3) * dt,
                w * (1 + 3 * ((phi - 1) * S * w + psi) / den)]
    return F


def _solve(start, rtol):
    if not (start.Sd < 0 and start.ubd > 0 and 1 < start.phi < 2 and start.psi > 0):
        raise CheckFailed(f"detrainment start {start} has no finite arrest (needs S_d* < 0, "
                          "ū_d* > 0, 1 < φ < 2, ψ > 0)")
    y0 = [0.0, start.Sd, start.he ** 1.5 / start.ubd]
    sol = solve_ivp(_rhs(start), (0.0, S_END), y0, method="DOP853", rtol=rtol,
                    atol=[rtol * 1e-3, rtol * 1e-3 * abs(start.Sd), rtol * 1e-3 * y0[2]],
                    dense_output=True)
    if not sol.success:
        raise CheckFailed(f"detrainment integration failed: {sol.message}")
    return sol


@dataclass(frozen=True)
class ArrestSolution:
    """The solved stage: t_a*, S_a* (Estimates: the difference of two tolerances) and
    the fine trajectory in s."""

    start: Start
    ta: Estimate
    Sa: Estimate
    solution: object

    def at_s(self, s):
        """(t*, S*, h*, ū*) at s = ln(ū_d*/ū*)."""
        t, S, w = self.solution.sol(s)
        ub = self.start.ubd * np.exp(-s)
        return self.start.td + t, S, (w * ub) ** (2 / 3), ub

    def at_time(self, t):
        """(S*, h*, ū*) at t* in [t_d*, t_a*) (t*(s) increases strictly)."""
        if not self.start.td <= t < self.ta.value:
            raise CheckFailed(f"t* = {t} outside the detrainment stage "
                              f"[{self.start.td}, {self.ta.value})")
        if t == self.start.td:
            return self.start.Sd, self.start.he, self.start.ubd
        s = brentq(lambda s: self.at_s(s)[0] - t, 0.0, S_END, xtol=1e-15, rtol=1e-15)
        return self.at_s(s)[1:]

    def first_below(self, kind, level, scale):
        """(t*, S*) where ``kind`` ("h", "ub" or "q") first falls to ``level`` × ``scale``
        (each decreases strictly during detrainment)."""
        index = {"h": lambda v: v[2], "ub": lambda v: v[3], "q": lambda v: v[2] * v[3]}[kind]
        s = brentq(lambda s: index(self.at_s(s)) - level * scale, 0.0, S_END, xtol=1e-15,
                   rtol=1e-15)
        t, S, _, _ = self.at_s(s)
        return t, S


def arrest(start):
    """Integrate ``start`` to arrest twice (rtol 1e-13 and 1e-10); CheckFailed when the
    runs differ by more than CHECK."""
    fine, coarse = _solve(start, RTOL_FINE), _solve(start, RTOL_COARSE)
    (tf, Sf, _), (tc, Sc, _) = fine.y[:, -1], coarse.y[:, -1]
    dt, dS = abs(tf - tc), abs(Sf - Sc)
    if max(dt, dS) > CHECK:
        raise CheckFailed(f"arrest from {start}: two tolerances differ by {max(dt, dS):.2e}")
    eps = 1e-15
    return ArrestSolution(start, Estimate(start.td + tf, dt + eps * (start.td + tf)),
                  Estimate(Sf, dS + eps * abs(Sf)), fine)


# --- fixed-step integration in t* ------------------------------------------------------
def _F(y, phi, psi):
    S, h, ub = y
    return np.array([-8 * h * ub, 2 * ((phi - 1) * h * S / ub + psi / np.sqrt(h)) / phi,
                     ((2 - phi) * S - 2 * psi * ub / h ** 1.5) / phi])


def _euler(y, dt, phi, psi):
    return y + dt * _F(y, phi, psi)


def _rk4(y, dt, phi, psi):
    k1 = _F(y, phi, psi)
    k2 = _F(y + dt / 2 * k1, phi, psi)
    k3 = _F(y + dt / 2 * k2, phi, psi)
    k4 = _F(y + dt * k3, phi, psi)
    return y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


STEPPERS = {"Euler": _euler, "RK4": _rk4}


def fixed_step(start, method, dt, max_steps=100_000):
    """(t*, S*) of the last step of a fixed-step ``method`` ("Euler" or "RK4") in t* with
    h*, ū* still positive: "arrest" where the next step would leave h* > 0, ū* > 0."""
    step, y, t = STEPPERS[method], np.array([start.Sd, start.he, start.ubd]), start.td
    with np.errstate(all="ignore"):
        for _ in range(max_steps):
            nxt = step(y, dt, start.phi, start.psi)
            if not (np.all(np.isfinite(nxt)) and nxt[1] > 0 and nxt[2] > 0):
                return t, y[0]
            y, t = nxt, t + dt
    raise CheckFailed(f"{method} with Δt = {dt} did not arrest in {max_steps} steps")
