"""The first N roots of the bypass root condition, counted and checked.

Layout.  The zeros of the inertia term λF_{2/3}(-aλ) of E are λ = 0 and
λ(j_k) = (3 j_k/4)² h^{-3/2}, j_k the zeros of J_{-1/3}.  Circles |λ| = λ(m_k) through
the midpoints m_k = (j_k + j_{k+1})/2 are where the slope term is smallest relative
to the inertia term; there the ratio decays like (10/9)μ/z², z = aλ, μ = (8/9)(S_f*-1)².

1. *Core.*  On the first midpoint circle with k ≥ max(n, 3) where the ratio of the
   two terms of E is below 1/2 (checked by sampling), Rouché's theorem fixes the
   number of roots inside to 1 + k; the argument principle (trapezoidal rule in
   float64, doubled until the count is an integer) must give the same number.
   Real roots inside are bracketed by sign changes of E (real on the real axis,
   negative for λ ≤ 0); the moments ∮ λ^p E'/E dλ minus the real roots' share give
   the remaining (complex or unresolved) roots as the zeros of a small polynomial.
2. *Annuli.*  Beyond the core, the same ratio check on each further midpoint circle
   puts exactly one root in each annulus; by conjugate symmetry it is real, and it
   is bracketed by the two midpoints on the positive axis.
3. *Polish and check.*  Float64 seeds are refined by Newton at ``dps + 10`` digits;
   the error estimate is |E/E'| at ``dps + 20`` digits (a second precision); a root
   whose estimate exceeds 10^-dps |λ| raises :class:`~eigen.errors.CheckFailed`, as do
   coincident roots or a count that does not close.
4. *Close pair.*  Near critical damping (§3.2, S_f* ≈ S_c) the seeds of λ_1, λ_2 lie
   within 1% of each other and Newton from float64 seeds cannot split them.  Their
   symmetric functions are analytic through the collision, so they come from the
   moments p_k = ∮ (λ - λ_0)^k E'/E dλ/2πi on a small circle about the pair, at
   2(dps + 10) digits (a double root halves the digits): p_0 = 2, c = λ_0 + p_1/2,
   δ² = p_2/2 - (p_1/2)², λ_{1,2} = c ∓ δ (real, δ² > 0) or c ± i|δ| (δ² < 0), see
   :func:`_resolve_pair`.
"""

import math
from dataclasses import dataclass

import numpy as np
from slump.symbolic import generated as gen

from . import newton
from .accuracy import GUARD, Accuracy, check_dps, in_context
from .errors import CheckFailed, InputError
from .float64 import FLOAT64
from .inputs import is_complex
from .kfunc import KFunction, float_root_check, thickness
from .validate import check_count, check_sf

_MAX_NEWTON = 60
_ROUCHE_LIMIT = 0.5
_CIRCLE_POINTS = 512
_CORE_MIN = 3
#: digits of the mpmath evaluation that checks each float64 root.
CHECK_DPS = 20
#: float64 seeds of λ_1, λ_2 closer than this (relative) are resolved as a pair.
_PAIR_GAP = 1e-2
_PAIR_MAX_POINTS = 4096


@dataclass(frozen=True)
class Root:
    """One root λ_n with its estimated absolute error and relative residual."""

    n: int
    value: object
    error: object
    residual: object
    newton_steps: int

    @property
    def is_real(self):
        return self.value.imag == 0


@dataclass(frozen=True)
class PairRegion:
    """A disc |λ - centre| < radius holding exactly the colliding pair λ_1, λ_2
    (argument-principle count 2), left to a confluent evaluation."""

    centre: float
    radius: float


