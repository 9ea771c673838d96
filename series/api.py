"""The Python API of slump: the functions ``import slump`` offers.

Each function reads its inputs exactly (:mod:`slump.eigen.inputs`), builds one
:class:`~slump.eigen.accuracy.Accuracy` from ``dps`` or ``rtol`` and returns a
small result object whose quantities are :class:`~slump.eigen.estimate.Estimate`
(``.value`` and ``.error``, printed by the enclosure rule).
"""

from dataclasses import dataclass, field, replace

import mpmath
from slump.eigen.accuracy import Accuracy
from slump.eigen.enclose import format_error
from slump.eigen.estimate import Estimate
from slump.eigen.float64 import FLOAT64
from slump.eigen.inputs import ExactReal, read_real

from .text_table import table_text

__all__ = ["RootsResult", "Mode", "CriticalResult", "roots", "critical", "avalanche",
           "table", "scene", "verify"]


#: digits beyond dps of the private context holding certified midpoints.
_BALL_GUARD = 20
#: digits of the mpmath starting points of a certificate (Newton's method in Arb
#: refines them to the digits asked for).
_START_DPS = 15


def _context(dps):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


@dataclass(frozen=True)
class Mode:
    """One root λ_n of K(λ) = 0 (3.25) with its coefficients C_n and C'_n (3.28).

    Certified (``radius`` not None): ``ball`` is the Arb box proven to hold exactly this
    root, ``radius`` (an mpf) the radius of a disc about ``lam.value`` (the box's exact
    midpoint) holding it, and ``lam.error`` = ``radius``; ``C.error`` and
    ``Cprime.error`` are proven bounds too, so every printed value ± error contains
    the ball (``print(ball)`` shows it at flint's current precision, not its own).
    Uncertified, the errors are estimates and ``ball`` is None."""

    n: int
    lam: Estimate
    C: Estimate
    Cprime: Estimate
    radius: object = None
    ball: object = field(default=None, compare=False, repr=False)

    @property
    def proven(self):
        return self.radius is not None


@dataclass(frozen=True, repr=False)
class RootsResult:
    """The first N roots of (3.25) for one S_f*, with the evidence of the count.

    ``count`` roots lie inside the circle |λ - centre| < ``contour_radius``
    (argument principle, equal to the Rouché count); ``count_proven`` says whether
    that count is a proof (ball arithmetic, :mod:`slump.eigen.count`, with ``certify``)
    or numerical evidence.  Certified, the count includes every root up to the circle
    (often more than the ``n`` asked for) and every error is a proven radius.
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
                f"{float(self.contour_radius):.4g}"
                f"{', proven' if self.count_proven else ''})")
        rows = [[m.n, str(m.lam), str(m.C), str(m.Cprime)]
                + ([] if m.radius is None else [format_error(m.radius)]) for m in self.modes]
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
        Prove the result (:func:`slump.eigen.certify.certify_first`): each root in a
        Krawczyk disc (``Mode.radius``, ``Mode.ball``), C_n, C'_n and h_e* as balls of
        their closed forms, and the count of a circle holding them proven by the
        argument principle in ball arithmetic (``count_proven``), so no root is
        missed.  Needs ``dps`` (not ``rtol``) and n ≤ 200.

    Returns
    -------
    RootsResult
        Roots ordered by real part (a conjugate pair as α + iβ, α − iβ), each with the
        absolute error of λ, C and C' (certified: proven radii).

    Raises
    ------
    InputError
        Bad S_f*, n, dps or rtol; ``certify`` with ``rtol`` or with n > 200.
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
    >>> c.count_proven, c[0].lam.error == c[0].radius, c[0].radius < 1e-19
    (True, True, True)
    """
    from slump.eigen.certify import check_certify
    from slump.eigen.projection import project
    from slump.eigen.roots import find_roots, roots_to_tolerance

    value = read_real(sf, "S_f*")
    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    if certify:
        check_certify(rtol, n)
        # starting points only: two roots more, so that the list ends past a pair
        start = find_roots(value.text, n + 2, dps=_START_DPS)
        return _certified_roots(value, accuracy, start, n)
    if rtol is not None:
        rs = roots_to_tolerance(value.text, n, rtol)
    else:
        rs = find_roots(value.text, n, dps=accuracy.dps)
    if rs.ctx is not FLOAT64:  # what computed the roots: rtol may have moved to mpmath
        accuracy = replace(accuracy, backend="mpmath", dps=rs.dps)
    modes = project(rs)
    out = tuple(Mode(n=root.n, lam=Estimate(root.value, root.error),
                     C=Estimate(C, eC), Cprime=Estimate(P, eP))
                for root, C, eC, P, eP in zip(rs.roots, modes.C, modes.C_error,
                                              modes.Cprime, modes.Cprime_error))
    # h_e* (3.7) in doubles: a few ulps, and the rounding of S_f* to a double
    he_error = abs(rs.h) * (8 * FLOAT64.eps if rs.ctx is FLOAT64 else 10.0 ** -(rs.dps + 10))
    return RootsResult(sf=value, accuracy=accuracy, he=Estimate(rs.h, he_error), modes=out,
                       count=rs.count, centre=rs.centre, contour_radius=rs.radius,
                       evaluations=rs.evaluations)


