"""The Python API of slump: the functions ``import slump`` offers.

Each function reads its inputs once, exactly and before any work (:mod:`slump.eigen.inputs`:
strings, ints, Fractions, Decimals, mpf, floats and NumPy numbers), builds one
:class:`~slump.eigen.accuracy.Accuracy` from ``dps`` or ``rtol`` and returns a small result
object whose quantities are :class:`~slump.eigen.estimate.Estimate` (``.value`` and
``.error``, printed by the enclosure rule to the digits asked for, the digits the command
line prints).  Bad input raises :class:`~slump.eigen.errors.InputError` naming the Python
argument; :class:`~slump.eigen.errors.CheckFailed` means a numerical check failed.
"""

from __future__ import annotations

import os
from dataclasses import replace
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

from slump.eigen.accuracy import Accuracy
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.eigen.inputs import read_count, read_flag, read_real
from slump.eigen.validate import N_MAX, check_slope
from slump.series.app.results import CriticalResult, Mode, RootsResult, Verification
from slump.series.quantities import names

if TYPE_CHECKING:
    from slump.series.app.table import TableResult
    from slump.series.model.avalanche import Avalanche
    from slump.series.physical.scenes import SceneResult

__all__ = ["CriticalResult", "Mode", "RootsResult", "Verification", "avalanche", "critical",
           "read_table", "roots", "scene", "scenes", "table", "verify"]

#: digits beyond dps of the private context holding certified midpoints.
BALL_GUARD = 20

#: what a real input may be (an mpf, a NumPy number or a 0-d array are accepted too).
Real = Union[str, int, float, Fraction, Decimal, Any]
#: what a path may be.
PathLike = Union[str, "os.PathLike[str]"]


def _accuracy(dps, rtol, certify=False, n=None):
    """The one Accuracy of ``dps`` or ``rtol`` (both: InputError), certify checked."""
    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    if read_flag(certify, "certify"):
        from slump.eigen.certify import check_certify

        check_certify(rtol, n)
    return accuracy


def roots(sf: Real, n: int, *, dps: int | None = None, rtol: float | None = None,
          certify: bool = False) -> RootsResult:
    """The first ``n`` roots λ_n of K(λ) = 0 (paper (3.25)) with C_n and C'_n (3.28).

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf, float or NumPy number
        Failure slope 1 < S_f* ≤ 1e4 (read exactly; a float by its shortest repr).
    n : int
        Number of roots, 1 … 400 (an int or a NumPy integer).
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (not both; default 20 digits).
    certify : bool
        Prove the result (:func:`slump.eigen.certify.certified_roots`): each root in a
        Krawczyk disc (``Mode.radius``, ``Mode.ball``), C_n, C'_n and h_e* as balls of
        their closed forms, and the count of a circle holding them proven by the
        argument principle in ball arithmetic, so no root is missed.  Needs ``dps`` (not
        ``rtol``) and n ≤ 200.

    Returns
    -------
    RootsResult
        Roots ordered by real part (a conjugate pair as α + iβ, α − iβ), each with the
        absolute error of λ, C and C' (certified: proven radii); the same type certified
        or not (``.certified``); ``to_pandas()``, ``to_xarray()``.

    Raises
    ------
    InputError
        Bad sf, n, dps or rtol; ``certify`` with ``rtol`` or with n > 200.
    CheckFailed
        A check (certified: a step of the proof) failed.

    Examples
    --------
    >>> import slump
    >>> r = slump.roots("2.2", 2, dps=20)
    >>> print(r[0].lam.printed(12)["re"], r[0].lam.printed(12)["im"])
    1.05308208132 2.24119166027
    >>> r[0].lam.error < 1e-20
    True
    >>> c = slump.roots("2.2", 2, dps=20, certify=True)
    >>> c.certified, c[0].lam.error == c[0].radius, c[0].radius < 1e-19
    (True, True, True)
    """
    value = check_slope(read_real(sf, names.SF), names.SF, above_one=True)
    n = read_count(n, "n", 1, N_MAX)
    accuracy = _accuracy(dps, rtol, certify, n)
    if certify:
        return _certified_roots(value, accuracy, n)
    from slump.eigen.float64 import FLOAT64
    from slump.eigen.projection import project
    from slump.eigen.roots import find_roots, roots_to_tolerance

    if rtol is not None:
        rs = roots_to_tolerance(value, n, rtol)
    else:
        rs = find_roots(value, n, dps=accuracy.dps)
    if rs.ctx is not FLOAT64:  # what computed the roots: rtol may have moved to mpmath
        accuracy = replace(accuracy, backend="mpmath", dps=rs.dps)
    digits = accuracy.digits
    modes = project(rs)
    out = tuple(Mode(n=root.n, lam=Estimate(root.value, root.error, digits=digits),
                     C=Estimate(C, eC, digits=digits), Cprime=Estimate(P, eP, digits=digits))
                for root, C, eC, P, eP in zip(rs.roots, modes.C, modes.C_error,
                                              modes.Cprime, modes.Cprime_error))
    # h_e* (3.7): its difference to h_e* from S_f* read again at a second precision
    return RootsResult(sf=value, accuracy=accuracy, he=Estimate(rs.h, rs.h_error, digits=digits),
                       modes=out, count=rs.count, centre=rs.centre, contour_radius=rs.radius,
                       evaluations=rs.evaluations)


