"""Certified enclosures of the roots, their coefficients and the double root, in Arb.

mpmath is the working engine; python-flint (Arb) is the certificate.  The
generated closed forms (:mod:`symbolic.generated`) are evaluated with a context
whose numbers are Arb balls (:class:`~slump.eigen.arb.ArbContext`), so every value
is an enclosure and the 0F1 functions are ``acb.hypgeom_0f1`` with rigorous error
bounds.  Flint's precision is set only through :func:`slump.eigen.arb.workprec`
and mpmath numbers are made in private contexts, so all of this is thread-safe.

*Krawczyk test for one root* (the entire form E of K (3.25)).  Let X be the square
box of half-width r about the mpmath root z̃, Y = 1/E'(z̃) (a point) and

    K(X) = z̃ − Y·E(z̃) + (1 − Y·E'(X))·(X − z̃),

with E'(X) the ball enclosure of E' over the whole box (the rigorous derivative
bound).  If K(X) lies in the interior of X, X holds exactly one root and the root
lies in K(X).  The certified radius ρ is an upper bound of |K(X) − z̃|: the disc
of radius ρ about z̃ lies in X (ρ < r is required), hence contains exactly one root.
Newton's method in Arb first refines the mpmath root (the precision raised by what the
0F1 values lose at |λ|, :func:`eigen.count.growth_bits`), so the box is tight: its
relative half-width is about 2^-(working bits).  A real z̃ gives a
box symmetric about the real axis, so its single root is real (E(λ̄) = conj E(λ)).

*A certified root set* (:func:`certify_modes`) adds to the discs: that they are
pairwise disjoint and inside a circle |λ| = R on which the winding number of E is
proven (:mod:`eigen.count`) to equal their number, so no root in |λ| < R is
missing; balls of C_n, C'_n (3.28) and B_n = B(φ_n, φ_n) from their closed forms
over the boxes; and, where it can be proven, that every root outside the circle is
real.  The last statement rests on the Pontryagin-space structure of the bypass
operator L(S, u) = (−8h∫u, S + Mu) (:mod:`symbolic.bypass`): L is symmetric for the
Hermitian form [x, y] = −ST̄/(8h) + ∫u v̄, which has one negative square.  An
eigenvector x of a non-real root is neutral ([x, x] = 0), and eigenvectors of two
roots λ, μ with λ ≠ μ̄ are [·,·]-orthogonal; so two roots in the upper half plane, or
one there and a real root whose eigenvector has B_n < 0, would span a
two-dimensional non-positive subspace, which meets the positive subspace {0} × L²
(codimension one) in a nonzero vector: impossible.  Hence a certified non-real root
in the disc (or a certified real root with B_n < 0) proves that all other roots are
real, and the real ones outside the disc are > R (E < 0 for λ ≤ 0).

*Critical box.*  The same test for F = (E, ∂E/∂λ) in (λ, S_f*) with the 2×2
Jacobian ``[[E_λ, E_S], [E_λλ, E_λS]]`` over the box (§3.2, :mod:`eigen.critical`).
"""

from dataclasses import dataclass, replace

import flint
import mpmath
from flint import acb, arb
from slump.symbolic import generated as gen

from .accuracy import private_context
from .arb import (
    ARB,
    ArbContext,
    bits,
    exact_ball,
    mid_mpc,
    mid_mpf,
    radius_mpf,
    to_acb,
    to_arb,
    upper_mpf,
    workprec,
)
from .count import count_zeros, growth_bits
from .errors import CheckFailed, InputError
from .estimate import Estimate

__all__ = ["ARB", "ArbContext", "CertifiedMode", "CertifiedRoots", "CriticalBox", "as_estimate",
           "certified_roots", "certify_critical", "certify_first", "certify_modes",
           "certify_root", "certify_roots", "check_certify", "krawczyk_root", "mode_estimates",
           "place_circle", "to_acb", "to_arb"]

GUARD = 20
#: digits of the private context that places circles and extrapolates starting points.
START_DIGITS = 20
#: most roots a certified circle may hold.
MAX_ROOTS = 200
#: digits of the mpmath starting points of a certificate (Newton's method in Arb refines
#: them to the digits asked for).
START_DPS = 15
#: box half-widths tried, as multiples of the root's error estimate.
_WIDENINGS = (10**3, 10**6, 10**12)
#: box half-widths tried about a refined root, as multiples of the first one.
_BOX_WIDENINGS = (1, 2**10, 2**20)


