"""Scenes: a drum, its grains and angles in a TOML file, and the outputs wanted.

A scene is read and checked completely by :func:`load` (bad input raises
:class:`~slump.eigen.errors.InputError` naming the file and the key) and computed by
:func:`run`, which touches only the stages the requested outputs need.  The paper's test
cases ship with the package (:mod:`.examples`): :func:`shipped` lists them and
:func:`find` finds one by name.  The result
lists the stages and effects that ran.  Modules: :mod:`.schema` (sections, units,
limits), :mod:`.model` (the checked scene), :mod:`.outputs` (the computations),
:mod:`.io` (tables, result).

File layout (units are part of the value, one blank between number and unit:
``"500 mm"``, ``"23.7 deg"``)::

    [scene]    name, description?
    [drum]     L, or R and l; W? (recorded only); rotation_rate? (Ω)
    [grains]   D; chi? (default 1, §5.1); g? (default "9.81 m/s^2")
    [angles]   theta_c; exactly one of theta_e, Theta_e (5.5), S_f
    [failure]  theta_f, or distribution = "normal" with mean, std, seed?
    [outputs]  want = [names of OUTPUTS or ALIASES]
    [theta_history]  samples?          [sawtooth]  avalanches, sample_interval,
    [solver]   dps? (default 20)                   noise?, seed?, curve_samples?
    [paper]    printed values, compared by papers.table3 / papers.table4; not used here

With ``Theta_e`` or ``S_f`` the brittleness is constant, S_f* = 1/Θ_e (§5.1), and the
slope scale follows from θ_f by inverting (2.37): S_e = (tan θ_f − tan θ_c)/S_f*.
With ``theta_e`` the brittleness is (2.37) of the three angles.  Single-avalanche
outputs use the mean failure angle of a distribution (as Table 3 does).  Limits: see
:mod:`.schema` (lengths up to 1e9 mm, angles in (0, 90) deg, S_f* <= 1e4, ...).
"""

from slump.series.physical.scenes.catalogue import find, shipped
from slump.series.physical.scenes.io import SceneResult, Table, tables
from slump.series.physical.scenes.model import SCENE_MAX, Brittleness, Failure, Scene, load
from slump.series.physical.scenes.outputs import (
    ALIASES,
    NUMPY_CTX,
    OUTPUTS,
    brittleness_and_scales,
    curve,
    run,
    run_file,
)
from slump.series.physical.scenes.schema import SECTIONS, UNITS

__all__ = ["ALIASES", "Brittleness", "Failure", "NUMPY_CTX", "OUTPUTS", "SCENE_MAX", "SECTIONS",
           "Scene", "SceneResult", "Table", "UNITS", "brittleness_and_scales", "curve", "find",
           "load", "run", "run_file", "shipped", "tables"]
