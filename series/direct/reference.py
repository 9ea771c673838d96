"""Reference solutions for other solvers: Richardson-estimated time series and velocity profiles.

``compute_reference`` runs the direct solver on a ladder of resolutions and samples, at the same
times on every level, the slope S, thickness h, discharge q = ∫_0^h u dy ((2.33)), basal shear
rate γ = -∂_y u(h) ((2.36)) and surface velocity u(0), plus profiles u(y) at chosen times.  Each
value carries the pointwise Richardson error of the finest level (design order 2).
The files of a reference set (two CSV files and a JSON sidecar, format in the README) are
written and read back by :mod:`slump.series.app.output.reference`; ``to_pandas()`` and
``to_xarray()`` give the series and profiles to the ecosystem (names of
:mod:`slump.series.quantities.names`).
"""

from dataclasses import dataclass

import numpy as np
from slump.series.quantities import frames, names

from .observables import Observables, profile, sample
from .richardson import richardson_array
from .solver import DEFAULT_CONTROLS
from .summary import DEFAULT_BASE, Milestones, ladder, milestones, solve_levels

SERIES_COLUMNS = names.STATE
FIELD_OF = dict(zip(SERIES_COLUMNS, Observables.FIELDS, strict=True))
REFERENCE_LEVELS = 4


@dataclass(frozen=True)
class SeriesEstimate:
    """Sampled observables (``values``) and their error bars (``errors``) at times ``t``."""

    t: np.ndarray
    stage: tuple
    values: Observables
    errors: Observables

    def columns(self):
        """{name: array}: t, stage, then each observable and its error (names.STATE)."""
        out = {names.T: np.asarray(self.t, float), names.STAGE: np.array(self.stage)}
        for col in SERIES_COLUMNS:
            out[col] = np.asarray(getattr(self.values, FIELD_OF[col]), float)
            out[names.error_of(col)] = np.asarray(getattr(self.errors, FIELD_OF[col]), float)
        return out

    def to_pandas(self):
        """One row per time (needs pandas)."""
        return frames.data_frame(self.columns())

    def to_xarray(self, **attrs):
        """A CF-style Dataset along ``t`` (needs xarray)."""
        return frames.along(names.T, self.columns(), **attrs)


@dataclass(frozen=True)
class ProfileEstimate:
    """u(y) at times ``t`` (rows) and depths ``y`` (columns), with error bars."""

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    u_error: np.ndarray

    def to_pandas(self):
        """One row per (t, y) (needs pandas)."""
        t, y = np.meshgrid(self.t, self.y, indexing="ij")
        return frames.data_frame({names.T: t.ravel(), names.Y: y.ravel(),
                                  names.U: np.asarray(self.u).ravel(),
                                  names.error_of(names.U): np.asarray(self.u_error).ravel()})

    def to_xarray(self, **attrs):
        """A CF-style Dataset of u and its error on the coordinates (t, y) (needs xarray)."""
        dims = (names.T, names.Y)
        return frames.dataset({names.T: ((names.T,), np.asarray(self.t, float)),
                               names.Y: ((names.Y,), np.asarray(self.y, float))},
                              {names.U: (dims, np.asarray(self.u, float)),
                               names.error_of(names.U): (dims, np.asarray(self.u_error, float))},
                              **attrs)


#: the sidecar's "method" block of the BDF2 ladder.
BDF2_METHOD = {
    "name": "bdf2",
    "description": "fixed layer eta=y/h, uniform grid in s=eta^(3/4), u=h^(3/2) w, "
                   "stretched time dt/dsigma=h^(3/2)/(S_f-1)^(3/4), BDF2, active-set "
                   "basal rule with exact switch landing, arrest by extinction law",
    "precision": "IEEE double; Newton tolerance 1e-12 relative; values are the doubles "
                 "computed, written by their shortest round-trip decimal",
    "error_bars": "pointwise Richardson: |f_fine - f_next| / 3 for the extrapolated value "
                  "(design order 2, observed order checked on the milestones); milestones: "
                  "change of the extrapolant between the last two level pairs",
}


@dataclass(frozen=True)
class Reference:
    """Everything a reference file set holds; ``method`` is the sidecar's method block
    (None: the BDF2 ladder of :data:`BDF2_METHOD`, with the milestones' resolutions)."""

    sf: float
    milestones: Milestones
    series: SeriesEstimate
    profiles: ProfileEstimate
    method: dict | None = None

    def method_record(self):
        if self.method is not None:
            return self.method
        return {**BDF2_METHOD, "resolutions": [{"n": r.n, "dsigma": r.dsigma}
                                               for r in self.milestones.resolutions]}


def default_times(m, count=241):
    """Uniform times from failure to 10 % past arrest (or to 4 t_e without arrest)."""
    end = 1.1 * m.ta.value if m.ta is not None else 4.0 * m.te.value
    return np.round(np.linspace(0.0, end, count), 6)


def default_profile_times(m):
    """Mid-entrainment, t_e, mid-bypass, t_d, mid-detrainment (rounded to 1e-3)."""
    te = m.te.value
    times = [0.5 * te, te]
    if m.td is not None:
        times += [0.5 * (te + m.td.value), m.td.value]
        if m.ta is not None:
            times.append(0.5 * (m.td.value + m.ta.value))
    return np.round(times, 3)


def sample_levels(trajs, times):
    """Pointwise Richardson estimates of the observables at ``times`` (the stage of the finest)."""
    samples = [sample(t, times) for t in trajs]
    fields = {}
    for name in Observables.FIELDS:
        fields[name] = richardson_array([getattr(s, name) for s in samples])
    values = Observables(samples[-1].t, **{k: v.value for k, v in fields.items()},
                         stage=samples[-1].stage)
    errors = Observables(samples[-1].t, **{k: v.error for k, v in fields.items()},
                         stage=samples[-1].stage)
    return SeriesEstimate(samples[-1].t, samples[-1].stage, values, errors)


def profile_levels(trajs, times, y):
    """Richardson estimates of u(y) at each of ``times``."""
    rows = [richardson_array([profile(tr, t, y) for tr in trajs]) for t in times]
    return ProfileEstimate(np.asarray(times, float), np.asarray(y, float),
                           np.array([r.value for r in rows]), np.array([r.error for r in rows]))


def build_reference(sf, trajs, m, times=None, profile_times=None, y=None):
    """Sample a solved ladder ``trajs`` with milestones ``m``; defaults as in ``default_times``,
    ``default_profile_times`` and 43 depths from 0 to 1.05 h_e."""
    times = default_times(m) if times is None else np.asarray(times, float)
    profile_times = default_profile_times(m) if profile_times is None else profile_times
    y = np.round(np.linspace(0.0, 1.05 * m.he.value, 43), 6) if y is None else y
    return Reference(float(sf), m, sample_levels(trajs, times),
                     profile_levels(trajs, profile_times, y))


def compute_reference(sf, resolutions=None, controls=DEFAULT_CONTROLS, **sampling):
    """Solve the ladder (default: 4 levels from n=20, dσ=0.04) and sample it."""
    resolutions = resolutions or ladder(DEFAULT_BASE, REFERENCE_LEVELS)
    trajs = solve_levels(sf, resolutions, controls)
    return build_reference(sf, trajs, milestones(trajs), **sampling)
