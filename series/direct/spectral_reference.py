"""Reference time series and profiles from the spectral solver, with error bars by convergence.

The same :class:`~series.direct.reference.Reference` the BDF2 ladder gives, written by the
same :func:`~series.direct.reference.write_reference`: S, h, q, γ_b, u_s at sample times and
u(y) at profile times.  Each value comes from the three runs of a
:class:`~series.direct.spectral_ladder.SpectralLadder`, which land exactly on every sample and
profile time, and carries the bar of :func:`~series.direct.spectral_ladder.spread_bar`.  By
stage:

- t ≤ t_e*: the exact entrainment solution (3.2)–(3.16) (closed forms, their own errors);
- t_e* < t < t_a*: the spectral runs; a time after a run's last step (within about
  10^(-0.6 D) of arrest for D digits) gets the rest state with bars that bound what is left
  of the layer (its values at the last step, where they are largest);
- t ≥ t_a*: rest (S = S_a*, everything else 0 exactly).

Without ``--dps`` the numbers are doubles; with it, mpf at that many digits.
"""

from dataclasses import dataclass

import numpy as np
from slump.series.model.avalanche import Avalanche

from . import spectral_ladder as lad
from .observables import Observables as SeriesObservables
from .reference import (
    ProfileEstimate,
    Reference,
    SeriesEstimate,
    default_profile_times,
    default_times,
)
from .spectral_model import Observables
from .spectral_run import SpectralResolution, solve_spectral

#: the cheap double-precision run that fixes the default sample times (t_e*, t_d*, t_a*).
PREVIEW = SpectralResolution(24, 1e-9)


def preview_milestones(sf):
    """Milestones of one double-precision run, bars not meant (for default times)."""
    run = solve_spectral(sf, PREVIEW)
    return lad.spectral_milestones((run, run))


@dataclass(frozen=True)
class _Solved:
    """A solved ladder with what every sample needs."""

    runs: tuple
    m: object
    av: Avalanche

    @property
    def arith(self):
        return self.runs[-1].model.arith

    def number(self, x):
        """An mpmath number or float ``x`` in the reference's numbers."""
        with self.arith.active():
            return self.arith.export(self.arith.number(x))

    def rounding(self, value):
        return lad.ROUNDING_ULPS * self.arith.eps * abs(value)

    def found(self, t):
        """The sample at time t of each run, or None if some run has none."""
        out = []
        for run in self.runs:
            match = [s for s in run.samples if s.t == t]
            if not match:
                return None
            out.append(match[0])
        return out


def spectral_reference(sf, ladder, controls=lad.DEFAULT_CONTROLS, times=None,
                       profile_times=None, y=None, samples=241, progress=None):
    """Solve ``ladder`` landing on the sample and profile times and build the
    :class:`Reference` (defaults as in :func:`~series.direct.reference.build_reference`)."""
    preview = None if times is not None and profile_times is not None \
        else preview_milestones(sf)
    times = default_times(preview, samples) if times is None else np.asarray(times, float)
    profile_times = np.asarray(default_profile_times(preview) if profile_times is None
                               else profile_times, float)
    landing = sorted({float(t) for t in times} | {float(t) for t in profile_times})
    runs = lad.solve_ladder(sf, ladder, landing, controls, progress)
    solved = _Solved(runs, lad.spectral_milestones(runs), lad.entrainment_of(runs[-1]))
    if y is None:
        y = np.round(np.linspace(0.0, 1.05 * float(solved.m.he.value), 43), 6)
    y = np.asarray(y, float)
    return Reference(float(runs[-1].sf), solved.m, _series(solved, times),
                     _profiles(solved, profile_times, y), method=method_record(runs))


# --- the time series ------------------------------------------------------------------------
def _series(solved, times):
    """SeriesEstimate of S, h, q, γ_b, u_s at ``times``."""
    points = [_series_point(solved, float(t)) for t in times]
    dtype = float if solved.arith.name == "float64" else object
    t = np.asarray(times, float)
    stages = tuple(p[2] for p in points)
    cols = [np.array([p[0][k] for p in points], dtype=dtype) for k in range(5)]
    ecols = [np.array([p[1][k] for p in points], dtype=dtype) for k in range(5)]
    return SeriesEstimate(t, stages, SeriesObservables(t, *cols, stage=stages),
                          SeriesObservables(t, *ecols, stage=stages))


