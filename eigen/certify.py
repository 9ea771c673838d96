"""Certified enclosures of the roots and of the double root, in Arb ball arithmetic.

mpmath is the working engine; python-flint (Arb) is the certificate.  The
generated closed forms (:mod:`symbolic.generated`) are evaluated with a context
whose numbers are Arb balls (:class:`ArbContext`), so every value is an enclosure
and the 0F1 functions are ``acb.hypgeom_0f1`` with rigorous error bounds.

*Krawczyk test for one root* (the entire form E of K (3.25)).  Let X be the square
box of half-width r about the mpmath root z̃, Y = 1/E'(z̃) (a point) and

    K(X) = z̃ − Y·E(z̃) + (1 − Y·E'(X))·(X − z̃),

with E'(X) the ball enclosure of E' over the whole box (the rigorous derivative
bound).  If K(X) lies in the interior of X, X holds exactly one root and the root
lies in K(X).  The certified radius ρ is an upper bound of |K(X) − z̃|: the disc
of radius ρ about z̃ lies in X, hence contains exactly one root.  S_f* enters as a
ball covering the decimal the user gave (read at ``dps + 20`` digits by
:func:`eigen.validate.check_sf`), so the statement holds for the exact input.

*Critical box.*  The same test for F = (E, ∂E/∂λ) in (λ, S_f*) with the 2×2
Jacobian ``[[E_λ, E_S], [E_λλ, E_λS]]`` over the box (§3.2, :mod:`eigen.critical`).
"""

from dataclasses import dataclass

import flint
import mpmath
from flint import acb, arb
from slump.symbolic import generated as gen

from .errors import CheckFailed

GUARD = 20
#: box half-widths tried, as multiples of the root's error estimate.
_WIDENINGS = (10**3, 10**6, 10**12)


class ArbContext:
    """The names the generated functions use (``mpf``, ``sqrt``, ``hyp0f1``, ``pi``)
    mapped onto Arb balls at the current flint precision."""

    @staticmethod
    def mpf(x):
        return arb(x)

    @staticmethod
    def sqrt(x):
        return x.sqrt()

    @staticmethod
    def hyp0f1(b, z):
        return acb(z).hypgeom_0f1(b)

    @property
    def pi(self):
        return arb.pi()


ARB = ArbContext()


def to_arb(x, rad=0):
    """The mpmath real ``x`` as an exact Arb midpoint, with radius ``rad`` (an mpf)."""
    man, exp = mpmath.mpf(x).man_exp
    mid = arb(int(man)) * arb(2) ** int(exp) if man else arb(0)
    return mid + arb(0, to_arb(rad)) if rad else mid


def to_acb(z, rad=0):
    """The mpmath number ``z`` as an Arb box with half-width ``rad`` in both parts."""
    return acb(to_arb(mpmath.re(z), rad), to_arb(mpmath.im(z), rad))


def _upper(x):
    """An mpf upper bound of |x| for the real ball ``x`` (rounded up once more after
    the conversion to the current mpmath precision)."""
    man, exp = x.abs_upper().man_exp()
    bound = mpmath.ldexp(mpmath.mpf(int(man)), int(exp))
    return bound * (1 + mpmath.mpf(10) ** (5 - mpmath.mp.dps))


def _sf_ball(sf, dps):
    """S_f* as a ball that covers the decimal read at ``dps + 20`` digits."""
    return to_arb(sf, abs(sf) * mpmath.mpf(10) ** (-(dps + 19)))


def _prec_bits(dps):
    return int((dps + GUARD) * 3.33) + 10


def krawczyk_root(z, sf, r):
    """Certified radius ρ ≤ r of the unique root in the box of half-width r about z,
    or None if the Krawczyk test fails (at the current flint precision)."""
    zt, X = to_acb(z), to_acb(z, r)
    E = gen.E_sf_00(ARB, zt, sf)
    Y = acb(1) / gen.E_sf_10(ARB, zt, sf).mid()
    K = zt - Y * E + (1 - Y * gen.E_sf_10(ARB, X, sf)) * (X - zt)
    if not X.contains_interior(K):
        return None
    rho = _upper(abs(K - zt))
    return rho if rho <= r * mpmath.sqrt(2) else None