def _certified_roots(value, accuracy, rs, n):
    """The RootsResult of the certified first ``n`` roots, from the mpmath roots ``rs``
    (at least n + 1 of them) as starting points."""
    from slump.eigen.certify import as_estimate, certify_first, mode_estimates

    cert = certify_first(value, [r.value for r in rs.roots], n, accuracy.dps)
    ctx = _context(accuracy.dps + _BALL_GUARD)
    modes = []
    for m in cert.modes[:n]:
        lam, C, Cprime = mode_estimates(m, ctx)
        modes.append(Mode(n=m.n, lam=lam, C=C, Cprime=Cprime, radius=m.radius, ball=m.lam))
    return RootsResult(sf=value, accuracy=accuracy, he=as_estimate(cert.h, ctx),
                       modes=tuple(modes),
                       count=cert.count.count, centre=cert.count.centre,
                       contour_radius=cert.radius, count_proven=cert.complete,
                       evaluations=rs.evaluations)


@dataclass(frozen=True, repr=False)
class CriticalResult:
    """Critical damping (§3.2): S_f,crit*, λ_c, h_e*(S_c) and the Puiseux coefficients
    (a, b, c) of λ_{1,2} ≈ λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2}, ε = S_c − S_f*.

    Certified (``proven``): a box |λ − λ_c| ≤ ``radius_lambda``, |S_f* − S_c| ≤
    ``radius_sf`` is proven (Krawczyk, Arb) to hold exactly one double root, the
    errors of ``sf_crit`` and ``lambda_crit`` are those radii and ``he_crit`` is the
    ball of h_e* (3.7) over the S_c interval; the Puiseux coefficients stay estimates."""

    accuracy: Accuracy
    sf_crit: Estimate
    lambda_crit: Estimate
    he_crit: Estimate
    puiseux: tuple
    radius_lambda: object = None
    radius_sf: object = None

    @property
    def proven(self):
        return self.radius_sf is not None

    def __repr__(self):
        rows = [["S_c", str(self.sf_crit)], ["lambda_c", str(self.lambda_crit)],
                ["h_e*(S_c)", str(self.he_crit)]]
        rows += [[f"puiseux {k}", str(c)] for k, c in zip("abc", self.puiseux)]
        head = f"CriticalResult({self.accuracy}{', proven box' if self.proven else ''})"
        return head + "\n" + table_text(rows, ["quantity", "value"])


def critical(*, dps=None, rtol=None, certify=False):
    """The double root (λ_c, S_f,crit*) where λ_1 and λ_2 collide (paper §3.2).

    Parameters
    ----------
    dps, rtol : int or float, optional
        Significant digits, or a relative tolerance (default 20 digits).
    certify : bool
        Prove (Krawczyk test in Arb on E = ∂E/∂λ = 0 in (λ, S_f*)) a box about
        (λ_c, S_c) holding exactly one double root; needs ``dps`` (not ``rtol``).

    Returns
    -------
    CriticalResult

    Examples
    --------
    >>> import slump
    >>> c = slump.critical(dps=30)
    >>> c.sf_crit.printed(12)["value"]
    '1.49760057461'
    >>> p = slump.critical(dps=30, certify=True)
    >>> p.proven, p.sf_crit.error == p.radius_sf, p.radius_sf < 1e-30
    (True, True, True)
    """
    from slump.eigen.certify import as_estimate, certify_critical, check_certify
    from slump.eigen.critical import find_critical

    accuracy = Accuracy.of(dps=dps, rtol=rtol)
    if certify:
        check_certify(rtol)
    accuracy = replace(accuracy, backend="mpmath")  # the critical point has no float64 path
    cp = find_critical(accuracy.dps)
    puiseux = tuple(Estimate(c, e) for c, e in zip(cp.puiseux, cp.puiseux_error))
    if not certify:
        return CriticalResult(
            accuracy=accuracy, sf_crit=Estimate(cp.sf_crit, cp.sf_error),
            lambda_crit=Estimate(cp.lambda_crit, cp.lambda_error),
            he_crit=Estimate(cp.he_crit, cp.he_error), puiseux=puiseux)
    box = certify_critical(cp)
    return CriticalResult(
        accuracy=accuracy, sf_crit=Estimate(box.sf_crit, box.radius_sf),
        lambda_crit=Estimate(box.lambda_crit, box.radius_lambda),
        he_crit=as_estimate(box.he_crit, _context(accuracy.dps + _BALL_GUARD)),
        puiseux=puiseux, radius_lambda=box.radius_lambda, radius_sf=box.radius_sf)