@dataclass(frozen=True)
class RootSet:
    """The first N roots for one S_f*, with the evidence that none is missing.

    ``count`` roots lie inside the core circle |λ - centre| < radius (argument
    principle, equal to the Rouché count); ``rouche_ratio`` is the largest ratio of
    slope to inertia term of E on the core and annulus circles used (< 1/2).
    ``evaluations`` counts E evaluations at working precision (float64 samples are
    counted separately in ``float_evaluations``).  ``ctx`` is the numeric context
    of the values: the private ``mpmath.MPContext`` they were computed in (left at
    ``dps`` digits, or at the caller's precision when the caller passed it), or
    :data:`eigen.float64.FLOAT64` for the fast path.
    With ``pair`` set (a :class:`PairRegion`) the colliding pair was not resolved
    and ``roots`` starts at n = 3.  ``sf`` is S_f* with every digit given (an mpf,
    :meth:`~slump.eigen.inputs.ExactReal.at`); ``h`` is h_e* (3.7) of the roots (a float
    on the float64 path), ``check_h`` h_e* from S_f* read again at a second, higher
    precision — what every check (of the roots, of C_n and C'_n) evaluates with — and
    ``h_error`` the error estimate of ``h``: twice its difference to ``check_h`` (a margin
    for the rounding of any later comparison) plus the rounding of ``check_h``.
    """

    sf: object
    h: object
    dps: int
    roots: tuple
    count: int
    centre: object
    radius: object
    rouche_ratio: float
    evaluations: int
    derivative_evaluations: int
    float_evaluations: int = 0
    ctx: object = None
    pair: object = None
    check_h: object = None
    h_error: object = None

    def values(self):
        return [r.value for r in self.roots]


def kappa_to_lambda(kappa, h):
    """λ for a given κ = (4/3) λ^{1/2} h^{3/4}."""
    return (3 * kappa / 4) ** 2 / h**1.5


def bessel_zeros(count):
    """The first ``count`` zeros of J_{-1/3} (McMahon start, Newton in float64)."""
    k = np.arange(1, count + 1)
    beta = (k - 5 / 12) * np.pi
    x = beta + 5 / (72 * beta)
    nu = -1 / 3
    import scipy.special as sc  # SciPy where it is used: ``import slump`` stays fast

    for _ in range(8):
        x = x - sc.jv(nu, x) / (0.5 * (sc.jv(nu - 1, x) - sc.jv(nu + 1, x)))
    return x


class _Layout:
    """Float64 geometry of the search: Bessel zeros, midpoints and ratio checks."""

    def __init__(self, h):
        self.h = float(h)
        self.samples = 0
        self.zeros = bessel_zeros(64)

    def lam(self, kappa):
        return (0.75 * kappa) ** 2 / self.h**1.5

    def midpoint(self, k):
        """λ on the positive axis between the k-th and (k+1)-th zeros of J_{-1/3}."""
        while k + 1 >= len(self.zeros):
            self.zeros = bessel_zeros(2 * len(self.zeros))
        return self.lam(0.5 * (self.zeros[k - 1] + self.zeros[k]))

    def circle(self, radius, points=_CIRCLE_POINTS):
        return radius * np.exp(2j * np.pi * (np.arange(points) + 0.5) / points)

    def ratio(self, radius):
        """max |slope term| / |inertia term| of E on |λ| = radius.

        Float64 samples of 8h J_{5/3}(κ)/(λ² J_{-1/3}(κ)), written in κ
        (:mod:`symbolic.bypass`), from SciPy's exponentially scaled Bessel functions, whose
        common factor e^{-|Im κ|} cancels: finite at every radius, where the 0F1 of the two
        terms overflow doubles beyond |aλ| ≈ 1.2e5 (about the 220th root), and at every
        h (λ² would overflow as h → 0).
        """
        lam = self.circle(radius)
        self.samples += lam.size
        kappa = gen.bessel_kappa(FLOAT64, lam, self.h)
        import scipy.special as sc  # SciPy where it is used: ``import slump`` stays fast

        with np.errstate(all="ignore"):
            r = np.abs(gen.slope_ratio_of_values(FLOAT64, kappa, self.h, sc.jve(5 / 3, kappa),
                                                 sc.jve(-1 / 3, kappa)))
        if not np.all(np.isfinite(r)):
            raise CheckFailed(f"the ratio of the terms of E is not finite on |λ| = {radius:.6g}")
        return float(np.max(r))


def _core_size(layout, n):
    """Smallest k ≥ max(n, 3) (capped at 12 + the Rouché onset) with a safe ratio."""
    k = max(min(n, 12), _CORE_MIN)
    while layout.ratio(layout.midpoint(k)) >= _ROUCHE_LIMIT:
        k += 1
        if k > 4000:
            raise CheckFailed("no Rouché circle below the 4000th Bessel zero: S_f* too large")
    return k