def certify_root(z, error, sf, dps):
    """Certified radius about the mpmath root ``z`` (error estimate ``error``)."""
    with flint.ctx.workprec(_prec_bits(dps)):
        sf_ball = _sf_ball(sf, dps)
        floor = abs(z) * mpmath.mpf(10) ** (-(dps + GUARD // 2))
        for widen in _WIDENINGS:
            rho = krawczyk_root(z, sf_ball, max(widen * error, floor))
            if rho is not None:
                return rho
    raise CheckFailed(f"Krawczyk test failed for the root {mpmath.nstr(z, 15)} at "
                      f"S_f* = {mpmath.nstr(sf, 15)}: raise dps or move away from S_c")


def certify_roots(rootset):
    """Certified radii (mpf) of the roots of ``rootset`` (a RootSet or PathPoint).

    Each disc |λ − root.value| ≤ radius provably contains exactly one root of K;
    the discs are checked to be pairwise disjoint.
    """
    with mpmath.workdps(rootset.dps + GUARD):
        radii = [certify_root(r.value, r.error, rootset.sf, rootset.dps)
                 for r in rootset.roots]
        for i, (a, ra) in enumerate(zip(rootset.roots, radii, strict=True)):
            for b, rb in zip(rootset.roots[i + 1:], radii[i + 1:], strict=True):
                if abs(a.value - b.value) <= ra + rb:
                    raise CheckFailed(f"certified discs of roots {a.n} and {b.n} overlap")
        return radii


@dataclass(frozen=True)
class CriticalBox:
    """Certified box about (λ_c, S_c): exactly one double root with
    |λ − lambda_crit| ≤ radius_lambda and |S_f* − sf_crit| ≤ radius_sf."""

    lambda_crit: mpmath.mpf
    sf_crit: mpmath.mpf
    radius_lambda: mpmath.mpf
    radius_sf: mpmath.mpf

    @property
    def radius(self):
        return max(self.radius_lambda, self.radius_sf)


def _system(lam, sf):
    return [gen.E_sf_00(ARB, lam, sf), gen.E_sf_10(ARB, lam, sf)]


def _jacobian(lam, sf):
    return [[gen.E_sf_10(ARB, lam, sf), gen.E_sf_01(ARB, lam, sf)],
            [gen.E_sf_20(ARB, lam, sf), gen.E_sf_11(ARB, lam, sf)]]


def _inverse_mid(J):
    (a, b), (c, d) = [[x.real.mid() for x in row] for row in J]
    det = a * d - b * c
    return [[(d / det).mid(), (-b / det).mid()], [(-c / det).mid(), (a / det).mid()]]


def krawczyk_critical(lam, sf, r):
    """(ρ_λ, ρ_S) for the box of half-width r about (lam, sf), or None."""
    xt = [to_arb(lam), to_arb(sf)]
    X = [to_arb(lam, r), to_arb(sf, r)]
    F = [v.real for v in _system(*xt)]
    JX = [[v.real for v in row] for row in _jacobian(*X)]
    Y = _inverse_mid(_jacobian(*xt))
    out = []
    for i in range(2):
        k = xt[i] - (Y[i][0] * F[0] + Y[i][1] * F[1])
        for j in range(2):
            ident = 1 if i == j else 0
            coeff = ident - (Y[i][0] * JX[0][j] + Y[i][1] * JX[1][j])
            k += coeff * (X[j] - xt[j])
        if not X[i].contains_interior(k):
            return None
        out.append(_upper(abs(k - xt[i])))
    return tuple(out)


def certify_critical(cp):
    """Certified box about the double root of :class:`eigen.critical.CriticalPoint`."""
    with mpmath.workdps(cp.dps + GUARD), flint.ctx.workprec(_prec_bits(cp.dps)):
        error = max(cp.lambda_error, cp.sf_error)
        floor = mpmath.mpf(10) ** (-(cp.dps + GUARD // 2))
        for widen in _WIDENINGS:
            radii = krawczyk_critical(cp.lambda_crit, cp.sf_crit, max(widen * error, floor))
            if radii is not None:
                return CriticalBox(cp.lambda_crit, cp.sf_crit, *radii)
    raise CheckFailed("Krawczyk test failed for the double root (λ_c, S_c): raise dps")
