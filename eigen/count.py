"""A proven count of the roots of the bypass root condition inside a circle.

E(λ) = λF_{2/3}(-aλ) - (16/5)h^{5/2}F_{8/3}(-aλ), a = 4h^{3/2}/9 (the entire form of
K (3.25), :mod:`symbolic.bypass`) has as many zeros in |λ| < R as the winding number
of E along |λ| = R.  The winding number is computed in Arb ball arithmetic so that
the integer is a proof:

* *Discs.*  The upper half of the circle is cut into arcs.  Each arc lies in the disc
  D(m, r) about its midpoint m with r = R·(arc angle)/2.  On D(m, r)

      E(m + x) = Σ_{k ≤ K} e_k x^k + remainder,

  with the Taylor coefficients of y_b(λ) = F_b(-aλ) from its differential equation
  λy'' + by' + ay = 0 (two 0F1 values per b start the recurrence
  t_{k+2} = -[(k+1)(k+b) t_{k+1} + a t_k] / (m (k+1)(k+2))), and the remainder bounded
  from |t_k| ≤ a^k e^{a|m|/(b+k)} / ((b)_k k!) (because |0F1(;β;w)| ≤ e^{|w|/β} for
  β > 0).  If Σ_{k ≥ 1}|e_k| r^k + remainder < |e_0|/2, the image of the arc lies in a
  disc about e_0 that keeps a distance |e_0|/2 from 0: E does not vanish on the arc and
  its argument changes along it by less than π/3, i.e. by exactly Arg(E(end)/E(start)).
  Arcs that fail are halved.
* *Symmetry.*  E has real Taylor coefficients (E(λ̄) = conj E(λ)), so the lower half of
  the circle adds the same change of argument as the upper one: the number of zeros
  is (change along the upper half)/π, an integer.
* *Proof.*  The sum of the arguments is a ball; the count is proven when that ball
  divided by π contains exactly one integer (its radius is below 1/2).

No zero of E lies on the circle (every arc was shown zero-free), so the count is the
number of zeros in the open disc, with multiplicity.
"""

import math
from dataclasses import dataclass
from fractions import Fraction

from flint import acb, arb
from slump.symbolic import generated as gen

from .arb import ARB, to_arb, workprec
from .errors import CheckFailed

#: arcs of the upper half circle to start with.
START_ARCS = 32
#: smallest arc (as a fraction of π) before the count gives up: E has a zero (almost) on
#: the circle.
SMALLEST_ARC = Fraction(1, 2**40)
#: Taylor order on each disc at least this (more for large |aλ|).
MIN_ORDER = 24
#: bits of working precision at least this for the count (more for large |aλ|, where
#: the 0F1 values grow like e^{2(a|λ|)^{1/2}} on the negative axis).
MIN_BITS = 128
#: most bits a count may use (a larger circle at a brittle slope is refused).
MAX_BITS = 1500


@dataclass(frozen=True)
class Count:
    """``count`` zeros of E (roots of (3.25)) lie in |λ - centre| < radius, and none
    on the circle; ``proven`` says the count is a proof (ball arithmetic), with
    ``arcs`` Taylor discs evaluated at ``bits`` bits to prove it."""

    count: int
    centre: object
    radius: object
    proven: bool
    arcs: int = 0
    bits: int = 0


def _taylor(b, a, m, order):
    """Taylor coefficients t_0 .. t_order of F_b(-a(m + x)) about x = 0."""
    z = -a * m
    t = [acb(z).hypgeom_0f1(b), -(a / b) * acb(z).hypgeom_0f1(b + 1)]
    for k in range(order - 1):
        t.append(-((k + 1) * (k + b) * t[k + 1] + a * t[k]) / (m * ((k + 1) * (k + 2))))
    return t


def _remainder(b, a, size, r, order):
    """Bound on Σ_{k > order} |t_k| r^k for F_b(-a(m + x)), |m| ≤ size (module docstring)."""
    k = order + 1
    ratio = a * r / ((b + k) * (k + 1))
    if not ratio < 1:
        return arb("inf")
    pochhammer = arb(b).rising(k)
    first = (a * r) ** k * (a * size / (b + k)).exp() / (pochhammer * arb.fac_ui(k))
    return first / (1 - ratio)


def _order(a, size):
    return max(MIN_ORDER, math.ceil(2 * math.sqrt(float((a * size).upper())) + 1))