def check_certify(rtol=None, n=None, *, flags=False):
    """InputError unless a certificate can be asked for: balls are proven to ``dps``
    digits, so a relative tolerance ``rtol`` (which picks an estimated path, float64 or
    mpmath) is refused, as is a root set of more than :data:`MAX_ROOTS` roots.  The
    message names the Python arguments, or with ``flags`` the command-line flags."""
    dps, rtol_name, n_name = ("--dps", "--rtol", "--n") if flags else ("dps", "rtol", "n")
    if rtol is not None:
        raise InputError(f"certify proves balls to a number of digits: give {dps}, not "
                         f"{rtol_name}, which chooses an estimated float64/mpmath path")
    if n is not None and n > MAX_ROOTS:
        raise InputError(f"at most {MAX_ROOTS} roots can be certified (the proven count "
                         f"needs a circle holding them all), got {n_name} = {n}")


def _sf_ball(sf, dps, ctx):
    """S_f* (an mpf read at ``dps + 20`` digits) as a ball that covers the decimal read."""
    return to_arb(sf, abs(sf) * ctx.mpf(10) ** (-(dps + 19)))


def _prec_bits(dps):
    return bits(dps, GUARD)


def _krawczyk(zt, r, E, dE):
    """K(X) for the box X of half-width ``r`` (a ball) about the exact point ``zt`` (an
    acb), or None unless K(X) lies in the interior of X and in the disc of radius r about
    ``zt`` (so the disc of radius |K − zt| lies in X and holds the root: module docstring)."""
    X = zt + acb(arb(0, r), arb(0, r))
    Y = acb(1) / dE(zt).mid()
    K = zt - Y * E(zt) + (1 - Y * dE(X)) * (X - zt)
    return K if X.contains_interior(K) and abs(K - zt) < r else None


def _refine(z, E, dE, target, lost):
    """Newton's method on the midpoints from the acb point ``z``, the useful bits doubled
    up to ``target`` (the precision minus the ``lost`` bits of the 0F1 values)."""
    p = 32
    while True:
        p = min(2 * p, target)
        with workprec(p + lost):
            for _ in range(2 if p == target else 1):
                z = (z - E(z) / dE(z)).mid()
        if p == target:
            return z


def _isolate(z, E, dE, relative_bits, lost, name, cover_start=False):
    """(z̃, K, r): z̃ the refined exact point, K ∋ the unique root of E in the box of
    half-width r about z̃ (Krawczyk); r is |z̃|·2^-relative_bits, or wider if the box
    must also hold the starting point z (``cover_start``).  ``lost`` bits of the current
    precision go to the cancellation in the 0F1 values."""
    start = to_acb(z)
    zt = _refine(start, E, dE, flint.ctx.prec - lost, lost)
    if start.imag == 0:  # Newton on a real function keeps a real start real
        zt = acb(zt.real)
    r = abs(zt).abs_upper() * arb(2) ** (-relative_bits)
    if cover_start:
        r = max(r, 4 * abs(zt - start).abs_upper())
    for widen in _BOX_WIDENINGS:
        K = _krawczyk(zt, r * widen, E, dE)
        if K is not None:
            return zt, K, r * widen
    raise CheckFailed(f"Krawczyk test failed for the root {name}: raise dps or move away "
                      "from S_c")


def krawczyk_root(z, sf, r, ctx=None):
    """Certified radius ρ < r of a disc about z holding the unique root of the box of
    half-width r about z, or None if the Krawczyk test fails (at the current flint
    precision); ``sf`` is the ball of S_f*."""
    ctx = ctx or private_context(30)
    zt = to_acb(z)
    K = _krawczyk(zt, to_arb(r), lambda x: gen.E_sf_00(ARB, x, sf),
                  lambda x: gen.E_sf_10(ARB, x, sf))
    return None if K is None else upper_mpf(abs(K - zt), ctx)


def _working_bits(h, size, prec):
    """(bits, lost) for Krawczyk and the coefficient balls at |λ| ≤ size: ``prec`` plus
    twice the bits ``lost`` by Arb's 0F1 there (once in point values, once in the growth
    of a box's radius), so the certified disc has relative radius ≈ 2^-prec and the balls
    over it keep ``prec`` bits."""
    lost = growth_bits(h, size)
    return prec + 2 * lost + 32, lost