def _certified_roots(value, accuracy, n):
    """The RootsResult of the certified first ``n`` roots."""
    from slump.eigen.certify import as_estimate, certified_roots, mode_estimates

    cert = certified_roots(value, n, accuracy.dps)
    ctx, digits = accuracy.context(accuracy.dps + BALL_GUARD), accuracy.digits
    modes = []
    for m in cert.modes[:n]:
        lam, C, Cprime = (e.asked(digits) for e in mode_estimates(m, ctx))
        modes.append(Mode(n=m.n, lam=lam, C=C, Cprime=Cprime, radius=m.radius, ball=m.lam))
    return RootsResult(sf=value, accuracy=accuracy, he=as_estimate(cert.h, ctx).asked(digits),
                       modes=tuple(modes), count=cert.count.count, centre=cert.count.centre,
                       contour_radius=cert.radius, certified=cert.complete,
                       evaluations=cert.evaluations)


def critical(*, dps: int | None = None, rtol: float | None = None,
             certify: bool = False) -> CriticalResult:
    """The double root (λ_c, S_f,crit*) where λ_1 and λ_2 collide (paper §3.2).

    Parameters
    ----------
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (not both; default 20 digits).
    certify : bool
        Prove (Krawczyk test in Arb on E = ∂E/∂λ = 0 in (λ, S_f*)) a box about
        (λ_c, S_c) holding exactly one double root; needs ``dps`` (not ``rtol``).

    Returns
    -------
    CriticalResult
        The same type certified or not (``.certified``; the errors of S_c, λ_c, h_e*(S_c)
        then proven radii).

    Examples
    --------
    >>> import slump
    >>> c = slump.critical(dps=30)
    >>> c.sf_crit.printed(12)["value"]
    '1.49760057461'
    >>> p = slump.critical(dps=30, certify=True)
    >>> p.certified, p.sf_crit.error == p.radius_sf, p.radius_sf < 1e-30
    (True, True, True)
    """
    from slump.eigen.critical import find_critical

    accuracy = _accuracy(dps, rtol, certify)
    accuracy = replace(accuracy, backend="mpmath")  # the critical point has no float64 path
    digits = accuracy.digits
    cp = find_critical(accuracy.dps)
    puiseux = tuple(Estimate(c, e, digits=digits) for c, e in zip(cp.puiseux, cp.puiseux_error))
    if not certify:
        return CriticalResult(
            accuracy=accuracy, sf_crit=Estimate(cp.sf_crit, cp.sf_error, digits=digits),
            lambda_crit=Estimate(cp.lambda_crit, cp.lambda_error, digits=digits),
            he_crit=Estimate(cp.he_crit, cp.he_error, digits=digits), puiseux=puiseux)
    from slump.eigen.certify import as_estimate, certify_critical

    box = certify_critical(cp)
    ctx = accuracy.context(accuracy.dps + BALL_GUARD)
    return CriticalResult(
        accuracy=accuracy, sf_crit=Estimate(box.sf_crit, box.radius_sf, digits=digits),
        lambda_crit=Estimate(box.lambda_crit, box.radius_lambda, digits=digits),
        he_crit=as_estimate(box.he_crit, ctx).asked(digits), puiseux=puiseux, certified=True)