def _disc_is_safe(h, m, r):
    """Whether |E(λ) - E(m)| < |E(m)|/2 for all |λ - m| ≤ r (module docstring)."""
    a = gen.bypass_a(ARB, h)
    c = gen.E_slope(ARB, acb(0), h).real  # (16/5) h^{5/2}, as F_{8/3}(0) = 1
    b23, b83 = arb(2) / 3, arb(8) / 3
    size = abs(m)
    order = _order(a, size + r)
    t, s = _taylor(b23, a, m, order), _taylor(b83, a, m, order)
    e = [m * t[0] - c * s[0]] + [m * t[k] + t[k - 1] - c * s[k] for k in range(1, order + 1)]
    spread = sum((abs(e[k]) * r**k for k in range(1, order + 1)), arb(0))
    spread += (size * _remainder(b23, a, size, r, order) + c * _remainder(b83, a, size, r, order)
               + r * (abs(t[order]) * r**order + _remainder(b23, a, size, r, order)))
    return bool(2 * spread < abs(e[0]))


def _point(R, frac):
    """R·e^{iπ·frac} as a ball (frac a Fraction)."""
    angle = arb.pi() * arb(frac.numerator) / frac.denominator
    return acb(R * angle.cos(), R * angle.sin())


def growth_bits(h, size):
    """Bits that Arb's 0F1 loses at |aλ| = a·size (its series terms grow like
    e^{2(a|λ|)^{1/2}} on the negative axis): added to the working precision wherever E or
    its relatives are evaluated at |λ| ≤ size."""
    growth = math.sqrt(float((gen.bypass_a(ARB, h) * to_arb(size)).upper()))
    return math.ceil(2 * growth * math.log2(math.e)) + 16


def count_bits(h, radius):
    """Working bits of the count on |λ| = radius (module docstring)."""
    return MIN_BITS + growth_bits(h, radius)


def count_zeros(h, radius, ctx):
    """The proven number of roots of (3.25) (zeros of its entire form E) in |λ| < radius.

    Parameters
    ----------
    h : callable
        No arguments; returns the ball of h_e* (3.7) at the current flint precision (so
        that the count can make it again at its own precision).
    radius : mpf
        The circle's radius (exact).
    ctx : mpmath context
        For the messages and the returned centre.

    Returns
    -------
    Count
        ``count`` with ``proven=True``, the circle, the arcs evaluated and the bits used.

    Raises
    ------
    CheckFailed
        When a zero of E lies on (or very near) the circle, or the winding number is
        not resolved to one integer.
    """
    with workprec(MIN_BITS):
        prec = count_bits(h(), radius)
    if prec > MAX_BITS:
        raise CheckFailed(f"the count on |λ| = {ctx.nstr(radius, 8)} would need {prec} bits "
                          f"(more than {MAX_BITS}): the circle is too large at this slope")
    with workprec(prec):
        hb, R = h(), to_arb(radius)
        arcs = [(Fraction(i, START_ARCS), Fraction(i + 1, START_ARCS)) for i in range(START_ARCS)]
        accepted, tried = [], 0
        while arcs:
            lo, hi = arcs.pop()
            tried += 1
            middle = (lo + hi) / 2
            r = R * arb.pi() * arb((hi - lo).numerator) / (2 * (hi - lo).denominator)
            if _disc_is_safe(hb, _point(R, middle), r):
                accepted.append((lo, hi))
                continue
            if hi - lo <= SMALLEST_ARC:
                raise CheckFailed(f"E(λ) has a zero on or very near the circle |λ| = "
                                  f"{ctx.nstr(radius, 8)}: choose another circle")
            arcs += [(middle, hi), (lo, middle)]
        values = {}
        for frac in {f for arc in accepted for f in arc}:
            values[frac] = gen.E(ARB, _point(R, frac), hb)
        turns = sum(((values[hi] / values[lo]).arg() for lo, hi in accepted), arb(0)) / arb.pi()
        count = round(float(turns.mid()))
        if not (turns.contains(count) and turns.rad() < arb(1) / 2):
            raise CheckFailed(f"the winding number of E on |λ| = {ctx.nstr(radius, 8)}"
                              f" is not resolved ({turns}); raise the precision")
    return Count(count=count, centre=ctx.mpf(0), radius=radius, proven=True, arcs=tried,
                 bits=prec)
