"""t_a*, S_a*: a validated Taylor integration of the arrest system, in ball arithmetic.

The detrainment stage (3.32), (3.36), (3.37) in the arrest variables of
:mod:`symbolic.detrainment` (s = ln(ū_d/ū), w = h^{3/2}/ū, ū = ū_d e^{-s}) is regular:

    t' = ū φ w / D,   S' = −8φ ū^{8/3} w^{5/3} / D,   w' = w (5ψ − S w (5 − 4φ)) / D,

D = S w (φ − 2) + 2ψ (the generated ``arrest_*`` right-hand sides).  With S < 0, w > 0 and
5/4 < φ < 2, D ≥ 2ψ > 0, so dū/dt = −D/(φw) < 0 and s is a valid time; arrest is s → ∞,
t_a* = t_d* + t(∞), S_a* = S(∞).  The integration runs in (t, S, P) with P = S w:

    P' = P S'/S + P (5ψ − P(5 − 4φ)) / D,   D = P(φ − 2) + 2ψ,   w = P/S,

where the fast variable P is driven by itself (w' depends strongly on S, P' does not),
so the enclosures below stay tight.  The state is extended by
the constants (φ, ψ, ū_d), so that their balls are carried along, and scaled by
k = |S_d*| (the system is homogeneous of degree one in (S, ū); w scales like 1/k).

*One step* s_k → s_k + Δ.  Y_k is a box holding y(s_k), ỹ_k its midpoint.

1. *Point solution.*  The series engine of the estimated arrest (:func:`_taylor`,
   Newton's iteration on power series in balls, :mod:`series.model.detrainment.arb_newton`) from
   ỹ_k: an exact algebraic algorithm on balls, so its balls c_0 … c_K hold the exact Taylor
   coefficients p of the solution through ỹ_k.  Its remainder on the disc |τ| ≤ ρ = Δ/q
   (a Taylor model): the defect d = ỹ_k + ∫_0^τ f(p) − p is O(τ^{K+1}); its terms K+1 …
   3K+2 are computed (power series in balls, :func:`_defect`) and the rest is bounded by
   the maximum principle on the disc of radius 3ρ/2, where small squares σ_j covering it
   give boxes p(σ_j) (inside the analytic domain: S ≠ 0, Re w > 0, Re D > 0) that bound
   |p − ỹ_k| and |f(p)| (:func:`_covering`); so |d(τ)| ≤ δ |τ/ρ|^{K+1} on the disc (the
   maximum principle again).  On the boxes p(σ_j) + D(0, 2δ) of the disc of radius ρ
   (convex, and in the domain) let A_ij bound |∂f_i/∂y_j|.  The Picard operator maps
   {p + E : |E_i(τ)| ≤ 2δ_i |τ/ρ|^{K+1}} into itself, and contracts there, when
   ρ/(K + 2) · (A·2δ)_i ≤ δ_i (the integral of a remainder of order K+1 gains ρ/(K+2)):
   its fixed point is the solution, so y(s_k + τ; ỹ_k) ∈ p(τ) ± 2δ q^{K+1} for
   0 ≤ τ ≤ Δ.
2. *Spread of the box.*  For a start y_0 ∈ Y_k, e = y(·; y_0) − y(·; ỹ_k) satisfies
   D⁺|e_i| ≤ M_ii |e_i| + Σ_{j≠i} M_ij |e_j| with M_ii ≥ ∂f_i/∂y_i and M_ij ≥ |∂f_i/∂y_j|
   over a real tube T holding both trajectories (the constants φ, ψ, ū_d are columns with
   rate 0), so |e(Δ)| ≤ e^{MΔ} |e(0)| (M is a Metzler matrix: the comparison theorem of
   Müller and Kamke; rigorous matrix exponential of Arb).  T is p([0, Δ]) ± the remainder
   ± a margin m, valid once e^{M⁺Δ} rad(Y_k) ≤ m (M⁺: the diagonal clipped at 0, a bound
   for every τ ≤ Δ).  The contraction of P enters through M_PP < 0, so the input radii
   do not grow with it (a Taylor polynomial evaluated on the box would grow them like
   e^{|M_PP|Δ}).

The weight |τ/ρ|^{K+1} is what lets the steps be long: a Picard inclusion on constant
boxes needs ρ·|Df| < 1 (steps of about 0.08 here, 1000 of them at 60 digits), this one
ρ·|Df| < (K + 2)/2, so the steps follow the radius of convergence.  ū = ū_d e^{-s} and
U = ū^{8/3} = U_d e^{-8s/3} enter as entire functions of the complex s (no branch of the
power).

*The tail s ≥ L*: the interval W holding w(L) and every fixed point
w* = 5ψ/(|S|(4φ − 5)) over the boxes is forward invariant (w' > 0 below w*, < 0 above);
S can only decrease, by at most ΔS = 3φ ū(L)^{8/3} w_hi^{5/3}/(2ψ); the solution exists
for all s ≥ L; t(∞) − t(L) ∈ ū(L)·[φw/D over the region] and
S(∞) − S(L) ∈ −3φ ū(L)^{8/3}·[w^{5/3}/D over the region].
"""