def _series_point(solved, t):
    """(values, errors, stage) at time t, in the order of Observables.FIELDS."""
    m, zero = solved.m, solved.number(0)
    if t <= float(m.te.value):
        return _entrainment_point(solved, t)
    if m.ta is not None and t >= float(m.ta.value):
        return [m.Sa.value] + [zero] * 4, [m.Sa.error] + [zero] * 4, "rest"
    found = solved.found(t)
    if found is None:
        return _after_last_step(solved)
    values, errors = [], []
    for name in Observables.FIELDS:
        vals = [getattr(s.values, name) for s in found]
        values.append(vals[-1])
        errors.append(lad.spread_bar(vals, solved.arith.eps))
    return values, errors, found[-1].stage


def _entrainment_point(solved, t):
    """The exact entrainment state at t ≤ t_e* (the library's closed forms)."""
    state = solved.av.entrainment.state_at(t)
    values, errors = [], []
    for est in (state.S, state.h, state.q, state.gamma_b, state.u_s):
        value = solved.number(est.value)
        values.append(value)
        errors.append(solved.number(est.error) + solved.rounding(value))
    return values, errors, "entrainment"


def _after_last_step(solved):
    """The rest state, each bar bounding the value left at the finest run's last step."""
    m, last = solved.m, solved.runs[-1].final
    values = [m.Sa.value] + [solved.number(0)] * 4
    errors = [m.Sa.error + abs(last.S - m.Sa.value)] + \
             [abs(getattr(last, k)) for k in Observables.FIELDS[1:]]
    return values, errors, "detrainment"


# --- the profiles ----------------------------------------------------------------------------
def _profiles(solved, profile_times, y):
    """ProfileEstimate of u(y) at ``profile_times``."""
    rows = [_profile_row(solved, float(t), y) for t in profile_times]
    dtype = float if solved.arith.name == "float64" else object
    return ProfileEstimate(np.asarray(profile_times, float), y,
                           np.array([r[0] for r in rows], dtype=dtype),
                           np.array([r[1] for r in rows], dtype=dtype))


def _profile_row(solved, t, y):
    m = solved.m
    if t <= float(m.te.value):
        return _bagnold_row(solved, t, y)
    zeros = [solved.number(0)] * len(y)
    if m.ta is not None and t >= float(m.ta.value):
        return zeros, zeros
    found = solved.found(t)
    if found is None:
        return zeros, [abs(solved.runs[-1].final.u_s)] * len(y)
    per_run = [run.profile(s, y) for run, s in zip(solved.runs, found, strict=True)]
    errors = [lad.spread_bar([p[k] for p in per_run], solved.arith.eps)
              for k in range(len(y))]
    return per_run[-1], errors


def _bagnold_row(solved, t, y):
    """u = (2/3)(h^{3/2} - y^{3/2}) (3.2) with the closed-form h(t); error h^{1/2} δh."""
    ctx = solved.av.ctx
    state = solved.av.entrainment.state_at(t)
    h, dh = state.h.value, state.h.error
    with ctx.workdps(solved.av.accuracy.working_dps):
        u = [2 * (h ** 1.5 - ctx.mpf(yk) ** 1.5) / 3 if yk <= h else ctx.mpf(0) for yk in y]
        du = [ctx.sqrt(h) * dh if yk <= h else ctx.mpf(0) for yk in y]
    values = [solved.number(v) for v in u]
    return values, [solved.number(e) + solved.rounding(v) for e, v in zip(du, values,
                                                                          strict=True)]


def method_record(runs):
    """The sidecar's "method" block of a spectral ladder."""
    fine = runs[-1]
    arith = fine.model.arith
    return {
        "name": "spectral",
        "description": "fixed layer eta=y/h, Chebyshev-Lobatto collocation in "
                       "zeta=eta^(3/2), u=h^(3/2) w, stretched time dt/dsigma=h^(3/2)/"
                       "(S_f-1)^(3/4), Radau IIA (order 2s-1) with embedded error control, "
                       "basal rule as the algebraic constraint (bypass: dh/dt=0; "
                       "detrainment: du/dy=0 at the base), switch and sample times landed "
                       "exactly, arrest from the expansion H ~ |dH/dt|(t_a-t); entrainment "
                       "and the start at t_e from the closed forms",
        "resolutions": [{"nodes": r.resolution.nodes, "tol": r.resolution.tol,
                         "stages": r.resolution.stages} for r in runs],
        "precision": ("IEEE double" if arith.name == "float64" else
                      f"MPFR residuals at {fine.dps} digits, double-precision linear "
                      "solves (iterative refinement)"),
        "error_bars": f"{lad.SAFETY:g} x the largest spread between the finest run and its "
                      f"two last refinements (nodes - {lad.NODES_STEP}, tol x "
                      f"{lad.TOL_FACTOR:g}) plus {lad.ROUNDING_ULPS} ulps; arrest: plus "
                      "the last change of its extrapolation",
    }
