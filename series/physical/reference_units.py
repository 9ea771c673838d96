"""Reference data in physical units: a :class:`~series.direct.reference.Reference` through the
scales of one scene (paper §2.3).

Every conversion is one of :class:`series.physical.dimensional.Scales` (t - t_f = T t*, h = H h*,
q = U H q*, u = U u*, θ = atan(tan θ_c + S_e S*) by (2.22), (2.32)); the basal shear rate uses
the scale U/H of (2.32f).  The failure time is t_f = 0.  An error bar is the dimensionless one
times the scale plus the value times the scale's own rounding (for θ: dθ/dS* times the error
plus one rounding of θ).  The files in physical units and the "dimensional" block of the
sidecar are written by :mod:`slump.series.app.output.reference_units`.
"""

from dataclasses import dataclass

import numpy as np
from slump.eigen.estimate import Estimate
from slump.series.direct.reference import FIELD_OF
from slump.series.physical import dimensional as dim
from slump.series.physical import scenes
from slump.series.quantities import names

#: (dimensionless column, dimensional name, unit, unit suffix of the CSV header).
SERIES_UNITS = (
    (names.S, names.THETA, "deg", "deg"),
    (names.H, names.H, "mm", "mm"),
    (names.Q, names.Q, "mm^2/s", "mm2_s"),
    (names.GAMMA_B, names.GAMMA_B, "1/s", "per_s"),
    (names.U_S, names.U_S, "mm/s", "mm_s"),
)


@dataclass(frozen=True)
class SceneScales:
    """The scene a reference is converted for: S_f*, its
    :class:`~series.physical.dimensional.Scales`
    and the shear-rate scale U/H (1/s, (2.32f))."""

    scene: scenes.Scene
    variant: object
    sf: object
    scales: dim.Scales
    shear: Estimate

    #: dimensionless column -> kind of conversion of :meth:`Scales.arrays`.
    KINDS = {names.S: "angle", names.H: "depth", names.Q: "discharge", names.U_S: "velocity",
             names.GAMMA_B: "shear_rate"}


def scene_scales(scene, variant=None):
    """S_f* and the scales of a loaded scene, as :mod:`series.physical.scenes` computes them (mean
    θ_f)."""
    sf, scales = scenes.brittleness_and_scales(scene)
    return SceneScales(scene, variant, sf, scales, scales.shear_scale())


@dataclass(frozen=True)
class DimensionalSeries:
    """Times (s), stages and, per row of SERIES_UNITS, dimensional values and error bars."""

    t: np.ndarray
    stage: tuple
    values: tuple
    errors: tuple


@dataclass(frozen=True)
class DimensionalProfiles:
    """u (mm/s) with error bars at times ``t`` (s, rows) and depths ``y`` (mm, columns)."""

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    u_error: np.ndarray


def dimensional_series(series, ss):
    """The reference time series in physical units."""
    pairs = [ss.scales.arrays(ss.KINDS[col], getattr(series.values, FIELD_OF[col]),
                              getattr(series.errors, FIELD_OF[col])) for col, *_ in SERIES_UNITS]
    t, _ = ss.scales.arrays("time", series.t, np.zeros_like(series.t))
    return DimensionalSeries(t, tuple(series.stage), tuple(p[0] for p in pairs),
                             tuple(p[1] for p in pairs))


def dimensional_profiles(prof, ss):
    """The reference velocity profiles in physical units."""
    sc = ss.scales
    u, u_err = sc.arrays("velocity", prof.u, prof.u_error)
    return DimensionalProfiles(sc.arrays("time", prof.t, np.zeros_like(prof.t))[0],
                               sc.arrays("depth", prof.y, np.zeros_like(prof.y))[0], u, u_err)
