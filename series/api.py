"""The Python API of slump: the functions ``import slump`` offers.

Each function reads its inputs exactly (:mod:`slump.eigen.inputs`), builds one
:class:`~slump.eigen.accuracy.Accuracy` from ``dps`` or ``rtol`` and returns a
small result object whose quantities are :class:`~slump.eigen.estimate.Estimate`
(``.value`` and ``.error``, printed by the enclosure rule).
"""

from dataclasses import dataclass, field

from slump.eigen.accuracy import Accuracy
from slump.eigen.estimate import Estimate
from slump.eigen.inputs import ExactReal, read_real

from .text_table import table_text

__all__ = ["RootsResult", "Mode", "CriticalResult", "roots", "critical", "avalanche",
           "table", "scene", "verify"]


@dataclass(frozen=True)
class Mode:
    """One root λ_n of K(λ) = 0 (3.25) with its coefficients C_n and C'_n (3.28);
    ``radius`` is the certified radius of a disc about ``lam`` holding exactly that
    root (None without certification)."""

    n: int
    lam: Estimate
    C: Estimate
    Cprime: Estimate
    radius: object = None


@dataclass(frozen=True, repr=False)
class RootsResult:
    """The first N roots of (3.25) for one S_f*, with the evidence of the count.

    ``count`` roots lie inside the circle |λ - centre| < ``contour_radius``
    (argument principle, equal to the Rouché count); ``count_proven`` says whether
    that count is a proof (ball arithmetic) or numerical evidence.
    """

    sf: ExactReal
    accuracy: Accuracy
    he: Estimate
    modes: tuple
    count: int
    centre: object
    contour_radius: object
    count_proven: bool = False
    evaluations: int = field(default=0, compare=False)

    def __len__(self):
        return len(self.modes)

    def __getitem__(self, k):
        return self.modes[k]

    def __repr__(self):
        head = (f"RootsResult(S_f*={self.sf}, {self.accuracy}, h_e*={self.he}, "
                f"{self.count} roots in |λ - {float(self.centre):g}| < "
                f"{float(self.contour_radius):.4g})")
        rows = [[m.n, str(m.lam), str(m.C), str(m.Cprime)]
                + ([] if m.radius is None else [str(m.radius)]) for m in self.modes]
        header = ["n", "lambda", "C", "C'"] + (["radius"] if self.modes and
                                                self.modes[0].radius is not None else [])
        return head + "\n" + table_text(rows, header)


def roots(sf, n, *, dps=None, rtol=None, certify=False):
    """The first ``n`` roots λ_n of K(λ) = 0 (paper (3.25)) with C_n and C'_n (3.28).

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf or float
        Failure slope S_f* > 1 (read exactly; a float by its shortest repr).
    n : int
        Number of roots, 1 … 400.
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (default 20 digits).
    certify : bool
        Add to each root the radius of a disc proven (Arb) to hold exactly that root.

    Returns
    -------
    RootsResult
        Roots ordered by real part (a conjugate pair as α + iβ, α − iβ), each with the
        absolute error of λ, C and C'.

    Examples
    --------
    >>> import slump
    >>> r = slump.roots("2.2", 2, dps=20)
    >>> print(r[0].lam.printed(12)["re"], r[0].lam.printed(12)["im"])
    1.05308208132 2.24119166027
    >>> r[0].lam.error < 1e-20
    True
    """
    from slump.eigen.certify import certify_roots
    from slump.eigen.projection import project
    from slump.eigen.roots import find_roots, roots_to_tolerance

    value = read_real(sf, "S_f*")
    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    if rtol is not None:
        rs = roots_to_tolerance(value.text, n, rtol)
    else:
        rs = find_roots(value.text, n, dps=accuracy.dps)
    modes = project(rs)
    radii = certify_roots(rs) if certify else [None] * len(rs.roots)
    out = tuple(Mode(n=root.n, lam=Estimate(root.value, root.error),
                     C=Estimate(C, eC), Cprime=Estimate(P, eP), radius=rad)
                for root, C, eC, P, eP, rad in zip(rs.roots, modes.C, modes.C_error,
                                                  modes.Cprime, modes.Cprime_error, radii))
    he_error = abs(rs.h) * 10.0 ** (-(rs.dps + 10))
    return RootsResult(sf=value, accuracy=accuracy, he=Estimate(rs.h, he_error), modes=out,
                       count=rs.count, centre=rs.centre, contour_radius=rs.radius,
                       evaluations=rs.evaluations)


@dataclass(frozen=True, repr=False)
class CriticalResult:
    """Critical damping (§3.2): S_f,crit*, λ_c, h_e*(S_c) and the Puiseux coefficients
    (a, b, c) of λ_{1,2} ≈ λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2}, ε = S_c − S_f*; with
    certification, ``radius_lambda`` and ``radius_sf`` bound a box proven to hold exactly
    one double root."""

    accuracy: Accuracy
    sf_crit: Estimate
    lambda_crit: Estimate
    he_crit: Estimate
    puiseux: tuple
    radius_lambda: object = None
    radius_sf: object = None

    def __repr__(self):
        rows = [["S_c", str(self.sf_crit)], ["lambda_c", str(self.lambda_crit)],
                ["h_e*(S_c)", str(self.he_crit)]]
        rows += [[f"puiseux {k}", str(c)] for k, c in zip("abc", self.puiseux)]
        if self.radius_sf is not None:
            rows += [["radius S_c", str(self.radius_sf)],
                     ["radius lambda_c", str(self.radius_lambda)]]
        return f"CriticalResult({self.accuracy})\n" + table_text(rows, ["quantity", "value"])


