"""Reference solutions for other solvers: Richardson-estimated time series and velocity profiles.

``compute_reference`` runs the direct solver on a ladder of resolutions and samples, at the same
times on every level, the slope S, thickness h, discharge q = ∫_0^h u dy ((2.33)), basal shear
rate γ = -∂_y u(h) ((2.36)) and surface velocity u(0), plus profiles u(y) at chosen times.  Each
value carries the pointwise Richardson error of the finest level (design order 2).
``write_reference`` stores two CSV files and a JSON sidecar (format in the README).
"""

import csv
import json
import math
import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
from slump.eigen.errors import InputError

from .observables import Observables, profile, sample
from .richardson import richardson_array
from .solver import DEFAULT_CONTROLS
from .summary import DEFAULT_BASE, Milestones, ladder, milestones, solve_levels

SERIES_COLUMNS = ("S", "h", "q", "gamma_b", "u_s")
FIELD_OF = dict(zip(SERIES_COLUMNS, Observables.FIELDS, strict=True))
FORMAT_VERSION = 1
REFERENCE_LEVELS = 4


@dataclass(frozen=True)
class SeriesEstimate:
    """Sampled observables (``values``) and their error bars (``errors``) at times ``t``."""

    t: np.ndarray
    stage: tuple
    values: Observables
    errors: Observables


@dataclass(frozen=True)
class ProfileEstimate:
    """u(y) at times ``t`` (rows) and depths ``y`` (columns), with error bars."""

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    u_err: np.ndarray


@dataclass(frozen=True)
class Reference:
    """Everything a reference file set holds."""

    sf: float
    milestones: Milestones
    series: SeriesEstimate
    profiles: ProfileEstimate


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


def _version(name):
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "unknown"


def metadata_record(ref, files):
    """The JSON sidecar: model, parameters, method, precision, versions, error bars, columns."""
    return {
        "format": "slump-reference", "format_version": FORMAT_VERSION,
        "model": "dimensionless avalanche model, paper (2.33)-(2.37) with basal rule (2.10)-(2.12)",
        "parameters": {"sf": ref.sf},
        "method": {
            "name": "direct",
            "description": "fixed layer eta=y/h, uniform grid in s=eta^(3/4), u=h^(3/2) w, "
                           "stretched time dt/dsigma=h^(3/2)/(S_f-1)^(3/4), BDF2, active-set "
                           "basal rule with exact switch landing, arrest by extinction law",
            "resolutions": [{"n": r.n, "dsigma": r.dsigma} for r in ref.milestones.resolutions],
        },
        "precision": "IEEE double; Newton tolerance 1e-12 relative",
        "error_bars": "pointwise Richardson: |f_fine - f_next| / 3 for the extrapolated value "
                      "(design order 2, observed order checked on the milestones); milestones: "
                      "change of the extrapolant between the last two level pairs",
        "versions": {"slump": _version("slump"), "numpy": np.__version__,
                     "scipy": _version("scipy"), "python": platform.python_version()},
        "milestones": ref.milestones.as_dict(),
        "files": files,
        "columns": {
            "series": ["t", "stage"] + [c + s for c in SERIES_COLUMNS for s in ("", "_err")],
            "profiles": ["t", "y", "u", "u_err"],
        },
        "units": "dimensionless (2.32); t from failure, y depth below the free surface",
    }


def _fmt(v):
    return repr(float(v)) if math.isfinite(v) else "nan"


def reference_stem(sf):
    """The file stem ``sf<X>`` shared by every file of one reference set."""
    return f"sf{sf:g}"


def write_reference(ref, out_dir, extra=None):
    """Write ``sf<X>_series.csv``, ``sf<X>_profiles.csv`` and ``sf<X>.json``; return the paths.

    ``extra`` maps further sidecar keys to their blocks (e.g. "dimensional")."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = reference_stem(ref.sf)
    series_path, profile_path = out / f"{stem}_series.csv", out / f"{stem}_profiles.csv"
    _write_series(ref.series, series_path)
    _write_profiles(ref.profiles, profile_path)
    meta = metadata_record(ref, {"series": series_path.name, "profiles": profile_path.name})
    meta.update(extra or {})
    json_path = out / f"{stem}.json"
    json_path.write_text(json.dumps(meta, indent=2) + "\n")
    return series_path, profile_path, json_path


def _write_series(series, path):
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["t", "stage"] + [c + s for c in SERIES_COLUMNS for s in ("", "_err")])
        for k, t in enumerate(series.t):
            row = [_fmt(t), series.stage[k]]
            for col in SERIES_COLUMNS:
                field = FIELD_OF[col]
                row += [_fmt(getattr(series.values, field)[k]),
                        _fmt(getattr(series.errors, field)[k])]
            writer.writerow(row)


def _write_profiles(prof, path):
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["t", "y", "u", "u_err"])
        for i, t in enumerate(prof.t):
            for j, y in enumerate(prof.y):
                writer.writerow([_fmt(t), _fmt(y), _fmt(prof.u[i, j]), _fmt(prof.u_err[i, j])])


@dataclass(frozen=True)
class SeriesTable:
    """A time-series CSV read back: times and, per present column, values (errors or None)."""

    t: np.ndarray
    columns: tuple
    values: tuple
    errors: tuple


def read_series(path):
    """Read a series CSV in the reference format (``t`` and any of the value columns)."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows or "t" not in rows[0]:
        raise InputError(f"{path}: no 't' column or no rows")
    present = tuple(c for c in SERIES_COLUMNS if c in rows[0])
    if not present:
        raise InputError(f"{path}: none of the columns {', '.join(SERIES_COLUMNS)}")
    try:
        t = np.array([float(r["t"]) for r in rows])
        values = tuple(np.array([float(r[c]) for r in rows]) for c in present)
        errors = tuple(np.array([float(r[c + "_err"]) for r in rows])
                       if c + "_err" in rows[0] else None for c in present)
    except ValueError as exc:
        raise InputError(f"{path}: unreadable number ({exc})") from exc
    return SeriesTable(t, present, values, errors)