import math
from dataclasses import dataclass

import flint
from flint import acb, arb, arb_mat, arb_series
from slump.eigen.arb import ARB, interval, series_workprec, workprec
from slump.eigen.errors import CheckFailed
from slump.series.model.detrainment import arb_newton
from slump.symbolic import generated as gen

#: q = Δ / ρ: the step against the radius of the disc of the remainder bound.
Q = arb(1) / 4
#: largest Taylor order, per bit of the working precision: the order needed is about
#: log(δ/tol)/log(1/q) ≈ 0.5 per bit of the tolerance (an order one and a half times that
#: means the step is far too long).
MAX_ORDER_PER_BIT = 0.75
#: lowest Taylor order of a step.
MIN_ORDER = 8
#: orders added beyond the estimated need of a step's remainder.
EXTRA_ORDERS = 4
#: most steps (accepted or rejected) before the integration gives up.
MAX_STEPS = 3000
#: first step.
FIRST_STEP = arb(1) / 8
#: step after a rejected one, relative to it; it also becomes the ceiling of the steps.
SHRINK = arb(7) / 10
#: growth of the step after an accepted one, up to the ceiling.
GROW = arb(3) / 2
#: growth of the ceiling after an accepted step (the largest valid step grows with the
#: radius of convergence, by about a quarter a step).
CREEP = arb(5) / 4
#: bits beyond the working precision of the series: a fixed part, and log2(e) per unit
#: of L·ρ (L the stiffness bound of the last step), which Newton's correction
#: Y ∫ Z (…) loses to cancellation on a disc of radius ρ (series.model.detrainment.arb_newton).
GUARD_BITS = 32
#: a disc is covered by the squares of a GRID × GRID grid, and the polynomial and the
#: right-hand sides are bounded on each (one box for the whole disc overestimates w = P/S
#: and its powers so much that the steps stall near 0.015).
GRID = 6
#: the defect's terms K+1 … n−1, n = DEFECT_TERMS·(K+1), are computed; the rest are
#: bounded on the disc of radius FAR·ρ (and damped by FAR^-n on the disc of radius ρ).
#: Measured at S_f* = 3: (2, 2) takes 144 steps and 20 s at 100 digits, (3, 3/2) 109
#: and 12 s, (4, 5/4) 46 steps but 31 s (the longer defect series cost more).
DEFECT_TERMS = 3
FAR = arb(3) / 2
#: the tube's margin m about the midpoint's trajectory, relative to the state's scale
#: (any small number will do: it only has to hold the spread of the box).
MARGIN = arb(2) ** -40
#: inflation of the tail's interval W (relative to its radius).
_INFLATE = arb(1) / 2