def avalanche(sf, *, dps=None, rtol=None, variant="exact", certify=False):
    """One avalanche from failure to arrest (paper §3), computed lazily (or proven).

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
    certify : bool
        Prove every quantity (:func:`slump.series.certified.certify_avalanche`): needs
        ``dps`` (not ``rtol``), ``variant="exact"`` and S_f* > S_c.

    Returns
    -------
    Avalanche or CertifiedAvalanche
        With the quantities ``he, te, qe, td, Sd, qd, phi, psi, ta, Sa`` (Estimates, or
        None where the stage does not occur), ``regime``, ``sample(times)`` and
        ``profile(eta, t)``.  Certified: a
        :class:`~slump.series.certified.CertifiedAvalanche`, whose errors are proven
        radii (``.proven`` says what each rests on), without samples or profiles.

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
    >>> round(float(av.te.value), 10)
    0.6795990417
    """
    from slump.series.avalanche import Avalanche, solve

    value = read_real(sf, "S_f*")
    if certify:
        return _certified_avalanche(value, dps, rtol, variant)
    if rtol is not None:
        return solve(value, rtol, variant=variant)
    return Avalanche(value, dps=Accuracy.of(dps=dps).dps, variant=variant)


def _certified_avalanche(value, dps, rtol, variant):
    from slump.eigen.certify import check_certify
    from slump.eigen.errors import InputError
    from slump.series.certified import certify_avalanche, check_underdamped

    check_certify(rtol)
    if variant != "exact":
        raise InputError(f"certify proves the full-series solution (variant 'exact'), "
                         f"not the paper's two-term shortcuts (variant {variant!r})")
    check_underdamped(value)
    return certify_avalanche(value, dps=Accuracy.of(dps=dps).dps)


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
        Prove every row (:func:`slump.eigen.certify.certify_first` at each S_f*): the
        errors become proven radii and the first ``n`` roots are proven to be all the
        roots in a circle (column ``proven``); needs ``dps`` (not ``rtol``), n ≤ 200.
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


def verify(sf, *, dps=None, method="spectral"):
    """The full moving-boundary problem solved directly against the semi-analytic solution.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf or float
        Failure slope S_f* > 1.
    dps : int, optional
        Digits of the semi-analytic solution (default 20).
    method : {"spectral", "bdf2"}
        The direct solver: spectral collocation with Radau IIA in doubles (error bars from
        three runs) or the BDF2 ladder from rest (Richardson error bars).

    Returns
    -------
    list of Agreement
        Per milestone: the direct value with its error bar, the semi-analytic value, and
        whether they agree within the combined error.
    """
    from slump.eigen.errors import InputError
    from slump.series.avalanche import Avalanche
    from slump.series.direct.compare import against_semianalytic
    from slump.series.direct.spectral_ladder import ladder_of, solve_ladder, spectral_milestones
    from slump.series.direct.summary import (
        DEFAULT_BASE,
        DEFAULT_LEVELS,
        ladder,
        milestones,
        solve_levels,
    )

    value = read_real(sf, "S_f*")
    if method == "spectral":
        m = spectral_milestones(solve_ladder(value, ladder_of()))
    elif method == "bdf2":
        m = milestones(solve_levels(float(value), ladder(DEFAULT_BASE, DEFAULT_LEVELS)))
    else:
        raise InputError(f"method must be 'spectral' or 'bdf2', got {method!r}")
    av = Avalanche(value, dps=Accuracy.of(dps=dps).dps)
    return against_semianalytic(m, av)
