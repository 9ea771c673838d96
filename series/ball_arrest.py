"""t_a*, S_a*: a validated Taylor integration of the arrest system, in ball arithmetic.

The detrainment stage (3.32), (3.36), (3.37) in the arrest variables of
:mod:`symbolic.detrainment` (s = ln(ū_d/ū), w = h^{3/2}/ū, ū = ū_d e^{-s}) is regular:

    t' = ū φ w / D,   S' = −8φ ū^{8/3} w^{5/3} / D,   w' = w (5ψ − S w (5 − 4φ)) / D,

D = S w (φ − 2) + 2ψ (the generated ``arrest_*`` right-hand sides).  With S < 0, w > 0 and
5/4 < φ < 2, D ≥ 2ψ > 0, so dū/dt = −D/(φw) < 0 and s is a valid time; arrest is s → ∞,
t_a* = t_d* + t(∞), S_a* = S(∞).  The integration runs in (t, S, P) with P = S w:

    P' = P S'/S + P (5ψ − P(5 − 4φ)) / D,   D = P(φ − 2) + 2ψ,   w = P/S,

where the fast variable P is driven by itself (w' depends strongly on S, P' does not),
so the enclosures below stay tight for steps of order one.  The state is extended by
the constants (φ, ψ, ū_d), so that their balls are carried along, and scaled by
k = |S_d*| (the system is homogeneous of degree one in (S, ū); w scales like 1/k).

*One step* s_k → s_k + Δ.  Y_k is a box holding y(s_k), ỹ_k its midpoint.

1. *Point solution.*  Taylor coefficients c_0 … c_p of the solution through ỹ_k
   (:func:`_taylor`: the series engine of the estimated arrest, Newton's iteration on
   power series in balls, :mod:`series.arb_newton`).  Its truncation error comes
   from a Cauchy estimate: a complex box B_c with ỹ_k + D(0, ρ)·f(s_k + D(0, ρ), B_c) ⊂ B_c
   (ρ = Δ/q; f over boxes in the mean value form) holds the solution, analytic on the
   disc |s − s_k| ≤ ρ (the Picard operator maps the analytic functions with values in
   B_c into themselves; Schauder and Montel give a fixed point); so |c_n| ≤ M/ρ^n with
   M = sup |B_c − ỹ_k|, and the terms beyond p add at most M q^{p+1}/(1 − q).
2. *Spread of the box.*  A real a priori box B ⊇ y([s_k, s_k + Δ]) for all starts in Y_k
   (the real Picard inclusion) and, on it, an enclosure J of the flow's Jacobian (the
   variational equation J' = Df(y)J, J(0) = I, by its own Picard inclusion).  Then
   y(s_k + Δ) ∈ T(ỹ_k) ± remainder + J (Y_k − ỹ_k) (mean value form; the contraction
   of P keeps |J_PP| ≤ 1, so the input radii grow at most linearly).

*The tail s ≥ L*: the interval W holding w(L) and every fixed point
w* = 5ψ/(|S|(4φ − 5)) over the boxes is forward invariant (w' > 0 below w*, < 0 above);
S can only decrease, by at most ΔS = 3φ ū(L)^{8/3} w_hi^{5/3}/(2ψ); the solution exists
for all s ≥ L; t(∞) − t(L) ∈ ū(L)·[φw/D over the region] and
S(∞) − S(L) ∈ −3φ ū(L)^{8/3}·[w^{5/3}/D over the region].
"""

from dataclasses import dataclass

import flint
from flint import acb, arb, arb_series
from slump.eigen.arb import ARB, interval, series_workprec
from slump.eigen.errors import CheckFailed
from slump.symbolic import generated as gen

from . import arb_newton

#: ρ = Δ / Q: the disc of the Cauchy estimate against the step.
Q = arb(1) / 4
#: largest Taylor order, per bit of the working precision: the order needed is about
#: log(M/tol)/log(1/Q) ≈ 0.5 per bit of the tolerance (an order one and a half times that
#: means the step is far too long).
MAX_ORDER_PER_BIT = 0.75
#: most steps (accepted or rejected) before the integration gives up.
MAX_STEPS = 3000
#: first step.
FIRST_STEP = arb(1) / 8
#: step after a rejected one, relative to it; it also becomes the ceiling of the steps.
SHRINK = arb(7) / 10
#: growth of the step after an accepted one, up to the ceiling.
GROW = arb(3) / 2
#: growth of the ceiling after an accepted step (the largest valid step drifts slowly).
CREEP = arb(21) / 20
#: inflation of the Picard boxes (relative to their radius; a larger box costs the order
#: only a logarithm of its size, a slow inflation costs Picard iterations).
_INFLATE = arb(1) / 2
#: Picard iterations tried per step size.
_PICARD = 8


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
    """(t', S', P') at the state y = (t, S, P, φ, ψ, ū_d), e^{-s} = ``decay`` (balls, boxes
    or dual numbers; module docstring)."""
    _, S, P, phi, psi, ubd = y
    ub = ubd * decay
    D = P * (phi - 2) + 2 * psi
    w = P / S
    dS = -8 * phi * ub ** (arb(8) / 3) * w ** (arb(5) / 3) / D
    return ub * phi * w / D, dS, w * dS + P * (5 * psi - P * (5 - 4 * phi)) / D