def _moments(layout, radius, pmax):
    """(1/2πi)∮ λ^p E'/E dλ on |λ| = radius, p = 0..pmax, M doubled until stable."""
    return _moments_on(layout, 0.0, radius, pmax)


def _moments_on(layout, centre, radius, pmax):
    """(1/2πi)∮ λ^p E'/E dλ on |λ - centre| = radius, trapezoidal rule, M doubled."""
    points, previous = 256, None
    while points <= 2**16:
        lam = centre + layout.circle(radius, points)
        layout.samples += 2 * lam.size
        g = gen.dE(FLOAT64, lam, layout.h) / gen.E(FLOAT64, lam, layout.h) * (lam - centre) / points
        current = np.array([np.sum(g * lam**p) for p in range(pmax + 1)])
        if previous is not None:
            scale = np.maximum(1, np.abs(current))
            if np.all(np.abs(current - previous) / scale < 1e-9) and np.all(np.isfinite(current)):
                return current
        previous, points = current, 2 * points
    raise CheckFailed("argument-principle moments did not converge in float64")


def _real_brackets(layout, lam_max):
    """Sign-change brackets of E on (0, lam_max) on a grid of π/16 in κ."""
    kappa_max = 4 * np.sqrt(lam_max) * layout.h**0.75 / 3
    kappa = np.linspace(0, kappa_max, max(64, int(16 * kappa_max / np.pi) + 2))
    lam = layout.lam(kappa)
    layout.samples += lam.size
    val = gen.E(FLOAT64, lam, layout.h)
    idx = np.nonzero(np.sign(val[1:]) != np.sign(val[:-1]))[0]
    return [(lam[i], lam[i + 1]) for i in idx]


def _polynomial_seeds(moments, known, m):
    """Zeros of the monic degree-m polynomial with the deflated power sums."""
    power = [moments[p] - sum(r**p for r in known) for p in range(m + 1)]
    e = [1.0 + 0j]
    for k in range(1, m + 1):
        e.append(sum((-1) ** (i - 1) * e[k - i] * power[i] for i in range(1, k + 1)) / k)
    return list(np.roots([(-1) ** k * e[k] for k in range(m + 1)]))


def _float_newton(h, z, steps=6):
    """A float64 seed refined by exactly ``steps`` plain Newton steps (a seed, checked
    later, so no convergence test and no driver)."""
    step = newton.plain(lambda x: gen.E(FLOAT64, x, h), lambda x: gen.dE(FLOAT64, x, h))
    for _ in range(steps):
        z, _ = step(z, FLOAT64.dps)
    return z


def _newton(kf, z, tol):
    """Newton on E at the precision of ``kf.ctx``, raised from a float64-accurate seed
    by the schedule of :func:`eigen.newton.solve` (about 24, 48, 96, ... digits, so only
    the last steps cost the working precision); a full-precision step of relative size
    below sqrt(tol) (relative to |λ|, however small: λ_1 → 0 as S_f* → 1) leaves an error
    of order step² (quadratic convergence), which the
    caller confirms at a second precision.  In float64: until the step stops shrinking
    or reaches rounding level.  Returns (root, error estimate, steps)."""
    step = newton.plain(kf.both)
    if kf.ctx is FLOAT64:
        z = complex(z) if is_complex(z) else float(z)
        s = newton.solve(step, z, FLOAT64, 4 * FLOAT64.eps, order=1, max_steps=12, stall=True)
    else:
        s = newton.solve(step, z, kf.ctx, tol, target=kf.ctx.dps, max_steps=_MAX_NEWTON,
                         relative=True,
                         what="Newton's method on K(λ) (raise dps or report the case)")
    return s.z, s.error, s.steps


