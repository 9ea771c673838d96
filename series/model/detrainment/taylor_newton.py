"""Taylor coefficients of the arrest system by Newton's iteration on truncated power series.

The accelerator of :mod:`series.model.detrainment.taylor` at high precision.  The generated
recurrences
cost about N² Python-level multiplications per step of order N; here a step costs a
hundred or so products of whole length-N series, each done by python-flint's
``fmpz_poly.mul_low`` (Kronecker substitution and GMP's FFT, in C).  Newton's iteration
doubles the number of correct coefficients each round (Brent & Kung 1978; Bostan,
Chyzak, Ollivier, Salvy, Schost & Sedoglavic 2007): with y correct to order m and the
fundamental matrix Y of δ' = J(y) δ and Z = Y^{-1} correct to order m,

    y <- y - Y ∫ Z (y' - F(y))                       (y correct to order 2m),
    Y <- Y - Y ∫ Z (Y' - J(y) Y),   Z <- Z + Z (I - Y Z)     (order 2m).

The state is (S*, v = w^{1/3}); the rates and the Jacobian are polynomials in S*, v,
ū*, U and Q = 1/D (:data:`slump.symbolic.detrainment.newton_rhs`, printed by
:mod:`slump.symbolic.codegen`), Q refined by Q <- Q(2 - DQ) alongside; t* is then one
integral.  The series are in σ = τ/H with H about the radius of convergence, so that
their coefficients are of order one, and in fixed point: coefficient k is an integer
times 2^-P, P the context's precision plus :func:`guard_bits` (absolute precision is
what a step needs: it is evaluated at σ = h/H ≈ e^{-2}).  The result is the Taylor
polynomial the recurrences give (``tests/test_taylor.py`` compares them), as mpf
coefficient lists in powers of τ.  No global state is touched: fmpz arithmetic has no
precision setting.
"""

import math
from types import SimpleNamespace

from flint import fmpz, fmpz_poly
from slump.symbolic import generated as gen

#: bits beyond the context's precision of the fixed-point series: a fixed part ...
GUARD_BITS = 64
#: ... and a part growing with the order.  The rounding of the fixed-point products is
#: amplified through the iteration, in S* more than in t*: measured from the 40-digit
#: start of S_f* = 3 (the same start at 20 more digits as reference), S_a* loses 5 bits
#: at order 542, 27 at 896, 83 at 1250 and 126 at 1782 (300, 500, 700, 1000 digits;
#: at order 1250 86 bits for S_f* = 2.2, 19 for 7.7), at most 0.16 bit per order;
#: 64 bits alone made S_a*'s error 9x its estimate at 700 digits and 1e23x at 1000.
#: Half a bit per order is three times that slope.
GUARD_BITS_PER_ORDER = 0.5


def guard_bits(order):
    """Bits beyond the context's precision for series of order ``order``."""
    return GUARD_BITS + math.ceil(GUARD_BITS_PER_ORDER * order)


class _Ring:
    """Subtraction and the reflected operators from +, unary - and * (both kinds below)."""

    __slots__ = ()

    def __radd__(self, o):
        return self + o

    def __sub__(self, o):
        return self + (-o)

    def __rsub__(self, o):
        return (-self) + o

    def __rmul__(self, o):
        return self * o