def _rates(decay, y):
    """f at y, the constants φ, ψ, ū_d with rate 0."""
    return list(_rhs(decay, y)) + [0 * y[3]] * (len(y) - 3)


def _centred(decay, box):
    """f over the box (and e^{-s} over the ball or box ``decay``) in the mean value form
    f(c) + Df(box)·(box − c), c the midpoints: the spread of each variable enters once,
    through its own partial derivative."""
    kind = type(box[1])
    centre = [kind(b.mid()) for b in box]
    size = len(box) + 1
    seeds = [_Dual(b, tuple(kind(1 if i == j else 0) for j in range(size)))
             for i, b in enumerate(list(box) + [kind(decay)])]
    slopes = _rhs(seeds[-1], seeds[:-1])
    values = _rhs(kind(decay.mid()), centre)
    offsets = [b - c for b, c in zip(box, centre)] + [kind(decay) - kind(decay.mid())]
    out = [v + sum((g * o for g, o in zip(slope.d, offsets)), 0 * v)
           for v, slope in zip(values, slopes)]
    return out + [0 * box[3]] * (len(box) - 3)


def _taylor(y0, s0, order, step):
    """Taylor coefficients c_0 … c_order of the solution with y(s0) = y0 (points): the
    engine of the estimated arrest (:func:`series.arb_newton.expand`, Newton's iteration
    on power series in balls, in σ = τ/step) in (t, S, w = P/S, ū = ū_d e^{-s0},
    U = ū^{8/3}), and P = S w by one product; the constants (φ, ψ, ū_d) have rate 0."""
    t0, S0, P0, phi, psi, ubd = y0
    ub0 = ubd * (-s0).exp()
    with series_workprec(flint.ctx.prec, order + 2):
        t, S, w, _, _ = arb_newton.expand([t0, S0, P0 / S0, ub0, ub0 ** (arb(8) / 3)],
                                          order, phi, psi, step)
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
    """The ball (or box, by parts) b with its radius enlarged by _INFLATE of it plus ``floor``."""
    if isinstance(b, acb):
        return acb(_widen(b.real, floor), _widen(b.imag, floor))
    extra = _INFLATE * b.rad() + floor
    return interval(b.lower() - extra, b.upper() + extra)


def _inside(inner, outer):
    if isinstance(inner, acb) or isinstance(outer, acb):
        inner, outer = acb(inner), acb(outer)
        return _inside(inner.real, outer.real) and _inside(inner.imag, outer.imag)
    return bool(inner.lower() >= outer.lower() and inner.upper() <= outer.upper())


def _hull(a, b):
    if isinstance(a, acb) or isinstance(b, acb):
        a, b = acb(a), acb(b)
        return acb(_hull(a.real, b.real), _hull(a.imag, b.imag))
    return interval(min(a.lower(), b.lower()), max(a.upper(), b.upper()))


def _picard(start, operator):
    """A box (list of balls) mapped into itself by the Picard ``operator``, the image
    returned; None if none is found from ``start``.  Only the entries whose image is not
    yet inside are widened, by _INFLATE of their radius plus a floor at the rounding
    level of the largest entry; exact entries (the constants, the zeros of the Jacobian)
    are left exact."""
    scale = max(abs(b).upper() for b in start) + 1
    floor = scale * arb(2) ** (16 - flint.ctx.prec)
    box = [b if _exact(b) else _widen(b, floor) for b in start]
    for _ in range(_PICARD):
        image = operator(box)
        inside = [_inside(n, b) for n, b in zip(image, box)]
        if all(inside):
            return image
        box = [b if ok else _widen(_hull(b, n), floor) for b, n, ok in zip(box, image, inside)]
    return None