def critical(*, dps=None, rtol=None, certify=False):
    """The double root (λ_c, S_f,crit*) where λ_1 and λ_2 collide (paper §3.2).

    Parameters
    ----------
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (default 20 digits).
    certify : bool
        Prove (Krawczyk test in Arb) a box about (λ_c, S_c) holding one double root.

    Returns
    -------
    CriticalResult

    Examples
    --------
    >>> import slump
    >>> c = slump.critical(dps=30)
    >>> c.sf_crit.printed(12)["value"]
    '1.49760057461'
    """
    from slump.eigen.certify import certify_critical
    from slump.eigen.critical import find_critical

    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    cp = find_critical(accuracy.dps)
    box = certify_critical(cp) if certify else None
    return CriticalResult(
        accuracy=accuracy, sf_crit=Estimate(cp.sf_crit, cp.sf_error),
        lambda_crit=Estimate(cp.lambda_crit, cp.lambda_error),
        he_crit=Estimate(cp.he_crit, cp.he_error),
        puiseux=tuple(Estimate(c, e) for c, e in zip(cp.puiseux, cp.puiseux_error)),
        radius_lambda=None if box is None else box.radius_lambda,
        radius_sf=None if box is None else box.radius_sf)


def avalanche(sf, *, dps=None, rtol=None, variant="exact"):
    """One avalanche from failure to arrest (paper §3), computed lazily.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf or float
        Failure slope S_f* (read exactly; a float by its shortest repr).  S_f* ≤ 1 is
        the regime "none" (no avalanche).
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (default 20 digits).  With rtol the
        cheapest backend that meets it is chosen, and the achieved errors are checked.
    variant : {"exact", "paper"}
        "exact": t_d* is the first zero of the full-series γ*; "paper": the two-term
        shortcuts behind the paper's Table 2.

    Returns
    -------
    Avalanche
        With the quantities ``he, te, qe, td, Sd, qd, phi, psi, ta, Sa`` (Estimates, or
        None where the stage does not occur), ``regime``, ``sample(times)`` and
        ``profile(eta, t)``.

    Examples
    --------
    >>> import slump
    >>> av = slump.avalanche("3.0", dps=20)
    >>> av.regime
    'underdamped'
    >>> round(float(av.te.value), 10)
    0.6795990417
    """
    from slump.series.avalanche import Avalanche, solve

    value = read_real(sf, "S_f*")
    if rtol is not None:
        return solve(value.text, rtol, mode=variant)
    return Avalanche(value.text, dps=Accuracy.of(dps=dps).dps, mode=variant)


def table(sf_from, sf_to, points, n, *, dps=None, rtol=None, certify=False, executor=None,
          out=None):
    """Roots λ_n, C_n, C'_n on a grid of S_f* by continuation through critical damping.

    Parameters
    ----------
    sf_from, sf_to : str, int, Fraction, Decimal, mpf or float
        Ends of the grid, both > 1.
    points : int
        Number of grid points.
    n : int
        Roots per point.
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (default 20 digits).
    certify : bool
        Add the certified radius of every root.
    executor : concurrent.futures.Executor, optional
        Where the chunks run (default: a local process pool); e.g. a
        ``distributed.Client(...).get_executor()``.
    out : path, optional
        CSV file to write, and to resume from if it exists.

    Returns
    -------
    list of dict
        One row per (S_f*, n) in grid order.
    """
    import tempfile
    from pathlib import Path

    from slump.eigen.table import TableSpec, build_table

    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    spec = TableSpec(str(read_real(sf_from, "sf_from")), str(read_real(sf_to, "sf_to")),
                     points, n, accuracy.dps, certify, rtol=accuracy.rtol)
    if out is not None:
        return build_table(spec, out, executor=executor, progress=None)[0]
    with tempfile.TemporaryDirectory() as tmp:
        return build_table(spec, Path(tmp) / "table.csv", executor=executor, progress=None)[0]


def scene(path, variant=None):
    """The outputs a drum scene file (TOML, physical units, paper §5) asks for.

    Parameters
    ----------
    path : path
        The scene file (see ``papers/scenes/case1.toml``).
    variant : str, optional
        A named variant of the scene.

    Returns
    -------
    SceneResult
        The outputs with values, errors and units, and the stages that ran.
    """
    from slump.series.scenes import run_file

    return run_file(path, variant)


def verify(sf, *, dps=None):
    """The direct moving-boundary solver against the semi-analytic solution at S_f*.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf or float
        Failure slope S_f* > 1.
    dps : int, optional
        Digits of the semi-analytic solution (default 20).

    Returns
    -------
    list of Agreement
        Per milestone: the direct value with its Richardson error, the semi-analytic
        value, and whether they agree within the combined error.
    """
    from slump.series.avalanche import Avalanche
    from slump.series.direct.compare import against_semianalytic
    from slump.series.direct.summary import (
        DEFAULT_BASE,
        DEFAULT_LEVELS,
        ladder,
        milestones,
        solve_levels,
    )

    value = read_real(sf, "S_f*")
    trajs = solve_levels(float(value), ladder(DEFAULT_BASE, DEFAULT_LEVELS))
    av = Avalanche(value.text, dps=Accuracy.of(dps=dps).dps)
    return against_semianalytic(milestones(trajs), av)