class _Dual:
    """A ball or box (arb, acb) with its gradient (a tuple of the same): forward
    differentiation."""

    __slots__ = ("v", "d")

    def __init__(self, v, d):
        self.v, self.d = v, d

    @staticmethod
    def _lift(x, size):
        return x if isinstance(x, _Dual) else _Dual(x, (0 * x,) * size)

    def __add__(self, o):
        o = self._lift(o, len(self.d))
        return _Dual(self.v + o.v, tuple(a + b for a, b in zip(self.d, o.d)))

    __radd__ = __add__

    def __neg__(self):
        return _Dual(-self.v, tuple(-a for a in self.d))

    def __sub__(self, o):
        return self + (-self._lift(o, len(self.d)))

    def __rsub__(self, o):
        return self._lift(o, len(self.d)) - self

    def __mul__(self, o):
        o = self._lift(o, len(self.d))
        return _Dual(self.v * o.v, tuple(self.v * b + o.v * a for a, b in zip(self.d, o.d)))

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._lift(o, len(self.d))
        q = self.v / o.v
        return _Dual(q, tuple((a - q * b) / o.v for a, b in zip(self.d, o.d)))

    def __rtruediv__(self, o):
        return self._lift(o, len(self.d)) / self

    def __pow__(self, e):
        p = self.v ** e
        factor = e * p / self.v
        return _Dual(p, tuple(factor * a for a in self.d))


def _rhs(decay, y):
    """(t', S', P') at the state y = (t, S, P, φ, ψ, ū_d), ``decay`` = (e^{-s}, e^{-8s/3})
    (balls, boxes or dual numbers; module docstring)."""
    _, S, P, phi, psi, ubd = y
    D = P * (phi - 2) + 2 * psi
    w = P / S
    dS = -8 * phi * ubd ** (arb(8) / 3) * decay[1] * w ** (arb(5) / 3) / D
    return ubd * decay[0] * phi * w / D, dS, w * dS + P * (5 * psi - P * (5 - 4 * phi)) / D


def _taylor(y0, s0, order, scale):
    """Balls of the Taylor coefficients c_0 … c_order of the solutions with y(s0) in the
    box y0: the engine of the estimated arrest (:func:`series.model.detrainment.arb_newton.expand`,
    Newton's iteration on power series in balls, in σ = τ/scale) in (t, S, w = P/S,
    ū = ū_d e^{-s0}, U = ū^{8/3}), and P = S w by one product; the constants (φ, ψ, ū_d)
    have rate 0."""
    t0, S0, P0, phi, psi, ubd = y0
    ub0 = ubd * (-s0).exp()
    with series_workprec(flint.ctx.prec, order + 2):
        t, S, w, _, _ = arb_newton.expand([t0, S0, P0 / S0, ub0, ub0 ** (arb(8) / 3)],
                                          order, phi, psi, scale)
        P = (arb_series(S, prec=order + 1) * arb_series(w, prec=order + 1)).coeffs()
    P = P + [arb(0)] * (order + 1 - len(P))
    zeros = [arb(0)] * order
    return [t, S, P] + [[y0[i]] + zeros for i in range(3, 6)]


def _poly(coeffs, step):
    total = arb(0)
    for c in reversed(coeffs):
        total = total * step + c
    return total


def _widen(b, floor):
    """The ball b with its radius enlarged by _INFLATE of it plus ``floor``."""
    extra = _INFLATE * b.rad() + floor
    return interval(b.lower() - extra, b.upper() + extra)


def _hull(a, b):
    return interval(min(a.lower(), b.lower()), max(a.upper(), b.upper()))


def _analytic(B):
    """The right-hand sides are analytic on the complex box B (S, w = P/S, D away from
    their cuts and zeros) and the arrest conditions hold (S < 0, w > 0, 5/4 < φ < 2)."""
    _, S, P, phi, psi, _ = B
    w = P / S
    D = P * (phi - 2) + 2 * psi
    return bool(S.real < 0 and w.real > 0 and D.real > 0 and phi.real > arb(5) / 4
                and phi.real < 2 and psi.real > 0)