def certify_root(z, error, sf, dps):
    """Certified radius (an mpf) of a disc about the mpmath root ``z`` holding exactly one
    root; ``sf`` is S_f* as an mpf read at ``dps + 20`` digits (the ball covers the
    decimal read).  ``error`` (the estimate of |z − root|) is only a hint."""
    ctx = private_context(dps + GUARD)
    prec = _prec_bits(dps)
    with workprec(prec):
        ball = _sf_ball(sf, dps, ctx)
        work, lost = _working_bits(gen.he(ARB, ball), abs(to_acb(z)) + 1, prec)
    name = f"{ctx.nstr(z, 15)} (S_f* = {ctx.nstr(sf, 15)})"
    with workprec(work):
        ball = _sf_ball(sf, dps, ctx)
        E = lambda x: gen.E_sf_00(ARB, x, ball)  # noqa: E731
        dE = lambda x: gen.E_sf_10(ARB, x, ball)  # noqa: E731
        zt, K, r = _isolate(z, E, dE, prec + lost, lost, name, cover_start=True)
        offset = abs(zt - to_acb(z))
        rho = abs(K - to_acb(z)).abs_upper()
        if not (offset < to_arb(ctx.mpf(error)) * _WIDENINGS[-1] and offset + rho < r):
            raise CheckFailed(f"Krawczyk test failed for the root {name}: the certified root "
                              "is not within the error estimate of the one given")
        return upper_mpf(rho, ctx)


def _check_disjoint(centres, radii, labels):
    """CheckFailed unless the discs |λ − centre| ≤ radius are pairwise disjoint."""
    for i, (a, ra) in enumerate(zip(centres, radii, strict=True)):
        for j in range(i + 1, len(centres)):
            if not abs(to_acb(a) - to_acb(centres[j])) > to_arb(ra) + to_arb(radii[j]):
                raise CheckFailed(f"certified discs of roots {labels[i]} and {labels[j]} overlap")


def certify_roots(rootset):
    """Certified radii (mpf) of the roots of ``rootset`` (a RootSet or PathPoint).

    Each disc |λ − root.value| ≤ radius provably contains exactly one root of K;
    the discs are checked to be pairwise disjoint.
    """
    radii = [certify_root(r.value, r.error, rootset.sf, rootset.dps) for r in rootset.roots]
    with workprec(_prec_bits(rootset.dps)):
        _check_disjoint([r.value for r in rootset.roots], radii, [r.n for r in rootset.roots])
    return radii


# --- a certified root set with its coefficients and its proven count ----------------
@dataclass(frozen=True)
class CertifiedMode:
    """One root λ_n with its coefficients, as balls.

    ``lam`` is a box holding exactly one root, the disc of ``radius`` (an mpf) about
    its midpoint; ``C``, ``Cprime`` (3.28) and ``norm`` (B_n = B(φ_n, φ_n)) enclose the
    closed forms at that root; ``real`` says the root is proven real; ``h`` is the ball
    of h_e* they were computed with, at ``bits`` bits.
    """

    n: int
    lam: acb
    radius: object
    C: acb
    Cprime: acb
    norm: acb
    real: bool
    h: arb
    bits: int


@dataclass(frozen=True)
class CertifiedRoots:
    """Every root of (3.25) in |λ| < ``count.radius``, certified (module docstring).

    ``modes`` are :class:`CertifiedMode` in the order given (ascending real part);
    ``count`` the proven :class:`~slump.eigen.count.Count` of the disc, equal to
    ``len(modes)``, so the set is complete.  ``exterior_real`` says every root outside
    the disc is proven real and larger than the radius (``reason`` says by which root);
    ``h`` is the ball of h_e* and ``bits`` the precision of the balls; ``evaluations``
    counts the E evaluations of the mpmath starting points.
    """

    h: arb
    modes: tuple
    count: object
    exterior_real: bool
    reason: str
    bits: int
    evaluations: int = 0

    @property
    def complete(self):
        return self.count.proven and self.count.count == len(self.modes)

    @property
    def radius(self):
        return self.count.radius