def _core_seeds(layout, k_core):
    """Float64 approximations of the 1 + k_core roots inside the core circle."""
    radius = layout.midpoint(k_core)
    expected = 1 + k_core
    brackets = _real_brackets(layout, radius)
    import scipy.optimize as so  # SciPy where it is used: ``import slump`` stays fast

    real = [so.brentq(lambda x: gen.E(FLOAT64, x, layout.h), a, b, xtol=1e-300, rtol=1e-15)
            for a, b in brackets]
    m = expected - len(real)
    if m < 0 or m % 2:
        raise CheckFailed(f"{len(real)} real brackets inside a circle holding {expected} roots")
    moments = _moments(layout, radius, max(m, 1))
    count = moments[0].real
    if abs(count - expected) > 1e-6:
        raise CheckFailed(f"argument principle counts {count:.6f} roots where Rouché "
                          f"gives {expected}")
    seeds = [complex(x) for x in real]
    if m:
        if m > 8:
            raise CheckFailed(f"{m} non-real roots in the core: beyond this solver's design")
        for z in _polynomial_seeds(moments, real, m):
            seeds.append(complex(_float_newton(layout.h, z)))
    return seeds, radius, expected


def _annulus_seeds(layout, k_core, n_more):
    """One real root per annulus between consecutive midpoint circles."""
    import scipy.optimize as so

    seeds, worst = [], 0.0
    for k in range(k_core + 1, k_core + 1 + n_more):
        worst = max(worst, layout.ratio(layout.midpoint(k)))
        if worst >= _ROUCHE_LIMIT:
            raise CheckFailed(f"Rouché check failed on annulus {k}")
        lo, hi = layout.midpoint(k - 1), layout.midpoint(k)
        seeds.append(complex(so.brentq(lambda x: gen.E(FLOAT64, x, layout.h), lo, hi,
                                       xtol=1e-300, rtol=1e-15)))
    return seeds, worst


def _deflated_newton(kf, z, known, tol):
    """Newton on E(λ)/(λ - r) for a second real root near a known one ``r``, at the
    current precision.  Returns (root, last step, steps)."""
    s = newton.solve(newton.deflated(kf.E, kf.dE, known), z, kf.ctx, tol, order=1,
                     max_steps=_MAX_NEWTON, what="deflated Newton for a near-double real root")
    return s.z, s.error, s.steps


def _polish(kf, seeds, tol):
    """Newton at working precision; real seeds stay real, complex ones come in pairs.

    Float64 seeds within 1e-7 of the real axis are real (the moments of a pair that
    has met the axis, just below critical damping, give two nearly real seeds).
    A seed whose Newton limit repeats an earlier root is re-polished by Newton
    deflated by that root, which finds its close neighbour.
    """
    ctx, out = kf.ctx, []
    for s in seeds:
        if abs(s.imag) <= 1e-7 * max(1.0, abs(s)):
            out.append(_distinct(kf, ctx.mpf(s.real), out, tol))
        elif s.imag > 0:
            z, step, steps = _newton(kf, ctx.mpc(s), tol)
            if abs(ctx.im(z)) > tol * abs(z) * 100:
                out += [(z, step, steps), (ctx.conj(z), step, steps)]
            else:
                out.append(_distinct(kf, ctx.re(z), out, tol))
                out.append(_distinct(kf, ctx.re(z), out, tol))
    return out


def _distinct(kf, start, found, tol):
    """A real root from ``start`` that is not already in ``found`` (within sqrt(tol),
    relative; compared in doubles first, exactly only where the doubles are close or not
    finite, so that n roots cost n² float comparisons, not n² mpmath ones)."""
    root = _newton(kf, start, tol)
    near, guess = kf.ctx.sqrt(tol), complex(root[0])
    for known, _, _ in found:
        k = complex(known)
        close = abs(guess - k) <= 1e-6 * max(1.0, abs(k))
        if (close or not math.isfinite(abs(k))) and abs(root[0] - known) <= near * max(
                1, abs(known)):
            offset = max(abs(start - known), abs(known) * 1e-8)
            return _deflated_newton(kf, known + offset, known, tol)
    return root


def _pair_region(layout, seeds):
    """Disc around the two smallest core roots, away from λ = 0 and from λ_3."""
    ordered = sorted(seeds, key=lambda s: s.real)
    pair, rest = ordered[:2], ordered[2:]
    centre = 0.5 * (pair[0].real + pair[1].real)
    spread = max(abs(s - centre) for s in pair)
    radius = 0.5 * min(centre, min(abs(s - centre) for s in rest))
    if spread >= radius / 2:
        raise CheckFailed("the pair λ_1, λ_2 is not isolated enough for a confluent evaluation")
    moments = _moments_on(layout, centre, radius, 0)
    if abs(moments[0].real - 2) > 1e-6:
        raise CheckFailed(f"the pair disc holds {moments[0].real:.6f} roots, not 2")
    return PairRegion(centre, radius), rest