def _exact(b):
    return b.real.rad() == 0 and b.imag.rad() == 0 if isinstance(b, acb) else b.rad() == 0


def _analytic(B):
    """The right-hand sides are analytic on the box B (S, w = P/S, D away from their cuts
    and zeros) and the arrest conditions hold (S < 0, w > 0, 5/4 < φ < 2)."""
    _, S, P, phi, psi, _ = (acb(b) for b in B)
    w = P / S
    D = P * (phi - 2) + 2 * psi
    return bool(S.real < 0 and w.real > 0 and D.real > 0 and phi.real > arb(5) / 4
                and phi.real < 2 and psi.real > 0)


def _jacobian(decay, B):
    """∂f/∂y over the real box B (rows t', S', w', then zero rows), by dual numbers."""
    size = len(B)
    seeds = [_Dual(b, tuple(arb(1 if i == j else 0) for j in range(size)))
             for i, b in enumerate(B)]
    rows = [list(r.d) for r in _rhs(decay, seeds)]
    return rows + [[arb(0)] * size for _ in range(size - 3)]


def _spread(Y, s, step):
    """The enclosure J of the flow's Jacobian over the step for every start in Y
    (module step 2), as a flat row-major list, or None."""
    span, decay, size = interval(0, step), (-interval(s, s + step)).exp(), len(Y)
    B = _picard([y + span * r for y, r in zip(Y, _rates(decay, Y))],
                lambda box: [y + span * r for y, r in zip(Y, _centred(decay, box))])
    if B is None or not _analytic(B):
        return None
    A = _jacobian(decay, B)
    identity = [arb(1 if i == j else 0) for i in range(size) for j in range(size)]

    def variational(M):
        return [identity[i * size + j] + span * sum(
            (A[i][m] * M[m * size + j] for m in range(size)), arb(0))
            for i in range(size) for j in range(size)]

    return _picard(variational(identity), variational)


def _point_bound(point, s, step):
    """M_i = sup |y_i − ỹ_i| on the complex disc of radius ρ = step/Q (module step 1),
    or None if no Picard box is found or it leaves the analytic domain."""
    rho = step / Q
    disc = acb(arb(0, rho), arb(0, rho))
    decay = (-arb(s)).exp() * (-disc).exp()
    start = [acb(p) for p in point]
    B = _picard([p + disc * r for p, r in zip(start, _rates(decay, start))],
                lambda box: [p + disc * r for p, r in zip(start, _centred(decay, box))])
    if B is None or not _analytic(B):
        return None
    return [abs(b - p).upper() for b, p in zip(B, start)]


def _step(Y, s, step, tol):
    """Y at s + step (module docstring), or None when the step is too long."""
    size = len(Y)
    bound = _point_bound([arb(y.mid()) for y in Y], s, step)
    J = _spread(Y, s, step) if bound is not None else None
    if J is None:
        return None
    # order: M q^{p+1}/(1 − q) below tol relative to the state
    scale = max(bound) / tol
    order = 1
    while Q ** (order + 1) / (1 - Q) * scale > 1:
        order += 1
        if order > MAX_ORDER_PER_BIT * flint.ctx.prec:
            return None
    mid = [arb(y.mid()) for y in Y]
    point = _taylor(mid, arb(s), order, step)
    out = []
    for i in range(size):
        remainder = bound[i] * Q ** (order + 1) / (1 - Q)
        value = _poly(point[i], step) + arb(0, remainder)
        value += sum((J[i * size + j] * (Y[j] - mid[j]) for j in range(size)), arb(0))
        out.append(value)
    return out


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
    while not s == L:
        steps += 1
        if steps > MAX_STEPS:
            raise CheckFailed(f"the validated integration of the arrest system needs more than "
                              f"{MAX_STEPS} steps (reached s = {s.mid()})")
        step = arb(float(step.mid())) if L - s > step else L - s  # exact dyadic steps
        new = _step(Y, s, step, tol)
        if new is None:
            step = ceiling = step * SHRINK
            if not step > arb(10) ** -6:
                raise CheckFailed(f"the validated arrest integration stalls at s = {s.mid()}")
            continue
        Y, s = new, s + step
        if s.rad() != 0:
            raise CheckFailed("the integration variable s lost its exactness")
        step = step * GROW if ceiling is None else min(step * GROW, ceiling)
        ceiling = None if ceiling is None else ceiling * CREEP
    dt, dS = _tail(Y, L)
    return ProvenArrest(ta=td + Y[0] + dt, Sa=(Y[1] + dS) * k, length=L, steps=steps)