def _jacobian(decay, B, columns):
    """∂(t', S', P')/∂y_j for j in ``columns`` over the box B (real or complex), by dual
    numbers (rows t', S', P'; a column j not among them is not differentiated)."""
    kind = type(B[1])
    seeds = list(B)
    for j in columns:
        if j > 0:
            seeds[j] = _Dual(B[j], tuple(kind(1 if i == j else 0) for i in columns))
    rows = _rhs(decay, seeds)
    return [list(r.d) if isinstance(r, _Dual) else [0 * r] * len(columns) for r in rows]


def _disc(radius):
    return acb(arb(0, radius), arb(0, radius))


def _pieces(rho):
    """Complex boxes covering the disc |τ| ≤ ρ: the squares of a GRID × GRID grid on
    [−ρ, ρ]² that meet it."""
    side = 2 * rho / GRID
    out = []
    for i in range(GRID):
        for j in range(GRID):
            x, y = -rho + (i + arb(1) / 2) * side, -rho + (j + arb(1) / 2) * side
            near = (max(abs(x) - side / 2, arb(0)) ** 2 + max(abs(y) - side / 2, arb(0)) ** 2)
            if near < rho ** 2:
                out.append(acb(arb(x, side / 2), arb(y, side / 2)))
    return out


def _defect(c, y, s, order):
    """Coefficients K+1 … n−1 (n = DEFECT_TERMS·(K+1)) of the defect d = y + ∫_0^τ f(p) − p
    of the Taylor polynomials ``c`` (degree K = ``order``) through ``y`` at ``s``, by
    power-series arithmetic on balls (rows t, S, P)."""
    n = DEFECT_TERMS * (order + 1)
    with series_workprec(flint.ctx.prec, n + 1):
        S, P = (arb_series(x, prec=n) for x in c[1:3])
        decay = tuple((-r * s).exp() * arb_series([0, -r], prec=n).exp()
                      for r in (arb(1), arb(8) / 3))
        rates = _rhs(decay, [None, S, P] + list(y[3:]))
        out = []
        for f in rates:  # y and p have no terms beyond K
            d = f.integral().coeffs()
            out.append([d[k] if k < len(d) else arb(0) for k in range(order + 1, n)])
    return out


def _point(y, s, step, tol, order, stiffness):
    """(coefficients, remainders, the order the next step needs) of the solution through
    the point ``y`` over the step (module step 1), or (None, order needed) when the order
    is too low, or (None, order) when the step is too long."""
    rho = step / Q
    guard = GUARD_BITS + int(1.45 * stiffness * float(rho.mid())) + 1
    with workprec(flint.ctx.prec + guard):
        c = _taylor(y, arb(s), order, rho)
        d = _defect(c, y, arb(s), order)
    far = _covering(y, c, s, FAR * rho)
    near = _covering(y, c, s, rho)
    if far is None or near is None:
        return None, order
    # |d| on |τ| = ρ: its computed terms, and the rest by the maximum principle on FAR·ρ
    damping = (1 / FAR) ** (DEFECT_TERMS * (order + 1))
    defect = []
    for i in range(3):
        low = [sum((abs(a).upper() * r ** k for k, a in enumerate(d[i], order + 1)), arb(0))
               for r in (rho, FAR * rho)]
        crude = far.spread[i] + FAR * rho * far.rates[i] + low[1]
        defect.append(low[0] + damping * crude)
    A = [[arb(0)] * 2 for _ in range(3)]
    for box, decay in zip(near.boxes, near.decays):
        B = [b + _disc(2 * e) for b, e in zip(box, defect)] + box[3:]
        if not _analytic(B):
            return None, order
        for row, new in zip(A, _jacobian(decay, B, (1, 2))):
            row[:] = [max(a, abs(n).upper()) for a, n in zip(row, new)]
    gain = rho / (order + 2)
    if not all(gain * sum(a * 2 * defect[j + 1] for j, a in enumerate(row)) <= defect[i]
               for i, row in enumerate(A)):
        return None, order
    remainder = [2 * e * Q ** (order + 1) for e in defect]
    worst = max(remainder) / tol
    need = order + int(float((worst.log() / (1 / Q).log()).upper())) + EXTRA_ORDERS
    if worst > 1:
        return None, need
    return c, remainder, max(need, MIN_ORDER)