def _close_pair(seeds):
    """(centre, radius, other seeds) of a circle about the seeds of λ_1, λ_2 when these
    are within _PAIR_GAP (relative) of each other and the circle is far from the rest."""
    ordered = sorted(seeds, key=lambda s: s.real)
    pair, rest = ordered[:2], ordered[2:]
    centre = 0.5 * (pair[0].real + pair[1].real)
    spread = abs(pair[0] - pair[1]) / 2
    if spread > _PAIR_GAP * abs(centre) / 2:
        return None
    radius = max(8 * spread, 1e-3 * abs(centre))
    if rest and 4 * radius > min(abs(s - centre) for s in rest):
        return None
    return centre, radius, rest


@dataclass(frozen=True)
class PairMoments:
    """c = (λ_1 + λ_2)/2, δ² = ((λ_1 - λ_2)/2)², the last change of δ² under doubling, and
    the number of trapezoidal nodes on the full circle at which they converged."""

    centre: object
    delta2: object
    change: object
    points: int


def pair_moments(kf, centre, radius, tol=None):
    """c and δ² of the two roots inside |λ - centre| = radius from p_k, k = 0, 1, 2
    (module step 4).

    Trapezoidal rule on the circle (geometric convergence), M doubled until c and δ²
    change by less than ``tol`` (default 10^-(digits - 10)); E is real on the real axis
    and ``centre`` is real, so the nodes in the upper half-plane suffice.  p_0 must be 2.
    """
    ctx, points, previous = kf.ctx, 16, None
    tol = ctx.mpf(10) ** (GUARD - ctx.dps) if tol is None else tol
    while points <= _PAIR_MAX_POINTS:
        p = [ctx.mpf(0)] * 3
        for j in range(points // 2 + 1):
            w = radius * ctx.expjpi(ctx.mpf(2 * j) / points)  # λ - centre
            g = kf.dE(centre + w) / kf.E(centre + w) * w / points
            weight = 1 if j in (0, points // 2) else 2
            p = [p[k] + weight * ctx.re(g * w**k) for k in range(3)]
        c, delta2 = centre + p[1] / 2, p[2] / 2 - (p[1] / 2) ** 2
        if previous is not None and abs(c - previous[0]) + abs(delta2 - previous[1]) <= tol:
            if abs(p[0] - 2) > 1e-6:
                raise CheckFailed(f"the pair circle holds {ctx.nstr(p[0], 8)} roots, not 2")
            return PairMoments(c, delta2, abs(delta2 - previous[1]), points)
        previous, points = (c, delta2), 2 * points
    raise CheckFailed("the moments of E'/E about λ_1, λ_2 did not converge")


def _newton_at(kf, z, tol):
    """Newton at the current precision, without raising it (near a close pair a
    low-precision step is swamped by rounding).  Returns (root, steps)."""
    s = newton.solve(newton.plain(kf.E, kf.dE), z, kf.ctx, tol, order=1,
                     max_steps=_MAX_NEWTON,
                     what="Newton's method on a close pair λ_1, λ_2 (raise dps)")
    return s.z, s.steps


def _resolve_pair(ctx, exact, centre, radius, dps):
    """λ_1, λ_2 near critical damping, individually, as two :class:`Root` (step 4).

    The roots of (3.25) move like |λ_1 - λ_2|^-1 times a change of E or S_f*, so the
    work is at w = 2(dps + GUARD) digits, with the exact S_f* ``exact`` read again at w
    digits (:func:`eigen.kfunc.thickness`): a gap down
    to 10^-dps |λ| keeps more than dps + GUARD correct digits.  c ± δ from
    :func:`pair_moments` is polished by Newton at w digits and rounded to dps + GUARD;
    the error estimate is 2|E/E'| at w + GUARD digits (S_f* read at that precision), a
    bound on the distance to the root while it is below |δ|/2 (Kantorovich: the other
    root is then at least three times as far).  Real pair (δ² > 0): c - δ < c + δ;
    complex (δ² < 0): c + i|δ| and its conjugate.  Raises CheckFailed when
    |λ_1 - λ_2| ≤ 10^-dps |λ|: S_f* is S_c to the requested precision and the pair a
    double root, which is not returned twice.  Works in ``ctx`` (precision raised and
    restored).  Returns (roots, (E, E') evaluations).
    """
    w = 2 * (dps + GUARD)
    with ctx.workdps(w):
        kf = KFunction(thickness(exact, w, ctx), ctx)
        m = pair_moments(kf, ctx.mpf(centre), ctx.mpf(radius))
        c, delta2, change = m.centre, m.delta2, m.change
        delta = ctx.sqrt(abs(delta2))
        if abs(delta2) <= change or 2 * delta <= ctx.mpf(10) ** (-dps) * abs(c):
            raise CheckFailed(
                f"λ_1 and λ_2 agree to {dps} digits (|λ_1 - λ_2| = {ctx.nstr(2 * delta, 3)}):"
                " S_f* is critical damping to this precision and the pair a double root, "
                "which find_roots does not return twice; raise dps to separate them, or use "
                "exclude_pair=True (confluent form) or eigen.critical.find_critical")
        tol = ctx.mpf(10) ** (-(dps + 3 * GUARD // 2))
        if delta2 > 0:
            pair = [_newton_at(kf, c - delta, tol), _newton_at(kf, c + delta, tol)]
        else:
            z, steps = _newton_at(kf, ctx.mpc(c, delta), tol)
            pair = [(z, steps), (ctx.conj(z), steps)]
    with ctx.workdps(w + GUARD):
        check, roots = KFunction(thickness(exact, w + GUARD, ctx), ctx), []
        for n, (z, steps) in enumerate(pair, start=1):
            with ctx.workdps(dps + GUARD):
                z = +z
            value, slope, scale = check.checked(z)
            err = 2 * abs(value / slope)
            if err > delta / 2 or err > ctx.mpf(10) ** (-dps) * abs(z):
                raise CheckFailed(f"root {n} of the close pair failed its second-precision "
                                  f"check: error {ctx.nstr(err, 3)} for |λ_1 - λ_2| = "
                                  f"{ctx.nstr(2 * delta, 3)}; raise dps")
            roots.append(Root(n=n, value=z, error=err, residual=abs(value) / scale,
                              newton_steps=steps))
    return roots, (kf.evaluations + check.evaluations,
                   kf.derivative_evaluations + check.derivative_evaluations)


def find_roots(sf, n, dps=30, path="mpmath", exclude_pair=False, *, ctx=None):
    """The first ``n`` roots λ_n of K(λ) = 0 for failure slope ``sf`` > 1.

    ``sf`` is read exactly (every digit given, :func:`eigen.validate.check_sf`; a float by
    its shortest repr), so S_f* − 1 and h_e* keep their digits however close S_f* is to 1
    (down to S_f* − 1 = 1e-300).  Roots are ordered by real part, a conjugate pair as
    (α + iβ, α - iβ).  Each carries an absolute error estimate from a second-precision Newton
    correction (``path="mpmath"``, ``dps`` digits) or from the float64 residual and
    rounding level (``path="float64"``, the fast path); the returned
    :class:`RootSet` records the argument-principle count and the Rouché margin
    that show no root was skipped.  ``exclude_pair=True`` leaves λ_1, λ_2 unresolved
    in a :class:`PairRegion` (for evaluation in confluent form near critical
    damping) and returns λ_3 .. λ_n.  Otherwise, near critical damping (seeds of λ_1,
    λ_2 within 1%) the mpmath path resolves the pair from contour moments
    (:func:`_resolve_pair`) whenever |λ_1 - λ_2| > 10^-dps |λ_1|, i.e. for
    |S_f* - S_c| ≳ 0.06·10^-2dps; closer to S_c, where the two agree to dps digits, it
    raises CheckFailed rather than return the double root twice.

    ``ctx`` is the private ``mpmath.MPContext`` to compute in (its precision is raised
    for the work and restored) and the context of the values; with ``None`` the work
    runs in a new private context and the values are handed over in the global one
    (:func:`eigen.accuracy.hand_over`).  The global precision is neither read nor
    changed, so calls may run in threads.
    """
    dps, n = check_dps(dps), check_count(n)
    if path not in ("mpmath", "float64"):
        raise InputError(f"path must be 'mpmath' or 'float64', got {path!r}")
    return in_context(lambda c: _find_roots(sf, n, dps, path, exclude_pair, c), ctx, dps)


def _find_roots(sf, n, dps, path, exclude_pair, ctx):
    exact = check_sf(sf)
    with ctx.workdps(dps + GUARD):
        sf = ctx.convert(exact.at(dps + 2 * GUARD))  # every digit given, never rounded here
        h = thickness(exact, dps + 2 * GUARD, ctx)  # h exact to the check's precision
        check_h = thickness(exact, dps + 3 * GUARD, ctx)  # S_f* read again, for the checks
        layout = _Layout(h)
        k_core = _core_size(layout, n)
        seeds, radius, count = _core_seeds(layout, k_core)
        core_seeds = len(seeds)
        ratio = layout.ratio(radius)
        if n > count:
            more, worst = _annulus_seeds(layout, k_core, n - count)
            seeds += more
            ratio = max(ratio, worst)
        if path == "float64":
            kf, tol, checked = KFunction(float(h), FLOAT64), FLOAT64.eps**2, _checked_float
            dps = FLOAT64.dps
        else:
            kf, checked = KFunction(h, ctx), _checked_roots
            tol = ctx.mpf(10) ** (-(dps + GUARD - 3))
        core, pair, close = seeds[:core_seeds], None, []
        if exclude_pair:
            pair, core = _pair_region(layout, core)
        elif path == "mpmath" and (disc := _close_pair(core)):
            *circle, core = disc
            close, counts = _resolve_pair(ctx, exact, *circle, dps)
            kf.evaluations += counts[0]
            kf.derivative_evaluations += counts[1]
        found = sorted(_polish(kf, core, tol) + _polish(kf, seeds[core_seeds:], tol),
                       key=_order)
        skipped = 2 if pair or close else 0
        inside = sum(1 for z, _, _ in found if abs(z) < radius) + skipped
        if inside != count:
            raise CheckFailed(f"{inside} roots polished inside the core circle, {count} counted")
        wanted = max(n - skipped, 0)
        if len(found) < wanted:
            raise CheckFailed(f"found {len(found)} roots, {wanted} requested")
        roots = checked(kf, found[:wanted], dps, check_h, ctx, first=3 if skipped else 1)
        roots = _distinct_roots(close[:n] + roots)
        with ctx.workdps(dps + 3 * GUARD):
            h_error = 2 * abs(kf.h - check_h) + abs(check_h) * ctx.mpf(10) ** (2 - ctx.dps)
        return RootSet(sf=sf, h=kf.h, dps=dps, roots=tuple(roots), count=count,
                       check_h=check_h, h_error=ctx.mpf(h_error),
                       centre=kf.ctx.mpf(0), radius=kf.ctx.mpf(radius), rouche_ratio=ratio,
                       evaluations=kf.evaluations,
                       derivative_evaluations=kf.derivative_evaluations,
                       float_evaluations=layout.samples, ctx=kf.ctx, pair=pair)


def _order(item):
    z = complex(item[0])
    return (z.real, -z.imag)


def _error_estimate(z, check_h, dps, ctx):
    """2|E/E'| at a second, higher precision (``dps + 2·GUARD`` digits): a bound on the
    distance to the root, and the relative residual; numbers of ``ctx``.

    The Newton correction E/E' is the distance to a simple root to first order;
    the factor 2 covers a root next to another one (at a double root the distance
    is twice the correction).  E is evaluated with h_e* ``check_h`` read again at the
    second precision, so the rounding of h counts too, by
    :func:`eigen.kfunc.float_root_check`, whose C_n, C'_n the projection's check reuses.
    """
    inertia, slope, dE, _, _ = float_root_check(z, check_h, dps + 2 * GUARD)
    with ctx.workdps(dps + 2 * GUARD):
        value = ctx.convert(inertia) - ctx.convert(slope)
        return (2 * abs(value / ctx.convert(dE)),
                abs(value) / (abs(ctx.convert(inertia)) + abs(ctx.convert(slope))))


def _checked_roots(kf, found, dps, check_h, ctx, first=1):
    roots = []
    for i, (z, step, steps) in enumerate(found, start=first):
        err, residual = _error_estimate(z, check_h, dps, ctx)
        err = max(err, step)
        if err > ctx.mpf(10) ** (-dps) * abs(z):
            raise CheckFailed(f"root {i} failed its second-precision check: error {err} "
                              f"exceeds 1e-{dps}·|λ|; raise dps")
        roots.append(Root(n=i, value=z, error=err, residual=residual, newton_steps=steps))
    return _counted(kf, roots)


def _checked_float(kf, found, dps, check_h, ctx, limit=1e-9, first=1):
    """Float64 roots, each checked by one Newton correction at CHECK_DPS digits.

    SciPy's 0F1 loses relative accuracy near its zeros, which is where the roots
    lie, so a float64 residual cannot bound the error; 2|E/E'| evaluated in mpmath
    at the float64 root can (see :func:`_error_estimate`; plus the float64 rounding
    of λ itself).  A root whose
    estimate exceeds ``limit``·|λ| raises CheckFailed.  The check uses the exact h
    (``check_h``), so the float64 rounding of h (which moves near-double roots a lot) is
    counted (:func:`eigen.kfunc.float_root_check`, whose C_n, C'_n the projection's check
    reuses).
    """
    roots = []
    for i, (z, _, steps) in enumerate(found, start=first):
        if not 2.3e-308 < abs(z) < 1.8e308:  # λ_1 ∝ (S_f* − 1)^{5/4} underflows doubles
            raise CheckFailed(f"root {i} is not a normal double ({z!r}); use the mpmath path")
        inertia, slope, dE, _, _ = float_root_check(z, check_h, CHECK_DPS)
        correction = (inertia - slope) / dE
        residual = float(abs(inertia - slope) / (abs(inertia) + abs(slope)))
        err = 2 * float(abs(correction)) + FLOAT64.eps * abs(z)
        if err > limit * abs(z):
            raise CheckFailed(f"root {i} is ill-conditioned in float64 (error {err:.2e}); "
                              "use the mpmath path")
        roots.append(Root(n=i, value=z, error=err, residual=residual, newton_steps=steps))
    return _counted(kf, roots)


def _counted(kf, roots):
    """The checked ``roots``, distinct (:func:`_distinct_roots`); their checks, one E and
    one dE/dλ each, are counted on ``kf``."""
    kf.evaluations += len(roots)
    kf.derivative_evaluations += len(roots)
    return _distinct_roots(roots)


def _distinct_roots(roots):
    for a, b in zip(roots, roots[1:]):
        if abs(a.value - b.value) <= 100 * (a.error + b.error):
            raise CheckFailed(f"roots {a.n} and {b.n} coincide to their error: "
                              "near a double root; see eigen.critical")
    return roots


#: how often roots_to_tolerance doubles the digits after a failed check.
_RTOL_DOUBLINGS = 3


def roots_to_tolerance(sf, n, rtol, *, ctx=None):
    """The first ``n`` roots with relative error estimates at or below ``rtol``.

    The float64 backend is tried where :class:`~slump.eigen.accuracy.Accuracy` picks it
    (``rtol ≥ 1e-12``); when it cannot meet ``rtol`` (its achieved error misses, or a
    root is too ill-conditioned for doubles, as at critical damping) the mpmath backend
    with the digits the accuracy object gives ``rtol``, in ``ctx`` as for
    :func:`find_roots`.  Where a check fails at those digits (λ_1, λ_2 that they cannot
    separate, just above S_c) the digits are doubled, at most ``_RTOL_DOUBLINGS`` times;
    the last failure is raised.
    """
    accuracy = Accuracy.of(rtol=rtol)
    if accuracy.backend == "float64":
        try:
            rs = find_roots(sf, n, path="float64", ctx=ctx)
        except CheckFailed:
            rs = None
        if rs is not None and all(r.error <= accuracy.rtol * abs(r.value) for r in rs.roots):
            return rs
    dps = accuracy.on_mpmath().dps
    for _ in range(_RTOL_DOUBLINGS):
        try:
            return find_roots(sf, n, dps=dps, ctx=ctx)
        except CheckFailed:  # e.g. a pair that these digits cannot separate (S_f* near S_c)
            dps *= 2
    return find_roots(sf, n, dps=dps, ctx=ctx)
