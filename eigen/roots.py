"""The first N roots of the bypass root condition, counted and certified numerically.

Algorithm (``find_roots``):

1. *Real roots.*  E is real on the real axis, negative for λ ≤ 0 (every term of
   the 0F1 series is positive there and E(0) = -(16/5)h^{5/2}), so real roots are
   positive.  They are bracketed by sign changes on a grid uniform in
   κ = (4/3) λ^{1/2} h^{3/4}, eight points per π (the asymptotic root spacing).
2. *Count.*  The argument principle on a circle through -X/4 and X, X midway
   between the last two brackets, gives the number of roots inside from the
   trapezoidal rule for (1/2πi)∮ E'/E dλ, which must come out as an integer
   (M doubled until it does).  The moments ∮ λ^k E'/E dλ minus the real roots'
   contribution give the remaining (complex or unresolved) roots as the zeros
   of a small polynomial; these seeds are refined by Newton.
3. *Nothing outside.*  On the circle the slope term of E is checked to be
   smaller than the inertia term; by Rouché's theorem the count inside then
   equals that of λF_{2/3}(-aλ), whose zeros are real, and since the ratio of the
   two terms decays like 1/λ² the roots beyond the circle are real and lie to
   the right of X.
4. *Checks.*  Every root is polished by Newton at ``dps + 10`` digits; its error
   estimate is |E/E'| evaluated at ``dps + 20`` digits (a second precision); no
   two roots may coincide.  A root whose estimate exceeds 10^-dps |λ| raises
   :class:`~eigen.errors.CheckFailed`.
"""

from dataclasses import dataclass

import mpmath

from symbolic import generated as gen

from .errors import CheckFailed
from .kfunc import KFunction
from .validate import check_count, check_dps, check_sf

GUARD = 10
_MAX_NEWTON = 60


@dataclass(frozen=True)
class Root:
    """One root λ_n with its estimated absolute error and relative residual."""

    n: int
    value: mpmath.mpc
    error: mpmath.mpf
    residual: mpmath.mpf
    newton_steps: int

    @property
    def is_real(self):
        return mpmath.im(self.value) == 0


@dataclass(frozen=True)
class RootSet:
    """The first N roots for one S_f*, with the evidence that none is missing.

    ``count`` is the argument-principle count inside the circle of centre
    ``centre`` and radius ``radius``; ``rouche_ratio`` is the largest ratio of
    slope to inertia term of E on that circle (< 1 proves the count is complete
    beyond it, see the module docstring).  ``evaluations`` counts E evaluations.
    """

    sf: mpmath.mpf
    h: mpmath.mpf
    dps: int
    roots: tuple
    count: int
    centre: mpmath.mpf
    radius: mpmath.mpf
    rouche_ratio: mpmath.mpf
    evaluations: int
    derivative_evaluations: int

    def values(self):
        return [r.value for r in self.roots]


def kappa_to_lambda(kappa, h):
    """λ for a given κ = (4/3) λ^{1/2} h^{3/4}."""
    return (3 * kappa / 4) ** 2 / h ** (mpmath.mpf(3) / 2)


def _real_brackets(kf, needed, kappa_from=0):
    """Sign-change brackets of E on the positive real axis, at least ``needed`` of them."""
    step = mpmath.pi / 8
    brackets, kappa = [], mpmath.mpf(kappa_from) + step / 2
    lam_prev = kappa_to_lambda(kappa - step / 2, kf.h) if kappa_from else mpmath.mpf(0)
    val_prev = kf.E(lam_prev) if kappa_from else -gen.E_slope(mpmath.mp, 0, kf.h)
    while len(brackets) < needed:
        lam = kappa_to_lambda(kappa, kf.h)
        val = kf.E(lam)
        if mpmath.sign(val) != mpmath.sign(val_prev):
            brackets.append((lam_prev, lam))
        lam_prev, val_prev = lam, val
        kappa += step
    return brackets, kappa


def _newton(kf, z, tol):
    """Newton's method on E from ``z``; returns (root, last step, steps)."""
    step = mpmath.inf
    for i in range(1, _MAX_NEWTON + 1):
        step = kf.E(z) / kf.dE(z)
        z -= step
        if abs(step) <= tol * max(1, abs(z)):
            return z, abs(step), i
    raise CheckFailed(f"Newton's method on K(λ) did not converge from {mpmath.nstr(z, 8)}: "
                      "raise dps or report the case")


def _refine_real(kf, lo, hi, tol):
    """A real root in the bracket [lo, hi]: Illinois steps, then Newton polish."""
    z = mpmath.findroot(kf.E, (lo, hi), solver="illinois", tol=tol**2 * max(1, hi) ** 2,
                        maxsteps=200)
    return _newton(kf, mpmath.re(z), tol)


def _moments(kf, centre, radius, m_points, kmax):
    """Trapezoidal sums of (1/2πi)∮ λ^k E'/E dλ, k = 0..kmax, at m_points nodes."""
    sums = [mpmath.mpc(0)] * (kmax + 1)
    for j in range(m_points):
        lam = centre + radius * mpmath.expjpi(mpmath.mpf(2 * j) / m_points)
        g = kf.dE(lam) / kf.E(lam) * (lam - centre) / m_points
        for k in range(kmax + 1):
            sums[k] += g * lam**k
    return sums


