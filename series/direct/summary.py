"""Runs on a ladder of resolutions and the Richardson-estimated milestones of the avalanche.

Milestones (paper Table 2): t_e, q_e, h_e at the end of entrainment (first switch entrainment →
bypass), t_d, S_d, q_d at the start of detrainment (first switch bypass → detrainment), and the
arrest t_a, S_a (h → 0, extrapolated by the solver).  Every level must see the same switches.
"""

from dataclasses import dataclass, field

from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.estimate import Estimate

from .observables import quantities
from .richardson import order_of, richardson
from .solver import BYPASS, DEFAULT_CONTROLS, DETRAINMENT, ENTRAINMENT, Resolution, solve

#: default ladder: coarsest resolution, number of levels (each refines n and dσ by 2).
DEFAULT_BASE = Resolution(n=20, dsigma=0.04)
DEFAULT_LEVELS = 4

MILESTONES = ("te", "qe", "he", "td", "Sd", "qd", "ta", "Sa")


def ladder(base=DEFAULT_BASE, levels=DEFAULT_LEVELS):
    """Resolutions base, base/2, base/4, ... (``levels`` of them, at least two)."""
    if levels < 2:
        raise InputError(f"need at least two resolutions for an error estimate, got {levels}")
    out = [base]
    for _ in range(levels - 1):
        out.append(out[-1].refined())
    return tuple(out)


def solve_levels(sf, resolutions, controls=DEFAULT_CONTROLS, stop_on_interrupt=False):
    """One Trajectory per resolution (coarse first).

    An interrupted level raises CheckFailed, or with ``stop_on_interrupt`` ends the ladder and
    returns the levels so far, the interrupted one last, for an honest partial report.
    """
    trajs = []
    for res in resolutions:
        traj = solve(sf, res, controls)
        trajs.append(traj)
        if traj.message.startswith("interrupted"):
            if stop_on_interrupt:
                break
            raise CheckFailed(f"direct run at {res} incomplete: {traj.message}")
    return tuple(trajs)


@dataclass(frozen=True)
class Milestones:
    """Richardson estimates of the milestones; None for a stage that does not occur.
    ``orders`` maps each milestone to its observed order (None with two levels)."""

    resolutions: tuple
    te: Estimate
    qe: Estimate
    he: Estimate
    td: Estimate | None
    Sd: Estimate | None
    qd: Estimate | None
    ta: Estimate | None
    Sa: Estimate | None
    orders: dict = field(default_factory=dict)

    def as_dict(self):
        return {k: (None if getattr(self, k) is None else
                    {"value": getattr(self, k).value, "error": getattr(self, k).error,
                     "order": self.orders.get(k)})
                for k in MILESTONES}


def _switch_values(traj, before, after):
    sw = traj.switch(before, after)
    if sw is None:
        return None
    S, h, q, _, _ = quantities(traj.grid, traj.states[sw.index])
    return sw.t, S, h, q


def _common(values, what):
    present = [v is not None for v in values]
    if any(present) and not all(present):
        raise CheckFailed(f"{what} occurs on some resolutions only; refine the grids")
    return all(present)


def _estimates(names, columns, check, orders):
    """Richardson estimates of the named milestones; their observed orders go to ``orders``."""
    out = []
    for name, col in zip(names, zip(*columns, strict=True), strict=True):
        out.append(richardson(col, check=check))
        orders[name] = order_of(col)
    return out


def milestones(trajs, check=True):
    """Milestones from a ladder of trajectories (coarse first)."""
    ends = [_switch_values(t, ENTRAINMENT, BYPASS) for t in trajs]
    if not _common(ends, "the end of entrainment"):
        raise CheckFailed("entrainment did not end within t_max")
    orders = {}
    te, he, qe = _estimates(("te", "he", "qe"), [(e[0], e[2], e[3]) for e in ends], check,
                            orders)
    starts = [_switch_values(t, BYPASS, DETRAINMENT) for t in trajs]
    td = Sd = qd = ta = Sa = None
    if _common(starts, "detrainment"):
        td, Sd, qd = _estimates(("td", "Sd", "qd"), [(s[0], s[1], s[3]) for s in starts],
                                check, orders)
        arrests = [t.arrest for t in trajs]
        if _common(arrests, "arrest") and all(arrests):
            ta, Sa = _estimates(("ta", "Sa"), [(a.t, a.S) for a in arrests], check, orders)
    return Milestones(tuple(t.resolution for t in trajs), te, qe, he, td, Sd, qd, ta, Sa,
                      orders)