@dataclass(frozen=True)
class _Covering:
    """The boxes p(σ_j) over squares σ_j covering a disc, their (e^{-s}, e^{-8s/3}), and
    the bounds sup |p_i − y_i|, sup |f_i(p)| over the disc (i = t, S, P)."""

    boxes: list
    decays: list
    spread: list
    rates: list


def _covering(y, c, s, rho):
    """The :class:`_Covering` of the disc |τ| ≤ ρ, or None if a box leaves the analytic
    domain."""
    boxes, decays = [], []
    for tau in _pieces(rho):
        box = [_poly(x, tau) for x in c[:3]] + [acb(v) for v in y[3:]]
        if not _analytic(box):
            return None
        boxes.append(box)
        decays.append(((-(s + tau)).exp(), (-8 * (s + tau) / 3).exp()))
    spread = [max(abs(b[i] - y[i]).upper() for b in boxes) for i in range(3)]
    rates = [max(abs(f).upper() for f in fs)
             for fs in zip(*(_rhs(e, b) for e, b in zip(decays, boxes)))]
    return _Covering(boxes, decays, spread, rates)


def _spread(Y, y, c, remainder, s, step):
    """Bounds on |y(s + step; y_0) − y(s + step; ỹ)| over the starts y_0 ∈ Y (module
    step 2), as (bounds, the stiffness of S and P), or None."""
    span = interval(0, step)
    scale = max(abs(v).upper() for v in y[:3])
    margin = MARGIN * scale
    T = [_poly(x, span) + arb(0, r + margin) for x, r in zip(c[:3], remainder)] + list(Y[3:])
    decay = ((-interval(s, s + step)).exp(), (-8 * interval(s, s + step) / 3).exp())
    J = _jacobian(decay, T, range(6))
    M, clipped = [], []
    for i in range(6):
        row = [arb(0)] * 6 if i >= 3 else [
            J[i][j].upper() if i == j else abs(J[i][j]).upper() for j in range(6)]
        M.append(row)
        clipped.append([max(a, arb(0)) for a in row])
    start = arb_mat([[arb(v.rad())] for v in Y])
    largest = (arb_mat(clipped) * step).exp() * start
    if not all(largest[i, 0] <= margin for i in range(3)):
        return None
    bound = (arb_mat(M) * step).exp() * start
    stiffness = max(sum(abs(J[i][j]).upper() for j in (1, 2)) for i in (1, 2))
    return [bound[i, 0].upper() for i in range(3)], float(stiffness.mid())


def _step(Y, s, step, tol, order, stiffness):
    """(Y at s + step, the next step's order, stiffness) (module docstring); Y None when the
    step is too long, or when the order was too low (then the order returned is the one
    needed)."""
    y = [arb(v.mid()) for v in Y]
    point = _point(y, s, step, tol, order, stiffness)
    if point[0] is None:
        return None, point[1], stiffness
    c, remainder, following = point
    spread = _spread(Y, y, c, remainder, s, step)
    if spread is None:
        return None, order, stiffness
    bound, stiffness = spread
    out = [_poly(x, step) + arb(0, r + b) for x, r, b in zip(c[:3], remainder, bound)]
    return out + list(Y[3:]), following, stiffness


def _tail(Y, L):
    """Enclosures of t(∞) − t(L) and S(∞) − S(L) (module docstring)."""
    _, S, P, phi, psi, ubd = Y
    w = P / S
    ub = ubd * (-L).exp()
    W = _hull(w, 5 * psi / (abs(S) * (4 * phi - 5)))
    W = _widen(W, W.rad())
    if not W.lower() > 0:
        raise CheckFailed("w reaches 0 at the end of the integration")
    drop = 3 * phi * ub ** (arb(8) / 3) * W ** (arb(5) / 3) / (2 * psi)
    S_range = interval((S - drop).lower(), S.upper())
    fixed = 5 * psi / (abs(S_range) * (4 * phi - 5))
    if not (S_range < 0 and fixed.lower() > W.lower() and fixed.upper() < W.upper()):
        raise CheckFailed("no invariant interval of w found at the end of the integration")
    D = S_range * W * (phi - 2) + 2 * psi
    return ub * phi * W / D, -3 * phi * ub ** (arb(8) / 3) * W ** (arb(5) / 3) / D