def avalanche(sf: Real, *, dps: int | None = None, rtol: float | None = None,
              variant: str = "exact", certify: bool = False) -> Avalanche:
    """One avalanche from failure to arrest (paper §3), computed lazily (or proven).

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf, float or NumPy number
        Failure slope S_f* ≤ 1e4 (read exactly; a float by its shortest repr).  S_f* ≤ 1
        is the regime "none" (no avalanche).
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (not both; default 20 digits).  With
        rtol the cheapest backend that meets it is chosen, and the achieved errors are
        checked.
    variant : {"exact", "paper"}
        "exact": t_d* is the first zero of the full-series γ*; "paper": the two-term
        shortcuts behind the paper's Table 2.
    certify : bool
        Prove every milestone (:func:`slump.series.proof.avalanche.certify_avalanche`):
        needs ``dps`` (not ``rtol``), ``variant="exact"`` and S_f* > S_c.

    Returns
    -------
    Avalanche
        The same type certified or not: the quantities ``he, te, qe, td, Sd, qd, phi, psi,
        ta, Sa`` (Estimates, or None where the stage does not occur), ``regime``,
        ``certified`` (then every error of a quantity is a proven radius and ``basis``
        says what each rests on), ``sample(times)``, ``profile(eta, t)`` and
        ``state_at(t)`` (estimates, also when certified: the result says so),
        ``to_pandas()``, ``to_xarray()``.

    Raises
    ------
    InputError
        Bad input; with ``certify``: ``rtol``, the paper variant or S_f* ≤ S_c.

    Examples
    --------
    >>> import slump
    >>> av = slump.avalanche("3.0", dps=20)
    >>> av.regime
    'underdamped'
    >>> round(av.te, 10)
    0.6795990417
    """
    from slump.series.model.avalanche import VARIANTS, Avalanche, solve

    value = check_slope(read_real(sf, names.SF), names.SF)
    accuracy = _accuracy(dps, rtol, certify)
    if variant not in VARIANTS:
        raise InputError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")
    if certify:
        return _certified_avalanche(value, accuracy, variant)
    if rtol is not None:
        return solve(value, accuracy.rtol, variant=variant)
    return Avalanche(value, dps=accuracy.dps, variant=variant)


def _certified_avalanche(value, accuracy, variant):
    from slump.series.model.avalanche import Avalanche
    from slump.series.proof.avalanche import certify_avalanche, check_underdamped

    if variant != "exact":
        raise InputError(f"certify proves the full-series solution (variant 'exact'), "
                         f"not the paper's two-term shortcuts (variant {variant!r})")
    check_underdamped(value)
    proof = certify_avalanche(value, dps=accuracy.dps)
    return Avalanche(value, dps=accuracy.dps, certificate=proof)


def _out_path(out):
    """``out`` as a Path a table file may be written to, or InputError."""
    if not isinstance(out, (str, os.PathLike)):
        raise InputError(f"out must be a path (str or os.PathLike), got {type(out).__name__} "
                         f"{out!r}")
    from slump.series.app.cli.common import check_out_file

    return check_out_file(out, "out")


def table(sf_from: Real, sf_to: Real, points: int, n: int, *, dps: int | None = None,
          rtol: float | None = None, certify: bool = False, executor: Any = None,
          out: PathLike | None = None) -> TableResult:
    """Roots λ_n, C_n, C'_n on a grid of S_f* by continuation through critical damping.

    Parameters
    ----------
    sf_from, sf_to : str, int, Fraction, Decimal, mpf, float or NumPy number
        Ends of the grid, both in (1, 1e4].
    points : int
        Number of grid points, 1 … 100 000.
    n : int
        Roots per point, 1 … 400.
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (not both; default 20 digits).
    certify : bool
        Prove every row (:func:`slump.eigen.certify.certify_first` at each S_f*): the
        errors become proven radii and the first ``n`` roots are proven to be all the
        roots in a circle (column ``proven``); needs ``dps`` (not ``rtol``), n ≤ 200.
    executor : concurrent.futures.Executor, optional
        Where the chunks run (default: a local process pool); e.g. a
        ``distributed.Client(...).get_executor()``.
    out : str or path, optional
        CSV file to write, and to resume from if it exists.

    Returns
    -------
    TableResult
        The rows in grid order (``rows``: dicts of the printed decimal strings), the file
        ``path`` (None without ``out``), ``to_pandas()`` (float columns, or
        ``decimal=True`` for the strings) and ``to_xarray()``; ``slump.read_table(path)``
        reads a table file back.
    """
    import tempfile

    from slump.series.app.table import POINTS_MAX, TableSpec, build_table

    ends = [check_slope(read_real(x, name), name, above_one=True)
            for x, name in ((sf_from, "sf_from"), (sf_to, "sf_to"))]
    points = read_count(points, "points", 1, POINTS_MAX)
    n = read_count(n, "n", 1, N_MAX)
    accuracy = _accuracy(dps, rtol, certify, n)
    spec = TableSpec(ends[0].text, ends[1].text, points, n, accuracy.dps, bool(certify),
                     rtol=accuracy.rtol)
    spec.grid()  # a bad grid fails here, before any file is touched
    if out is not None:
        return build_table(spec, _out_path(out), executor=executor, progress=None,
                           what="out", digits=accuracy.digits)
    with tempfile.TemporaryDirectory() as tmp:
        result = build_table(spec, Path(tmp) / "table.csv", executor=executor, progress=None,
                             what="out", digits=accuracy.digits)
    return replace(result, path=None)