class _Scalar(_Ring):
    """A fixed-point number v·2^-P (series-independent factors of the closed forms)."""

    __slots__ = ("v", "P")

    def __init__(self, v, P):
        self.v, self.P = v, P

    def _other(self, o):
        return o.v if isinstance(o, _Scalar) else o << self.P

    def __add__(self, o):
        if isinstance(o, _Series):
            return o + self
        return _Scalar(self.v + self._other(o), self.P)

    def __neg__(self):
        return _Scalar(-self.v, self.P)

    def __mul__(self, o):
        if isinstance(o, _Series):
            return o * self
        if isinstance(o, _Scalar):
            return _Scalar((self.v * o.v) >> self.P, self.P)
        return _Scalar(self.v * o, self.P)

    def __truediv__(self, o):
        if isinstance(o, _Scalar):
            return _Scalar((self.v << self.P) // o.v, self.P)
        return _Scalar(self.v // o, self.P)

    def __pow__(self, n):
        out = _Scalar(1 << self.P, self.P)
        for _ in range(n):
            out = out * self
        return out


class _Series(_Ring):
    """A power series truncated to n coefficients, coefficient k = p_k·2^-P."""

    __slots__ = ("p", "n", "P")

    def __init__(self, p, n, P):
        self.p, self.n, self.P = p, n, P

    def _new(self, p, n):
        if p.length() > n:
            p = p.truncate(n)
        return _Series(p, n, self.P)

    def __add__(self, o):
        if isinstance(o, _Series):
            return self._new(self.p + o.p, min(self.n, o.n))
        return self._new(self.p + (o.v if isinstance(o, _Scalar) else o << self.P), self.n)

    def __neg__(self):
        return _Series(-self.p, self.n, self.P)

    def __mul__(self, o):
        if isinstance(o, _Series):
            n = min(self.n, o.n)
            return _Series(self.p.mul_low(o.p, n) // fmpz(1 << self.P), n, self.P)
        if isinstance(o, _Scalar):
            return _Series((self.p * o.v) // fmpz(1 << self.P), self.n, self.P)
        return _Series(self.p * o, self.n, self.P)

    def __truediv__(self, o):
        return _Series(self.p // o, self.n, self.P)

    def derivative(self):
        return _Series(self.p.derivative(), self.n - 1, self.P)

    def integral(self):
        c = self.p.coeffs()
        return _Series(fmpz_poly([0] + [a // (k + 1) for k, a in enumerate(c)]),
                       self.n + 1, self.P)

    def low(self, m):
        """The first m coefficients (a series valid to length m)."""
        return _Series(self.p.truncate(m), m, self.P)

    def over(self, j):
        """The series divided by τ^j (its first j coefficients are zero to rounding)."""
        return _Series(self.p.right_shift(j), self.n - j, self.P)

    def times(self, j):
        """The series times τ^j."""
        return _Series(self.p.left_shift(j), self.n + j, self.P)

    def extended(self, n):
        """The same coefficients, valid to length n (the new ones are zero so far)."""
        return _Series(self.p, n, self.P)

    def values(self):
        """The n coefficients as Python ints (scaled by 2^P)."""
        c = [int(a) for a in self.p.coeffs()[:self.n]]
        return c + [0] * (self.n - len(c))


def _fixed(x, P):
    """An mpf as an integer times 2^-P (rounded down)."""
    sign, man, exp, _ = x._mpf_
    man = -int(man) if sign else int(man)
    shift = exp + P
    return man << shift if shift >= 0 else man >> -shift


def expand(ctx, y, order, phi, psi, H):
    """Coefficient lists (t, S, w, ub, U) of the arrest system at state ``y`` (mpf of
    ``ctx``) to ``order``, in powers of the step τ, from series in σ = τ/H."""
    N, P = order + 1, ctx.prec + guard_bits(order)
    sc = SimpleNamespace(mpf=lambda x: _Scalar(int(x) << P, P))
    series = lambda values, n: _Series(fmpz_poly(values), n, P)  # noqa: E731
    t0, S0, w0, u0, U0 = (_fixed(x, P) for x in y)
    ph, ps, h = (_Scalar(_fixed(x, P), P) for x in (phi, psi, ctx.mpf(H)))
    uc, Uc = [u0], [U0]
    for k in range(1, N):
        uc.append(-((uc[-1] * h.v) >> P) // k)
        Uc.append(-((Uc[-1] * h.v * 8) >> P) // (3 * k))
    v0 = _fixed(ctx.cbrt(y[2]), P)
    S, v = series([S0], 1), series([v0], 1)
    # D = -φ w dū*/dt* at the start (the denominator of the rates)
    D0 = -phi * y[2] * gen.arrest_dub_dt(ctx, y[1], y[2], phi, psi)
    Q = series([_fixed(1 / D0, P)], 1)
    one, zero = series([1 << P], 1), series([], 1)
    Y, Z = [one, zero, zero, one], [one, zero, zero, one]
    lengths = [N]  # each round doubles the correct orders: ..., ⌈N/4⌉, ⌈N/2⌉, N
    while lengths[-1] > 1:
        lengths.append((lengths[-1] + 1) // 2)
    m = 1  # S, v correct to order m; Y, Z too
    for n in reversed(lengths[:-1]):
        S, v, Q = S.extended(n), v.extended(n), Q.extended(n)
        Y, Z = [x.extended(n) for x in Y], [x.extended(n) for x in Z]
        U = series(Uc[:n], n)
        S, v, Q = _correct(sc, S, v, Q, U, Y, Z, h, ph, ps, m)
        if n < N:
            Y, Z, Q = _fundamental(sc, S, v, Q, U, Y, Z, h, ph, ps, m)
        m = n
    _, Ft = gen.arrest_newton_time_rate(sc, S, v, series(uc, N), Q, ph, ps)
    t = (Ft * h).integral() + _Scalar(t0, P)
    w = v * v * v
    scale, powers = ctx.mpf(2) ** -P, [ctx.mpf(1)]
    for _ in range(1, N):
        powers.append(powers[-1] / H)
    out = [[a * scale * p for a, p in zip(x.values(), powers)] for x in (t, S, w)]
    ub, Uk = [y[3]], [y[4]]
    for k in range(order):
        ub.append(-ub[-1] / (k + 1))
        Uk.append(-8 * Uk[-1] / (3 * (k + 1)))
    return out[0], out[1], out[2], ub, Uk


def _correct(sc, S, v, Q, U, Y, Z, h, ph, ps, m):
    """One Newton correction of (S, v) to length 2m: y - Y ∫ Z (y' - H F(y)), with Q
    refined.  The residual is O(τ^{m-1}) and the correction O(τ^m), so only the first m
    coefficients of Y and Z enter (half-length products)."""
    Q, FS, Fv = gen.arrest_newton_rates(sc, S, v, U, Q, ph, ps)
    rS, rv = (S.derivative() - FS * h).over(m - 1), (v.derivative() - Fv * h).over(m - 1)
    Zl, Yl = [x.low(m) for x in Z], [x.low(m) for x in Y]
    a = (Zl[0] * rS + Zl[1] * rv).times(m - 1).integral().over(m)
    b = (Zl[2] * rS + Zl[3] * rv).times(m - 1).integral().over(m)
    return (S - (Yl[0] * a + Yl[1] * b).times(m), v - (Yl[2] * a + Yl[3] * b).times(m), Q)


def _fundamental(sc, S, v, Q, U, Y, Z, h, ph, ps, m):
    """Y <- Y - Y ∫ Z (Y' - H J Y) and Z <- Z + Z (I - Y Z) from order m to 2m at the
    corrected (S, v), with Q refined there (the corrections are O(τ^m): half-length
    products again, except J Y and Y Z themselves)."""
    Q, *J = gen.arrest_newton_jacobian(sc, S, v, U, Q, ph, ps)
    J = [x * h for x in J]
    E = [Y[0].derivative() - (J[0] * Y[0] + J[1] * Y[2]),
         Y[1].derivative() - (J[0] * Y[1] + J[1] * Y[3]),
         Y[2].derivative() - (J[2] * Y[0] + J[3] * Y[2]),
         Y[3].derivative() - (J[2] * Y[1] + J[3] * Y[3])]
    E = [x.over(m - 1) for x in E]
    Zl, Yl = [x.low(m) for x in Z], [x.low(m) for x in Y]

    def integral(x):
        return x.times(m - 1).integral().over(m)

    W = [integral(Zl[0] * E[0] + Zl[1] * E[2]), integral(Zl[0] * E[1] + Zl[1] * E[3]),
         integral(Zl[2] * E[0] + Zl[3] * E[2]), integral(Zl[2] * E[1] + Zl[3] * E[3])]
    Y = [Y[0] - (Yl[0] * W[0] + Yl[1] * W[2]).times(m),
         Y[1] - (Yl[0] * W[1] + Yl[1] * W[3]).times(m),
         Y[2] - (Yl[2] * W[0] + Yl[3] * W[2]).times(m),
         Y[3] - (Yl[2] * W[1] + Yl[3] * W[3]).times(m)]
    P = [(1 - (Y[0] * Z[0] + Y[1] * Z[2])).over(m), (-(Y[0] * Z[1] + Y[1] * Z[3])).over(m),
         (-(Y[2] * Z[0] + Y[3] * Z[2])).over(m), (1 - (Y[2] * Z[1] + Y[3] * Z[3])).over(m)]
    Z = [Z[0] + (Zl[0] * P[0] + Zl[1] * P[2]).times(m),
         Z[1] + (Zl[0] * P[1] + Zl[1] * P[3]).times(m),
         Z[2] + (Zl[2] * P[0] + Zl[3] * P[2]).times(m),
         Z[3] + (Zl[2] * P[1] + Zl[3] * P[3]).times(m)]
    return Y, Z, Q


class NewtonExpansion:
    """``expand(y, order)`` for :func:`series.model.detrainment.taylor.integrate`: the series
    variable is
    scaled by an estimate H of the radius of convergence, tracked from step to step (the
    root test on the last coefficients of S* and w, grown by half for the next point),
    and ``step_limit`` = H keeps the step where the fixed-point coefficients are exact to
    2^-P (σ = h/H ≤ 1)."""

    def __init__(self, ctx, phi, psi, radius):
        self.ctx, self.phi, self.psi, self.H = ctx, phi, psi, ctx.mpf(radius)
        self.step_limit = None

    def __call__(self, y, order, H=None):
        H = self.H if H is None else self.ctx.mpf(H)
        coefficients = expand(self.ctx, y, order, self.phi, self.psi, H)
        self.step_limit = H
        self.H = 3 * radius_estimate(self.ctx, coefficients, (1, 2)) / 2
        return coefficients


def radius_estimate(ctx, coefficients, components):
    """min over ``components`` of (|a_0| / |a_K|)^{1/K} (the root test on the last term)."""
    out = ctx.inf
    for i in components:
        c = coefficients[i]
        K = len(c) - 1
        if c[K] != 0:
            out = min(out, (max(abs(c[0]), ctx.eps) / abs(c[K])) ** (ctx.mpf(1) / K))
    return out