def as_estimate(ball, ctx):
    """The ball (arb or acb) as an :class:`~slump.eigen.estimate.Estimate`: its exact
    midpoint (an mpf or mpc of ``ctx``) and a proven radius (for a box, the sum of the
    half-widths: it bounds each part and the modulus), so ``printed()`` by the
    enclosure rule contains the ball."""
    if isinstance(ball, acb):
        return Estimate(mid_mpc(ball, ctx), radius_mpf(ball, ctx))
    return Estimate(mid_mpf(ball, ctx), radius_mpf(ball, ctx))


def mode_estimates(mode, ctx):
    """(λ, C, C') of a :class:`CertifiedMode` as Estimates that enclose the balls: λ the
    centre of its Krawczyk disc (the box's exact midpoint, an mpc of ``ctx``) with the
    disc's radius, C and C' by :func:`as_estimate`; real numbers (mpf) for a proven
    real root."""
    if mode.real:
        return (Estimate(mid_mpf(mode.lam.real, ctx), mode.radius),
                as_estimate(mode.C.real, ctx), as_estimate(mode.Cprime.real, ctx))
    return (Estimate(mid_mpc(mode.lam, ctx), mode.radius), as_estimate(mode.C, ctx),
            as_estimate(mode.Cprime, ctx))


def _mode_balls(n, lam, radius, h, real, work):
    C = gen.C_coef_root(ARB, lam, h)
    P = C * gen.Cprime_ratio(ARB, lam, h)
    B = gen.norm_root(ARB, lam, h)
    if real:  # the values at a real root are real; the boxes' imaginary parts only hold 0
        C, P, B = acb(C.real), acb(P.real), acb(B.real)
    return CertifiedMode(n=n, lam=lam, radius=radius, C=C, Cprime=P, norm=B, real=real, h=h,
                         bits=work)


def _mirror(mode, n):
    """The mode of the conjugate root: λ̄_n and the conjugate balls (E(λ̄) = conj E(λ))."""
    with workprec(mode.bits):
        return replace(mode, n=n, lam=mode.lam.conjugate(), C=mode.C.conjugate(),
                       Cprime=mode.Cprime.conjugate(), norm=mode.norm.conjugate())


def _certified_mode(sf, n, z, prec, ctx):
    """Krawczyk disc and coefficient balls of the root near ``z`` (refined by Newton at
    :func:`_working_bits`)."""
    with workprec(prec):
        work, lost = _working_bits(gen.he(ARB, exact_ball(sf)), abs(to_acb(z)) + 1, prec)
    with workprec(work):
        h = gen.he(ARB, exact_ball(sf))
        zt, K, _ = _isolate(z, lambda x: gen.E(ARB, x, h), lambda x: gen.dE(ARB, x, h),
                            prec + lost, lost, f"λ_{n} ≈ {ctx.nstr(z, 15)}")
        rho = upper_mpf(abs(K - zt), ctx)
        box = zt + acb(arb(0, to_arb(rho)), arb(0, to_arb(rho)))
        if _imag(z) == 0:  # a box symmetric about the real axis holds a real root
            box = acb(box.real, arb(0, to_arb(rho)))
        return _mode_balls(n, box, rho, h, _imag(z) == 0, work)


def _exterior(modes):
    """(proven, reason): every root outside the disc is real (module docstring)."""
    for m in modes:
        if not m.real and m.lam.imag > 0:
            return True, f"a non-real root λ_{m.n} in the disc (one negative square)"
    for m in modes:
        if m.real and m.norm.real < 0:
            return True, f"the real root λ_{m.n} with B_n < 0 (one negative square)"
    return False, "no certified non-real root or negative-norm real root in the disc"