def read_table(path: PathLike) -> TableResult:
    """A table file written by :func:`table` or ``slump table`` (also of an earlier format
    whose only change is names), as a :class:`~slump.series.app.table.TableResult`."""
    from slump.series.app.table import read_table as read

    if not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path must be a path (str or os.PathLike), got {path!r}")
    return read(path)


def scenes() -> list[str]:
    """The names of the scenes shipped with slump (``slump.scene(name)`` runs one)."""
    from slump.series.physical.scenes import shipped

    return shipped()


def scene(name: PathLike, variant: str | None = None) -> SceneResult:
    """The outputs a drum scene (TOML, physical units, paper §5) asks for.

    Parameters
    ----------
    name : str or path
        A shipped scene by name (:func:`scenes`: ``"case1"`` …) or a scene file.
    variant : str, optional
        A named variant of the scene (its ``[variants.NAME]``).

    Returns
    -------
    SceneResult
        The outputs with values, errors and units, and the stages that ran;
        ``to_pandas()``, ``to_xarray()``.
    """
    from slump.series.physical.scenes import find, run_file

    if not isinstance(name, (str, os.PathLike)):
        raise InputError(f"name must be a scene name or a path, got {name!r}")
    if variant is not None and not isinstance(variant, str):
        raise InputError(f"variant must be a string, got {variant!r}")
    return run_file(find(name), variant)


def verify(sf: Real, *, dps: int | None = None, method: str = "spectral") -> Verification:
    """The full moving-boundary problem solved directly against the semi-analytic solution.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf, float or NumPy number
        Failure slope S_f*, with S_f* − 1 ≥ 1e-6 (the direct solvers work in doubles) and
        S_f* ≤ 1e4; checked on the exact value before any work.
    dps : int, optional
        Digits of the semi-analytic solution (default 20).
    method : {"spectral", "bdf2"}
        The direct solver: spectral collocation with Radau IIA in doubles from t_e* (error
        bars from three runs, :mod:`slump.series.direct.spectral_run`) or the BDF2 ladder
        from rest (Richardson error bars), the independent check.

    Returns
    -------
    Verification
        Per milestone: the direct value with its error bar, the semi-analytic value with its
        own, and whether they agree within the combined error; ``to_pandas()``,
        ``to_xarray()``.
    """
    from fractions import Fraction

    from slump.series.app.cli.direct_options import SF_EXCESS_MIN
    from slump.series.direct.compare import against_semianalytic
    from slump.series.model.avalanche import Avalanche

    if method not in ("spectral", "bdf2"):
        raise InputError(f"method must be 'spectral' or 'bdf2', got {method!r}")
    value = check_slope(read_real(sf, names.SF), names.SF, above_one=True)
    if value.fraction - 1 < Fraction(repr(SF_EXCESS_MIN)):
        raise InputError(f"the direct solvers work in IEEE double and need sf - 1 >= "
                         f"{SF_EXCESS_MIN:g}, got sf = {value}")
    accuracy = Accuracy.of(dps=dps)
    av = Avalanche(value, dps=accuracy.dps)
    return Verification(sf=value, milestones=against_semianalytic(_direct(value, method), av))


def _direct(value, method):
    """The direct milestones of the exact S_f* ``value`` by ``method``."""
    if method == "spectral":
        from slump.series.direct.spectral_ladder import (
            ladder_of,
            solve_ladder,
            spectral_milestones,
        )

        return spectral_milestones(solve_ladder(value, ladder_of()))
    from slump.series.direct.summary import (
        DEFAULT_BASE,
        DEFAULT_LEVELS,
        ladder,
        milestones,
        solve_levels,
    )

    return milestones(solve_levels(float(value), ladder(DEFAULT_BASE, DEFAULT_LEVELS)))
