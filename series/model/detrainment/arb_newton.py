"""Taylor polynomials of the arrest system in Arb balls, by Newton's iteration on power series.

The one series engine of the detrainment stage at high precision: the estimated arrest
(:mod:`series.model.detrainment.arrest`, which reads the midpoints and the radii) and the proven one
(:mod:`series.proof.arrest`, which keeps the balls) both take their step polynomials from
:func:`expand`.  The arithmetic is python-flint's ``arb_series`` (products, truncation and
rigorous radii in C), so the rounding of every coefficient is carried by its radius
instead of being estimated.

Newton's iteration doubles the number of correct coefficients each round (Brent & Kung
1978; Bostan, Chyzak, Ollivier, Salvy, Schost & Sedoglavic 2007): with (S*, v = w^{1/3})
correct to order m, and the fundamental matrix Y of δ' = J δ and Z = Y^{-1} correct to
order m,

    y <- y - Y ∫ Z (y' - F(y))                                (correct to order 2m),
    Y <- Y - Y ∫ Z (Y' - J Y),   Z <- Z + Z (I - Y Z)           (order 2m).

The rates and the Jacobian are the polynomials in (S*, v, ū*, U, Q = 1/D) of
:data:`slump.symbolic.detrainment.newton_rhs` (generated), Q refined by Q <- Q(2 - DQ)
alongside; t* is then one integral.  The iteration is an exact algebraic algorithm, so
run on balls from exact starting values its coefficients are balls holding the exact
Taylor coefficients of the solution through that start (the leading coefficients of
each residual, zero in exact arithmetic, are dropped, not rounded).  Callers hold
:data:`slump.eigen.arb.FLINT_LOCK` through :func:`slump.eigen.arb.series_workprec`
(flint's precision and series length are process-global).
"""

import math

from flint import arb, arb_series
from slump.eigen.arb import ARB, mid_mpf, series_workprec, to_arb, upper_mpf
from slump.series.model.detrainment.taylor import horner, step_size
from slump.symbolic import generated as gen

#: bits of the balls beyond the context's precision, at least.  The radii say what the
#: iteration lost, and decide: an expansion whose radii, summed over the step the
#: tolerance allows, exceed ROUNDING_SHARE of that tolerance is computed again with as
#: many more bits.  Near arrest the series scale H is long, the fundamental matrix decays
#: like e^{-LσH} and its inverse grows like e^{LσH} (L the Jacobian's size), so Newton's
#: correction Y ∫ Z (…) cancels up to L·H·log2(e) bits: the next expansion starts from
#: the bits the last one needed, in proportion to their scales H.
GUARD_BITS = 32
#: the largest share of a step's tolerance left to the radii of its coefficients.
ROUNDING_SHARE = 2.0 ** -10
#: bits added beyond the learnt or measured need.
RETRY_BITS = 16


def _series(coefficients, n):
    return arb_series(coefficients, prec=n)


def _low(x, m):
    """The first m coefficients."""
    return _series(x.coeffs()[:m], m)


def _over(x, j):
    """x / τ^j (its first j coefficients are zero in exact arithmetic)."""
    return _series(x.coeffs()[j:], x.prec - j)


def _times(x, j):
    """x · τ^j."""
    return _series([arb(0)] * j + x.coeffs(), x.prec + j)


def _extended(x, n):
    """The same coefficients, valid to length n (the new ones zero so far)."""
    return _series(x.coeffs(), n)


def _integral_over(x, m):
    """∫ τ^{m-1} x dτ / τ^m: coefficient k divided by k + m."""
    return _series([c / (k + m) for k, c in enumerate(x.coeffs())], x.prec)


def _exponential(value, rate, n):
    """value · e^{rate τ} to length n."""
    return _series([arb(0), rate], n).exp() * value


