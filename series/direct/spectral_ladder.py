"""Error bars of the spectral solver by convergence: three runs per answer, never an assumed order.

A ladder is the finest resolution (n nodes, time tolerance tol) and its two last refinements
seen from below: the same tol with fewer nodes, and the same n with a looser tol.  Every
quantity X (a milestone, a sample, a profile value) gets the bar

    SAFETY × max(|X_finest - X_fewer_nodes|, |X_finest - X_looser_tol|) + ROUNDING_ULPS ε |X|,

the spread of the last refinements times the safety factor :data:`SAFETY`, plus the rounding
of the value itself.  The convergence is spectral in n and of order 2s - 1 (the tolerance
controls an estimate of order s) in time, so each spread measures the error of the *coarser*
run, which exceeds the finest run's by orders of magnitude once the runs are in the
asymptotic range (the convergence study in docs/direct.md shows where that range starts).
The arrest's bar also includes the tail estimate of :mod:`series.direct.spectral_run`.

Entrainment milestones t_e*, q_e*, h_e* are the closed forms (3.7), (3.9), (3.16) at the run's
digits with their own error estimates: the spectral runs start from them.
"""

from dataclasses import dataclass

from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.estimate import Estimate
from slump.series.model.avalanche import Avalanche

from .spectral_run import (
    DEFAULT_CONTROLS,
    SpectralResolution,
    check_resolution,
    solve_spectral,
)
from .summary import MILESTONES, Milestones

#: the factor on the spread of the last refinements.
SAFETY = 3.0
#: ulps of rounding added to every bar (the value's own rounding, with margin).
ROUNDING_ULPS = 8
#: nodes removed and tolerance factor of the two coarser runs.
NODES_STEP = 8
TOL_FACTOR = 10.0


@dataclass(frozen=True)
class SpectralLadder:
    """The finest resolution and its two coarser neighbours."""

    finest: SpectralResolution

    @property
    def fewer_nodes(self):
        f = self.finest
        return SpectralResolution(f.nodes - NODES_STEP, f.tol, f.stages)

    @property
    def looser_tol(self):
        f = self.finest
        return SpectralResolution(f.nodes, f.tol * TOL_FACTOR, f.stages)

    @property
    def resolutions(self):
        """(fewer nodes, looser tol, finest): the order of :func:`solve_ladder`'s runs."""
        return (self.fewer_nodes, self.looser_tol, self.finest)


def default_resolution(dps=None):
    """The finest resolution of a reference: 48 nodes and tol 1e-12 in doubles (40 nodes
    leave 4e-13 in u near the base 4e-4 after t_e*, where the boundary layer of the
    switch is thin); with ``dps`` digits, 64 + 8 per 10 digits beyond 25 nodes (at 25
    digits the 48-node run of a 56-node ladder errs by 5e-17 in u there, the 40-node one
    by 8e-15, and by 2e-18 in h just after t_d*) and tol 10^-(dps/2 + 2)."""
    if dps is None:
        return SpectralResolution(48, 1e-12)
    nodes = 64 + NODES_STEP * max(0, -(-(dps - 25) // 10))
    return SpectralResolution(nodes, 10.0 ** -(dps / 2 + 2))


def ladder_of(nodes=None, tol=None, stages=7, dps=None):
    """The :class:`SpectralLadder` of the given finest settings (defaults by precision)."""
    base = default_resolution(dps)
    finest = SpectralResolution(base.nodes if nodes is None else nodes,
                                base.tol if tol is None else float(tol), stages)
    check_resolution(finest)
    ladder = SpectralLadder(finest)
    for res in ladder.resolutions:
        check_resolution(res)
    if finest.tol * TOL_FACTOR > 1e-3:
        raise InputError(f"tol = {finest.tol:g}: the looser run needs tol * {TOL_FACTOR:g} "
                         "<= 1e-3")
    return ladder


def solve_ladder(sf, ladder, times=(), controls=DEFAULT_CONTROLS, progress=None):
    """The runs of ``ladder`` (fewer nodes, looser tol, finest), each landing on ``times``;
    ``progress(resolution)`` is called before each."""
    runs = []
    for res in ladder.resolutions:
        if progress is not None:
            progress(res)
        runs.append(solve_spectral(sf, res, times, controls))
    if len({r.switched for r in runs}) != 1:
        raise CheckFailed("detrainment occurs on some resolutions only; refine the ladder")
    if len({r.arrest is None for r in runs}) != 1:
        raise CheckFailed("arrest is reached on some resolutions only; raise t_max")
    return tuple(runs)


def spread_bar(values, eps):
    """The bar of the last of ``values`` (coarser runs first): SAFETY × the largest spread
    plus the rounding of the value."""
    *coarse, fine = values
    spread = max(abs(fine - v) for v in coarse)
    return SAFETY * spread + ROUNDING_ULPS * eps * abs(fine)


def _estimate(values, eps, extra=0):
    return Estimate(values[-1], spread_bar(values, eps) + extra)


def spectral_milestones(runs):
    """:class:`~series.direct.summary.Milestones` of a solved ladder (coarser runs first);
    t_e*, q_e*, h_e* from the closed forms."""
    fine = runs[-1]
    arith = fine.model.arith
    eps = arith.eps
    closed = _closed_forms(fine)
    td = Sd = qd = ta = Sa = None
    if fine.switched:
        td, Sd, qd = (_estimate([getattr(r, k) for r in runs], eps) for k in ("td", "Sd", "qd"))
    if fine.arrest is not None:
        tail = fine.arrest
        ta = _estimate([r.arrest.t for r in runs], eps, tail.t_error)
        Sa = _estimate([r.arrest.S for r in runs], eps, tail.S_error)
    return Milestones(tuple(r.resolution for r in runs), *closed, td, Sd, qd, ta, Sa,
                      {name: None for name in MILESTONES})


def _closed_forms(run):
    """(t_e*, q_e*, h_e*) of the entrainment closed forms as Estimates in the run's numbers."""
    arith = run.model.arith
    ent = entrainment_of(run).entrainment
    out = []
    with arith.active():
        for est in (ent.te, ent.qe, ent.he):
            value = arith.export(arith.number(est.value))
            error = arith.export(arith.number(est.error)) + arith.eps * abs(value)
            out.append(Estimate(value, error))
    return out


def entrainment_of(run):
    """The :class:`~series.model.avalanche.Avalanche` whose closed forms the run started from."""
    return Avalanche(run.sf, dps=max(30, run.model.arith.digits + 10))
