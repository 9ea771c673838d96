"""The files of a reference set in physical units: ``<stem>_dimensional.csv``,
``<stem>_profiles_dimensional.csv`` and the "dimensional" block of the JSON sidecar (with each
file's row count and SHA-256), from the conversions of
:mod:`slump.series.physical.reference_units`.
"""

from pathlib import Path

from slump.eigen.estimate import Estimate
from slump.series.app.files import write_csv
from slump.series.app.output.reference import _fmt, reference_stem
from slump.series.physical import dimensional as dim
from slump.series.physical.reference_units import (
    SERIES_UNITS,
    dimensional_profiles,
    dimensional_series,
)
from slump.series.quantities import names

_ERRORS = ("", names.ERROR_SUFFIX)
T_S, Y_MM = f"{names.T}_s", f"{names.Y}_mm"
SERIES_HEADER = (T_S, names.STAGE) + tuple(
    f"{name}{err}_{suffix}" for _, name, _, suffix in SERIES_UNITS for err in _ERRORS)
PROFILE_HEADER = (T_S, Y_MM, f"{names.U}_mm_s", f"{names.error_of(names.U)}_mm_s")
COLUMN_UNITS = {
    "series": {T_S: "s", names.STAGE: "", **{f"{name}{err}_{suffix}": unit
                                             for _, name, unit, suffix in SERIES_UNITS
                                             for err in _ERRORS}},
    "profiles": dict(zip(PROFILE_HEADER, ("s", "mm", "mm/s", "mm/s"), strict=True)),
}


def _series_rows(ds):
    for k, t in enumerate(ds.t):
        row = [_fmt(t), ds.stage[k]]
        for v, e in zip(ds.values, ds.errors, strict=True):
            row += [_fmt(v[k]), _fmt(e[k])]
        yield row


def _profile_rows(dp):
    for i, t in enumerate(dp.t):
        for j, y in enumerate(dp.y):
            yield [_fmt(t), _fmt(y), _fmt(dp.u[i, j]), _fmt(dp.u_error[i, j])]


def _given(value, unit):
    return None if value is None else {"value": float(value), "unit": unit or names.DIMENSIONLESS}


def parameters_record(ss):
    """The scene's physical parameters, with units (failure angle: the mean, as Table 3)."""
    s, b = ss.scene, ss.scene.brittleness
    return {
        "L": _given(s.drum.L, "mm"), "D": _given(s.drum.D, "mm"), "chi": _given(s.drum.chi, ""),
        "g": _given(s.drum.g, "mm/s^2"), "theta_c": _given(s.drum.theta_c, "deg"),
        "theta_f": _given(s.failure.mean, "deg"), "theta_f_std": _given(s.failure.std, "deg"),
        "W": _given(s.width, "mm"), "rotation_rate": _given(s.rotation_rate, "deg/s"),
        "brittleness": {"kind": b.kind, **_given(b.value, "deg" if b.kind == "theta_e" else "")},
        names.SF: _given(ss.sf, ""),
    }


def scales_record(ss):
    """H, T, U, S_e and the derived scales Q = U H, U/H, with their rounding errors (the
    value as the double nearest to it, the error rounded up)."""
    sc = ss.scales
    Se = Estimate(sc.Se, abs(sc.Se) * dim.context(sc.dps).eps)
    named = {"H": sc.H, "T": sc.T, "U": sc.U, "S_e": Se, "Q": sc.Q, "shear_rate": ss.shear}
    out = {}
    for k, q in named.items():
        value = float(q.value)
        bound = float(q.error + abs(q.value - value)) * (1 + 2.0**-50)  # covers the rounding
        out[k] = {"value": value, "error": bound, "unit": q.unit or names.DIMENSIONLESS}
    return out


def dimensional_record(ss, files, written=None):
    """The "dimensional" block of the JSON sidecar (``written``: {kind: (rows, sha256)})."""
    written = written or {}
    return {
        "scene": {"file": Path(ss.scene.path).name, "name": ss.scene.name,
                  "variant": ss.variant},
        "parameters": parameters_record(ss),
        "scales": scales_record(ss),
        "conversions": "t = t_f + T t* with t_f = 0; y, h = H (y*, h*); u = U u*; q = U H q*; "
                       "gamma_b = (U/H) gamma_b*; theta = atan(tan theta_c + S_e S*) "
                       "(paper (2.22), (2.29)-(2.32))",
        "error_bars": "dimensionless Richardson error times the scale plus value times the "
                      "scale's rounding; theta: (dtheta/dS*) S*_err plus one rounding of theta",
        "files": files,
        "rows": {k: v[0] for k, v in written.items()},
        "sha256": {k: v[1] for k, v in written.items()},
        "columns": COLUMN_UNITS,
    }


def write_dimensional(ref, ss, out_dir):
    """Write the two dimensional CSVs of ``ref`` into the existing directory ``out_dir``;
    return (paths, block)."""
    out = Path(out_dir)
    stem = reference_stem(ref.sf)
    series_path = out / f"{stem}_dimensional.csv"
    profile_path = out / f"{stem}_profiles_dimensional.csv"
    written = {
        "series": write_csv(series_path, SERIES_HEADER,
                            _series_rows(dimensional_series(ref.series, ss))),
        "profiles": write_csv(profile_path, PROFILE_HEADER,
                              _profile_rows(dimensional_profiles(ref.profiles, ss)))}
    block = dimensional_record(ss, {"series": series_path.name, "profiles": profile_path.name},
                               written)
    return (series_path, profile_path), block