def certify_modes(sf, values, radius, dps):
    """Every root of (3.25) in |λ| < radius, with C_n, C'_n (3.28) and B_n, as balls.

    Parameters
    ----------
    sf : ExactReal
        S_f* as given (:func:`slump.eigen.inputs.read_real`); enclosed exactly.
    values : list of mpmath numbers
        Starting points of the roots, ascending real part, a conjugate pair as
        α + iβ, α − iβ; each is refined by Newton's method in Arb before its Krawczyk
        test, so a few correct digits serve.
    radius : mpf
        The circle; it must hold exactly these roots.
    dps : int
        Digits of the balls (working bits :func:`slump.eigen.arb.bits` (dps, 20)).

    Returns
    -------
    CertifiedRoots

    Raises
    ------
    CheckFailed
        When a Krawczyk test fails, two discs overlap, a disc reaches the circle or the
        proven count of the circle differs from ``len(values)``.
    """
    ctx = private_context(dps + GUARD)
    prec = _prec_bits(dps)
    modes, centres, radii = [], [], []
    for n, z in enumerate(values, start=1):
        if modes and not modes[-1].real and _is_conjugate(z, values[n - 2]):
            modes.append(_mirror(modes[-1], n))
        else:
            modes.append(_certified_mode(sf, n, z, prec, ctx))
        centres.append(mid_mpc(modes[-1].lam, ctx))
        radii.append(modes[-1].radius)
    with workprec(prec):
        h = gen.he(ARB, exact_ball(sf))
        _check_disjoint(centres, radii, [m.n for m in modes])
        R = to_arb(radius)
        for z, rho, m in zip(centres, radii, modes):
            if not abs(to_acb(z)) + to_arb(rho) < R:
                raise CheckFailed(f"the certified disc of λ_{m.n} reaches the circle |λ| = "
                                  f"{ctx.nstr(radius, 8)}")
    count = count_zeros(lambda: gen.he(ARB, exact_ball(sf)), radius, ctx)
    if count.count != len(modes):
        raise CheckFailed(f"the circle |λ| = {ctx.nstr(radius, 8)} holds {count.count} roots "
                          f"(proven), {len(modes)} were certified")
    proven, reason = _exterior(modes)
    return CertifiedRoots(h=h, modes=tuple(modes), count=count, exterior_real=proven,
                          reason=reason, bits=prec)


def _imag(z):
    return z.imag if hasattr(z, "_mpc_") else 0


def _is_conjugate(z, previous):
    return _imag(previous) > 0 and z == previous.conjugate()


# --- where the circle goes: between two real roots beyond the ones asked for ------------
def _real(z):
    return _imag(z) == 0


def _circle(values, n):
    """(k, R): the smallest k ≥ n with λ_{k+1} real beyond every |λ_j|, j ≤ k, and R
    halfway (an exact mpf), or None when ``values`` is too short."""
    for k in range(n, len(values)):
        nxt = values[k]
        inner = max(abs(v) for v in values[:k])
        if _real(nxt) and nxt > inner:
            return k, (inner + nxt) / 2
    return None


def _next_real_root(last, h, ctx):
    """The real root after the real root ``last`` (a starting point only): κ = (4/3)h^{3/4}λ^{1/2}
    advances by about π per root (the zeros of J_{-1/3}), then Newton's method on E."""
    if not _real(last):
        raise CheckFailed("the starting roots end with a complex root; give more of them")
    kappa = 4 * ctx.sqrt(ctx.mpf(last)) * h ** (ctx.mpf(3) / 4) / 3
    lam = (3 * (kappa + ctx.pi) / 4) ** 2 / h ** (ctx.mpf(3) / 2)
    for _ in range(40):
        step = gen.E(ctx, lam, h) / gen.dE(ctx, lam, h)
        lam -= step
        if abs(step) <= lam * ctx.eps * 16:
            return lam
    raise CheckFailed(f"no starting point for the root after {ctx.nstr(last, 10)}")


def place_circle(sf, values, n, radius_needed=0):
    """(values, k, R): a circle |λ| = R halfway between two real roots that holds the first
    k ≥ n of ``values`` (starting points, ascending real part) and has R ≥
    ``radius_needed``; ``values`` is extended by real roots extrapolated one at a time
    (κ advancing by π, Newton's method in a 20-digit private context) where it is too
    short.  Only a placement: :func:`certify_modes` proves what the circle holds."""
    values = list(values)
    ctx = private_context(START_DIGITS)
    h = gen.he(ctx, sf.at(START_DIGITS))
    k = n
    while True:
        placed = _circle(values, k)
        if placed is not None and placed[1] >= radius_needed:
            return values, placed[0], placed[1]
        if placed is not None:
            k = placed[0] + 1
        kappa = (4 * h ** (ctx.mpf(3) / 4) / 3) * (ctx.sqrt(ctx.mpf(radius_needed))
                                                    - ctx.sqrt(ctx.mpf(abs(values[-1]))))
        if len(values) + max(0, int(kappa / ctx.pi)) > MAX_ROOTS:  # κ advances by ≈ π a root
            raise CheckFailed(f"a circle of radius {ctx.nstr(ctx.mpf(radius_needed), 5)} would "
                              f"hold more than {MAX_ROOTS} roots at S_f* = {sf}: too many modes "
                              "for a certified series (brittle slope or too many digits)")
        values.append(_next_real_root(values[-1], h, ctx))