def _count_and_moments(kf, centre, radius, kmax=4):
    """Integer root count and moments inside the circle, M doubled until converged."""
    m_points = 128
    previous = _moments(kf, centre, radius, m_points, kmax)
    while m_points <= 8192:
        m_points *= 2
        current = _moments(kf, centre, radius, m_points, kmax)
        count = mpmath.re(current[0])
        drift = max(abs(c - p) / max(1, abs(c)) for c, p in zip(current, previous))
        if abs(count - mpmath.nint(count)) < mpmath.mpf("1e-8") and drift < mpmath.mpf("1e-8"):
            return int(mpmath.nint(count)), current
        previous = current
    raise CheckFailed("argument-principle count did not converge to an integer")


def _rouche_ratio(kf, centre, radius, m_points=256):
    ctx = mpmath.mp
    worst = mpmath.mpf(0)
    for j in range(m_points):
        lam = centre + radius * mpmath.expjpi(mpmath.mpf(2 * j) / m_points)
        worst = max(worst, abs(gen.E_slope(ctx, lam, kf.h)) / abs(gen.E_inertia(ctx, lam, kf.h)))
    return worst


def _seeds_from_moments(moments, known, count):
    """Zeros of the monic polynomial whose power sums are the deflated moments."""
    m = count - len(known)
    if m == 0:
        return []
    if m < 0 or m > len(moments) - 1:
        raise CheckFailed(f"root bookkeeping failed: {count} roots counted, "
                          f"{len(known)} real roots bracketed")
    power = [moments[k] - sum(r**k for r in known) for k in range(m + 1)]
    # Newton's identities: e_k from the power sums p_1..p_m.
    e = [mpmath.mpc(1)]
    for k in range(1, m + 1):
        e.append(sum((-1) ** (i - 1) * e[k - i] * power[i] for i in range(1, k + 1)) / k)
    coeffs = [(-1) ** k * e[k] for k in range(m + 1)]
    return list(mpmath.polyroots(coeffs, maxsteps=200, extraprec=60))


def _error_estimate(kf, z, dps):
    """|E/E'| at a second, higher precision: the distance to the true root."""
    with mpmath.workdps(dps + 2 * GUARD):
        return abs(kf.E(z) / kf.dE(z)), abs(kf.E(z)) / kf.scale(z)


def find_roots(sf, n, dps=30):
    """The first ``n`` roots λ_n of K(λ) = 0 for failure slope ``sf`` > 1.

    Roots are ordered by real part, a conjugate pair as (α + iβ, α - iβ).  Each
    carries an absolute error estimate from a second-precision Newton
    correction; the returned :class:`RootSet` records the argument-principle
    count and the Rouché margin that show no root was skipped.
    """
    dps, n = check_dps(dps), check_count(n)
    with mpmath.workdps(dps + GUARD):
        sf = check_sf(sf, dps)
        if sf <= 1:
            raise CheckFailed(f"no bypass stage for S_f* = {sf} <= 1 (no avalanche)")
        kf = KFunction(gen.he(mpmath.mp, sf))
        tol = mpmath.mpf(10) ** (-(dps + GUARD - 3))
        needed = n + 1
        while True:
            with mpmath.workdps(20):
                brackets, kappa_end = _real_brackets(kf, needed + 1)
            x_right = (brackets[-2][1] + brackets[-1][0]) / 2
            centre, radius = 3 * x_right / 8, 5 * x_right / 8
            with mpmath.workdps(20):
                ratio = _rouche_ratio(kf, centre, radius)
                if ratio >= mpmath.mpf("0.5"):
                    needed += 4
                    continue
                count, moments = _count_and_moments(kf, centre, radius)
            inside = brackets[:-1]
            found = [_refine_real(kf, lo, hi, tol) for lo, hi in inside]
            with mpmath.workdps(30):
                seeds = _seeds_from_moments(moments, [z for z, _, _ in found], count)
            for seed in seeds:
                if mpmath.im(seed) < 0:
                    continue
                z, step, steps = _newton(kf, mpmath.mpc(seed), tol)
                if abs(mpmath.im(z)) <= tol * abs(z):
                    found.append((mpmath.re(z), step, steps))
                else:
                    conj_z = mpmath.conj(z)
                    found += [(z, step, steps), (conj_z, step, steps)]
            if len(found) != count:
                raise CheckFailed(f"found {len(found)} roots where the argument principle "
                                  f"counts {count}")
            if len(found) > n and mpmath.re(sorted(found, key=_order)[n - 1][0]) < x_right:
                break
            needed += 4
        found.sort(key=_order)
        roots = _checked_roots(kf, found[:n], dps)
        return RootSet(sf=sf, h=kf.h, dps=dps, roots=tuple(roots), count=count,
                       centre=centre, radius=radius, rouche_ratio=ratio,
                       evaluations=kf.evaluations,
                       derivative_evaluations=kf.derivative_evaluations)


def _order(item):
    z = item[0]
    return (mpmath.re(z), -mpmath.im(z))


def _checked_roots(kf, found, dps):
    roots = []
    for i, (z, step, steps) in enumerate(found, start=1):
        err, residual = _error_estimate(kf, z, dps)
        err = max(err, step)
        if err > mpmath.mpf(10) ** (-dps) * abs(z):
            raise CheckFailed(f"root {i} failed its second-precision check: error {err} "
                              f"exceeds 1e-{dps}·|λ|; raise dps")
        roots.append(Root(n=i, value=z, error=err, residual=residual, newton_steps=steps))
    for a, b in zip(roots, roots[1:]):
        if abs(a.value - b.value) <= 100 * (a.error + b.error):
            raise CheckFailed(f"roots {a.n} and {b.n} coincide to their error: "
                              "near a double root; see the critical-damping API")
    return roots