def expand(y, order, phi, psi, H=1):
    """Coefficient lists (t*, S*, w, ū*, U) of the arrest system through the state ``y``
    (balls, the scaled arrest variables of :mod:`series.model.detrainment.arrest`) to ``order``, in
    powers of the step in s; balls at flint's current precision.

    Parameters
    ----------
    y : sequence of arb
        (t*, S*, w, ū*, U) at the start of the step (S* < 0 < w, ū*, U).
    order : int
        Taylor order K (K + 1 coefficients per component).
    phi, psi : arb
        The frozen shape factors (3.35).
    H : arb or number, optional
        The series are computed in σ = τ/H and returned in powers of τ: with H near the
        radius of convergence the coefficients in σ are of order one, and so are their
        radii relative to the working precision (in powers of τ a coefficient's radius
        need not shrink with its size).

    Returns
    -------
    tuple of list of arb
        The coefficients of t*, S*, w, ū*, U.
    """
    t0, S0, w0, ub0, U0 = y
    N = order + 1
    H = arb(H)
    ub, U_all = _exponential(ub0, -H, N), _exponential(U0, -8 * H / 3, N)
    S, v = _series([S0], 1), _series([w0 ** (arb(1) / 3)], 1)
    D0 = -phi * w0 * gen.arrest_dub_dt(ARB, S0, w0, phi, psi)
    Q = _series([1 / D0], 1)
    one, zero = _series([arb(1)], 1), _series([], 1)
    Y, Z = [one, zero, zero, one], [one, zero, zero, one]
    lengths = [N]  # each round doubles the correct orders: ..., ⌈N/4⌉, ⌈N/2⌉, N
    while lengths[-1] > 1:
        lengths.append((lengths[-1] + 1) // 2)
    m = 1  # S, v correct to order m; Y, Z too
    for n in reversed(lengths[:-1]):
        S, v, Q = _extended(S, n), _extended(v, n), _extended(Q, n)
        Y, Z = [_extended(x, n) for x in Y], [_extended(x, n) for x in Z]
        U = _low(U_all, n)
        S, v, Q = _correct(S, v, Q, U, Y, Z, phi, psi, H, m)
        if n < N:
            Y, Z, Q = _fundamental(S, v, Q, U, Y, Z, phi, psi, H, m)
        m = n
    _, Ft = gen.arrest_newton_time_rate(ARB, S, v, ub, Q, phi, psi)
    t = (Ft * H).integral() + t0
    powers = [arb(1)]
    for _ in range(1, N):
        powers.append(powers[-1] / H)
    return tuple([c * p for c, p in zip(_padded(x, N), powers)]
                 for x in (t, S, v * v * v, ub, U_all))


def _padded(x, n):
    c = x.coeffs()[:n]
    return c + [arb(0)] * (n - len(c))


def _correct(S, v, Q, U, Y, Z, phi, psi, H, m):
    """One Newton correction of (S, v) to their full length, y - Y ∫ Z (y' - F(y)), with Q
    refined.  The
    residual is O(τ^{m-1}) and the correction O(τ^m), so only the first m coefficients of
    Y and Z enter (half-length products)."""
    Q, FS, Fv = gen.arrest_newton_rates(ARB, S, v, U, Q, phi, psi)
    rS, rv = _over(S.derivative() - FS * H, m - 1), _over(v.derivative() - Fv * H, m - 1)
    Zl, Yl = [_low(x, m) for x in Z], [_low(x, m) for x in Y]
    a = _integral_over(Zl[0] * rS + Zl[1] * rv, m)
    b = _integral_over(Zl[2] * rS + Zl[3] * rv, m)
    return S - _times(Yl[0] * a + Yl[1] * b, m), v - _times(Yl[2] * a + Yl[3] * b, m), Q


def _fundamental(S, v, Q, U, Y, Z, phi, psi, H, m):
    """Y <- Y - Y ∫ Z (Y' - J Y) and Z <- Z + Z (I - Y Z) from order m to their full
    length at the corrected (S, v), with Q refined there."""
    Q, *J = gen.arrest_newton_jacobian(ARB, S, v, U, Q, phi, psi)
    J = [x * H for x in J]
    E = [_over(Y[0].derivative() - (J[0] * Y[0] + J[1] * Y[2]), m - 1),
         _over(Y[1].derivative() - (J[0] * Y[1] + J[1] * Y[3]), m - 1),
         _over(Y[2].derivative() - (J[2] * Y[0] + J[3] * Y[2]), m - 1),
         _over(Y[3].derivative() - (J[2] * Y[1] + J[3] * Y[3]), m - 1)]
    Zl, Yl = [_low(x, m) for x in Z], [_low(x, m) for x in Y]
    W = [_integral_over(Zl[0] * E[0] + Zl[1] * E[2], m),
         _integral_over(Zl[0] * E[1] + Zl[1] * E[3], m),
         _integral_over(Zl[2] * E[0] + Zl[3] * E[2], m),
         _integral_over(Zl[2] * E[1] + Zl[3] * E[3], m)]
    Y = [Y[0] - _times(Yl[0] * W[0] + Yl[1] * W[2], m),
         Y[1] - _times(Yl[0] * W[1] + Yl[1] * W[3], m),
         Y[2] - _times(Yl[2] * W[0] + Yl[3] * W[2], m),
         Y[3] - _times(Yl[2] * W[1] + Yl[3] * W[3], m)]
    P = [_over(1 - (Y[0] * Z[0] + Y[1] * Z[2]), m), _over(-(Y[0] * Z[1] + Y[1] * Z[3]), m),
         _over(-(Y[2] * Z[0] + Y[3] * Z[2]), m), _over(1 - (Y[2] * Z[1] + Y[3] * Z[3]), m)]
    Z = [Z[0] + _times(Zl[0] * P[0] + Zl[1] * P[2], m),
         Z[1] + _times(Zl[0] * P[1] + Zl[1] * P[3], m),
         Z[2] + _times(Zl[2] * P[0] + Zl[3] * P[2], m),
         Z[3] + _times(Zl[2] * P[1] + Zl[3] * P[3], m)]
    return Y, Z, Q


class BallExpansion:
    """``expand(y, order)`` for :func:`series.model.detrainment.taylor.integrate` on a private
    mpmath context: :func:`expand` on balls from the exact state ``y``, the midpoints returned as
    numbers of ``ctx``, and the radii (exact upper bounds, mpf) kept in ``radii`` for the
    step's rounding estimate.

    The series variable is scaled by an estimate H of the radius of convergence, tracked
    from step to step (the root test on the last coefficients of S* and w, grown by half
    for the next point; ``radius`` is the first one), and ``step_limit`` = H caps the step.
    ``atol(y)`` -> {i: tolerance} of the ``controlled`` components (as for
    :func:`series.model.detrainment.taylor.integrate`) sets the precision: see :data:`GUARD_BITS`.
    """

    def __init__(self, ctx, phi, psi, radius, atol, controlled):
        self.ctx, self.phi, self.psi = ctx, to_arb(phi), to_arb(psi)
        self.H, self.atol, self.controlled = ctx.mpf(radius), atol, controlled
        self.needed = (0, 1)  # (bits, at scale H) of the last expansion
        self.radii = self.step_limit = None

    def __call__(self, y, order, H=None):
        ctx = self.ctx
        H = self.H if H is None else ctx.mpf(H)
        bits, scale = self.needed
        guard = max(GUARD_BITS, math.ceil(bits * float(H) / scale)) + RETRY_BITS
        while True:
            with series_workprec(ctx.prec + guard, order + 2):
                balls = expand([to_arb(x) for x in y], order, self.phi, self.psi, to_arb(H))
                mids = tuple([mid_mpf(c, ctx) for c in x] for x in balls)
                radii = tuple([upper_mpf(arb(c.rad()), ctx) for c in x] for x in balls)
            short = self._shortfall(y, mids, radii, H)
            self.needed = (guard + short, float(H))
            if short <= 0:
                break
            guard += short + RETRY_BITS
        self.radii, self.step_limit = radii, H
        self.H = 3 * radius_estimate(ctx, mids, (1, 2)) / 2
        return mids

    def _shortfall(self, y, mids, radii, H):
        """Bits by which the radii, summed over the step, exceed ROUNDING_SHARE of the
        tolerance of the controlled components (negative: the bits to spare)."""
        ctx, tol = self.ctx, self.atol(y)
        h = min(H, step_size(mids, self.controlled, tol, ctx))
        spread = max(horner(radii[i], h) / (ROUNDING_SHARE * tol[i]) for i in self.controlled)
        return math.ceil(float(ctx.log(spread, 2))) if spread > 0 else -GUARD_BITS


def radius_estimate(ctx, coefficients, components):
    """min over ``components`` of (|a_0| / |a_K|)^{1/K} (the root test on the last term)."""
    out = ctx.inf
    for i in components:
        c = coefficients[i]
        K = len(c) - 1
        if c[K] != 0:
            out = min(out, (max(abs(c[0]), ctx.eps) / abs(c[K])) ** (ctx.mpf(1) / K))
    return out