@dataclass(frozen=True)
class ProvenArrest:
    """t_a*, S_a* balls, the end L of the integration in s and the steps taken."""

    ta: arb
    Sa: arb
    length: arb
    steps: int


def initial_state(Sd, he, qd, phi, psi):
    """(Y, k): the scaled state (t, S, P, φ, ψ, ū_d) at s = 0 (3.38) and the scale
    k = |S_d*|; CheckFailed unless S_d* < 0, q_d* > 0 and 5/4 < φ < 2 are proven."""
    ubd = qd / he
    if not (Sd < 0 and ubd > 0 and phi > arb(5) / 4 and phi < 2):
        raise CheckFailed("the arrest needs S_d* < 0, q_d* > 0 and 5/4 < φ < 2 (proven)")
    k = abs(arb(Sd.mid()))
    return [arb(0), Sd / k, Sd * he ** (arb(3) / 2) / ubd, phi, psi, ubd / k], k


def arrest(td, Sd, he, qd, phi, psi, digits):
    """Proven balls of t_a* and S_a*, the arrest of (3.32), (3.36), (3.37) from (3.38).

    Parameters
    ----------
    td, Sd, he, qd, phi, psi : arb
        t_d*, S_d*, h_e*, q_d* (ū_d* = q_d*/h_e*), φ, ψ (3.35), balls at the current flint
        precision.
    digits : int
        The local tolerance per step is 10^-(digits + 5); the end L of the integration
        makes the widths of the tails beyond it as small.

    Returns
    -------
    ProvenArrest

    Raises
    ------
    CheckFailed
        When S_d* < 0, q_d* > 0, 5/4 < φ < 2 are not proven, the state leaves the arrest
        variables' domain, or a step cannot be validated.
    """
    Y, k = initial_state(Sd, he, qd, phi, psi)
    ubd = qd / he
    tol = arb(10) ** -(digits + 5)
    # the tails' widths shrink like e^{-(1 + rate)L}; L an integer, so every s is exact
    rate = gen.arrest_rate(ARB, phi).lower()
    L = arb(int(float(((ubd / k * phi * (Y[2] / Y[1]) / psi / tol).log() / (1 + rate)).upper()))
            + 5)
    s, step, ceiling, steps = arb(0), FIRST_STEP, None, 0
    order = math.ceil((digits + 5) * math.log(10) / math.log(1 / float(Q.mid()))) + EXTRA_ORDERS
    stiffness = 3.0  # the first step's guess; then from each accepted step
    while not s == L:
        steps += 1
        if steps > MAX_STEPS:
            raise CheckFailed(f"the validated integration of the arrest system needs more than "
                              f"{MAX_STEPS} steps (reached s = {s.mid()})")
        step = arb(float(step.mid())) if L - s > step else L - s  # exact dyadic steps
        new, need, found = _step(Y, s, step, tol, order, stiffness)
        if new is None and order < need <= MAX_ORDER_PER_BIT * flint.ctx.prec:
            order = need  # the same step again, with the orders its remainder needs
            continue
        if new is not None:  # the orders come down slowly (a low order weakens the damping)
            order = max(need, order - EXTRA_ORDERS)
        if new is None:
            step = ceiling = step * SHRINK
            if not step > arb(10) ** -6:
                raise CheckFailed(f"the validated arrest integration stalls at s = {s.mid()}")
            continue
        Y, s, stiffness = new, s + step, found
        if s.rad() != 0:
            raise CheckFailed("the integration variable s lost its exactness")
        step = step * GROW if ceiling is None else min(step * GROW, ceiling)
        ceiling = None if ceiling is None else ceiling * CREEP
    dt, dS = _tail(Y, L)
    return ProvenArrest(ta=td + Y[0] + dt, Sa=(Y[1] + dS) * k, length=L, steps=steps)