def certify_first(sf, values, n, dps, radius_needed=0):
    """The first ``n`` roots of (3.25) certified, with every further root up to a circle
    (:func:`place_circle`, :func:`certify_modes`): the set a table row, ``roots
    --certify`` or a certified series needs.

    Parameters
    ----------
    sf : ExactReal
        S_f* as given.
    values : list of mpmath numbers
        Starting points of at least the first ``n`` roots (ascending real part).
    n : int
        Roots that must lie in the certified disc.
    dps : int
        Digits of the balls.
    radius_needed : number, optional
        Smallest radius of the circle.

    Returns
    -------
    CertifiedRoots
    """
    values, k, R = place_circle(sf, values, n, radius_needed)
    return certify_modes(sf, values[:k], R, dps)


def certified_roots(sf, n, dps, start=None, radius_needed=0):
    """The first ``n`` roots of (3.25), and the next ones up to a circle, certified: the
    one path to a certified root set (``slump.roots(certify=True)``, a certified avalanche).

    Parameters
    ----------
    sf : ExactReal (or any input :func:`slump.eigen.inputs.read_real` reads)
        S_f* > 1 as given.
    n : int
        Roots that must lie in the certified disc.
    dps : int
        Digits of the balls.
    start : RootSet, optional
        Starting points: the mpmath roots of :func:`slump.eigen.roots.find_roots` (by
        default its first n + 2 at :data:`START_DPS` digits, so that they end past a pair).
    radius_needed : number, optional
        Smallest radius of the circle.

    Returns
    -------
    CertifiedRoots
        Balls of λ_k, C_k, C'_k for every root in |λ| < R (at least ``n``), disjoint,
        with the proven count of the circle.
    """
    from .inputs import read_real
    from .roots import find_roots

    sf = read_real(sf, "sf")
    if start is None:
        start = find_roots(sf, n + 2, dps=START_DPS)
    cert = certify_first(sf, [r.value for r in start.roots], n, dps, radius_needed)
    return replace(cert, evaluations=start.evaluations)


# --- the double root ------------------------------------------------------------------
@dataclass(frozen=True)
class CriticalBox:
    """Certified box about (λ_c, S_c): exactly one double root with
    |λ − lambda_crit| ≤ radius_lambda and |S_f* − sf_crit| ≤ radius_sf; ``he_crit``
    is the ball of h_e* (3.7) over the S_c interval (None if not computed)."""

    lambda_crit: mpmath.mpf
    sf_crit: mpmath.mpf
    radius_lambda: mpmath.mpf
    radius_sf: mpmath.mpf
    he_crit: arb = None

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


def krawczyk_critical(lam, sf, r, ctx=None):
    """(ρ_λ, ρ_S) for the box of half-width r about (lam, sf), or None."""
    ctx = ctx or private_context(30)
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
        out.append(upper_mpf(abs(k - xt[i]), ctx))
    return tuple(out)


def certify_critical(cp):
    """Certified box about the double root of :class:`eigen.critical.CriticalPoint`."""
    ctx = private_context(cp.dps + GUARD)
    with workprec(_prec_bits(cp.dps)):
        error = max(ctx.mpf(cp.lambda_error), ctx.mpf(cp.sf_error))
        floor = ctx.mpf(10) ** (-(cp.dps + GUARD // 2))
        for widen in _WIDENINGS:
            radii = krawczyk_critical(cp.lambda_crit, cp.sf_crit, max(widen * error, floor), ctx)
            if radii is not None:
                he = gen.he(ARB, to_arb(cp.sf_crit, radii[1]))
                return CriticalBox(cp.lambda_crit, cp.sf_crit, *radii, he_crit=he)
    raise CheckFailed("Krawczyk test failed for the double root (λ_c, S_c): raise dps")

