"""python-flint's working precision is one process-wide setting: this module guards it.

Ball arithmetic (:mod:`slump.eigen.certify` and every other user of python-flint)
sets the precision only through :func:`workprec`, which holds :data:`FLINT_LOCK`
for the block, so threads computing with balls take turns instead of changing
each other's precision (worker processes each have their own).

The conversions between mpmath numbers and balls live here too.  They are exact
both ways: an mpf becomes an exact Arb midpoint (its sign, mantissa and exponent,
``x._mpf_``), a ball's midpoint becomes an exact mpf, and a ball's upper bound
becomes an mpf that is an upper bound (no rounding to any mpmath precision).
"""

import math
import threading
from contextlib import contextmanager
from fractions import Fraction

import flint
from flint import acb, arb
from mpmath.libmp import from_man_exp

#: held while flint's precision is set; re-entrant, so nested blocks are allowed.
FLINT_LOCK = threading.RLock()
#: bits per decimal digit.
BITS_PER_DIGIT = math.log2(10)


@contextmanager
def workprec(bits):
    """flint's working precision set to ``bits`` for the block, under :data:`FLINT_LOCK`."""
    with FLINT_LOCK, flint.ctx.workprec(bits):
        yield


@contextmanager
def series_workprec(bits, length):
    """flint's working precision ``bits`` and power-series length cap ``length`` (also
    process-global: every series operation truncates to it) for the block, under
    :data:`FLINT_LOCK`."""
    with FLINT_LOCK, flint.ctx.workprec(bits):
        cap = flint.ctx.cap
        flint.ctx.cap = length
        try:
            yield
        finally:
            flint.ctx.cap = cap


def bits(dps, extra=0):
    """Working bits for ``dps`` decimal digits plus ``extra`` digits of guard."""
    return int(math.ceil((dps + extra) * BITS_PER_DIGIT)) + 8


class ArbContext:
    """The names the generated functions use (``mpf``, ``sqrt``, ``hyp0f1``, ``pi``,
    ``gamma``) mapped onto Arb balls at the current flint precision, so a generated
    closed form evaluated on it returns an enclosure."""

    name = "arb"

    @staticmethod
    def mpf(x):
        return arb(x)

    @staticmethod
    def sqrt(x):
        return x.sqrt()

    @staticmethod
    def hyp0f1(b, z):
        return acb(z).hypgeom_0f1(b)

    @staticmethod
    def gamma(x):
        return arb(x).gamma()

    @property
    def pi(self):
        return arb.pi()


ARB = ArbContext()


def to_arb(x, rad=0):
    """The real ``x`` (an mpf of any context, an int or a Fraction) as an exact Arb
    midpoint, widened by the radius ``rad`` (same types) when it is nonzero."""
    if isinstance(x, Fraction):
        mid = arb(x.numerator) / x.denominator
    elif isinstance(x, (int, float)):
        mid = arb(x)
    else:
        sign, man, exp, _ = x._mpf_  # (``man_exp`` drops the sign)
        if not man and exp:
            raise ValueError(f"cannot make a ball of the non-finite number {x!r}")
        mid = arb(((-1) ** sign * int(man), int(exp)))
    return mid + arb(0, to_arb(abs(rad))) if rad else mid


def to_acb(z, rad=0):
    """The complex (or real) mpmath number ``z`` as an Arb box, half-width ``rad`` in
    both parts."""
    if hasattr(z, "_mpc_"):  # an mpc of any context (each context has its own class)
        re, im = (z.context.make_mpf(part) for part in z._mpc_)
    else:
        re, im = z, 0
    return acb(to_arb(re, rad), to_arb(im, rad))


def exact_ball(x):
    """The ball of an exact input (:class:`slump.eigen.inputs.ExactReal`): its
    numerator / denominator · 10^exponent, enclosed at the current precision plus the bits
    that x − 1 cancels, so that S_f* − 1 (on which h_e* (3.7) and everything after it
    depend) keeps the current precision: 1 + 1e-40 enclosed at 100 bits would leave
    S_f* − 1 none."""
    extra = math.ceil(x.cancelled_digits() * BITS_PER_DIGIT)
    with workprec(flint.ctx.prec + extra):
        value = arb(x.numerator) / x.denominator
        return value * arb(10) ** x.exponent if x.exponent else value


def _mpf(ctx, man, exp):
    return ctx.make_mpf(from_man_exp(int(man), int(exp)))


def mid_mpf(x, ctx):
    """The midpoint of the real ball ``x`` as an exact mpf of ``ctx``."""
    return _mpf(ctx, *x.mid().man_exp())


def mid_mpc(z, ctx):
    """The midpoint of the box ``z`` as an exact mpc of ``ctx``."""
    return ctx.make_mpc((mid_mpf(z.real, ctx)._mpf_, mid_mpf(z.imag, ctx)._mpf_))


def upper_mpf(x, ctx):
    """An exact mpf of ``ctx`` that is ≥ every |v| with v in the ball ``x`` (real)."""
    return _mpf(ctx, *x.abs_upper().man_exp())


def radius_mpf(z, ctx):
    """An exact mpf bound on the distance of any point of the real ball or complex box
    ``z`` from its midpoint (the sum of the two half-widths for a box)."""
    if isinstance(z, acb):
        return upper_mpf(z.real.rad() + z.imag.rad(), ctx)
    return upper_mpf(z.rad(), ctx)


def interval(lo, hi):
    """The smallest ball (at the current precision) containing the reals ``lo`` ≤ ``hi``
    (balls or numbers): midpoint (lo + hi)/2, radius covering both ends."""
    lo, hi = arb(lo), arb(hi)
    mid = ((lo + hi) / 2).mid()
    return arb(mid, max((hi - mid).abs_upper(), (mid - lo).abs_upper()))

