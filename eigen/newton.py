"""One Newton driver for every root polish of the eigen layer, with pluggable steps.

A *step* is a function ``step(z, digits) -> (new_z, size)`` (or ``(new_z, size,
error)``), called with the context already at ``digits`` digits; ``size`` is the length
of the step and ``error`` the step's own estimate of the error of ``new_z`` (default
``size**order / scale**(order - 1)``, scale = max(1, |z|): the next error of a method
of order ``order`` when the step is the current error).  ``None`` means the step is
undefined (a zero derivative).  The steps are

* :func:`plain` — Newton on one function, ``z - f/f'`` (f and f' from one evaluation, or two);
* :func:`deflated` — Newton on ``f(z)/(z - r)`` for a root next to a known one ``r``;
* :func:`system` — Newton on a 2×2 (or n×n) system, ``z - J⁻¹F`` (``z`` a tuple);
* the Taylor corrector of :mod:`eigen.continuation` (order K + 1, its own error bound).

:func:`solve` drives them with one precision schedule (the generalised doubling of
``mpmath.findroot``'s ``"newton"`` with a growing precision): each iteration runs at
``min(target, order·good + MARGIN)`` digits, ``good`` the digits already correct
(estimated from the last step's error), so only the last one or two iterations cost
the full precision; only an iteration at ``target`` digits whose error estimate is at
most ``tol·scale`` ends it.  Without ``target`` every step runs at the context's current
precision (a close pair, where a low-precision step is swamped by rounding; float64).
Non-convergence raises :class:`NotConverged` (a :class:`~eigen.errors.CheckFailed`)
saying what did not converge from where.
"""

import math
from dataclasses import dataclass

from .errors import CheckFailed

#: digits added to order·(correct digits) for the next iteration's precision.
MARGIN = 4


class NotConverged(CheckFailed):
    """A Newton iteration did not converge within its steps (``steps`` taken)."""

    def __init__(self, message, steps):
        super().__init__(message)
        self.steps = steps

    def __reduce__(self):  # picklable, so that it reaches the parent from a worker process
        return type(self), (self.args[0], self.steps)


@dataclass(frozen=True)
class Solution:
    """The converged iterate ``z``, the error estimate of it and the steps taken."""

    z: object
    error: object
    steps: int


def _scale(z, relative=False):
    if isinstance(z, tuple):
        return max(1, *(abs(c) for c in z))
    return abs(z) if relative and z != 0 else max(1, abs(z))


def solve(step, z, ctx, tol, *, order=2, target=None, good=10, max_steps=60,
          stall=False, relative=False, what="Newton's method"):
    """Iterate ``step`` from ``z`` in context ``ctx`` until converged (module docstring).

    ``target``: digits of the last iterations (``None``: the current precision of
    ``ctx`` throughout); ``good``: correct digits of the start.  ``stall=True`` (for
    float64, where no precision can be added) ends the iteration at the best iterate as
    soon as a step stops shrinking or is not finite, and at ``max_steps`` instead of
    raising.  ``relative=True`` (for a root that is never 0, such as those of E, however
    small: λ_1 ∝ (S_f* − 1)^{5/4} as S_f* → 1) measures errors and correct digits relative
    to |z| instead of max(1, |z|).  Returns a :class:`Solution`; raises
    :class:`NotConverged` otherwise.
    """
    best, last = Solution(z, math.inf, 0), math.inf
    for steps in range(1, max_steps + 1):
        digits = ctx.dps if target is None else min(target, order * good + MARGIN)
        with ctx.workdps(digits):
            out = step(z, digits)
        if out is None:
            if stall:
                return best
            raise NotConverged(f"{what}: the step is undefined at {_show(ctx, z)}", steps)
        new, size, *own = out
        if stall and (not _finite(size) or size >= last):
            return best
        z, last = new, size
        scale = _scale(z, relative)
        error = own[0] if own else size**order / scale ** (order - 1)
        best = Solution(z, error, steps)
        if (target is None or digits == target) and error <= tol * scale:
            return best
        if target is not None:
            floor = max(error, ctx.mpf(10) ** (-digits) * scale)
            good = max(1, min(int(-ctx.log10(floor / scale)) - 1, digits - 2))
    if stall:
        return best
    raise NotConverged(f"{what} did not converge in {max_steps} steps from {_show(ctx, z)}",
                       max_steps)


def _finite(x):
    return math.isfinite(abs(complex(x)))


def _show(ctx, z):
    if isinstance(z, tuple):
        return "(" + ", ".join(ctx.nstr(c, 8) for c in z) + ")"
    return ctx.nstr(z, 8)


def plain(f, df=None):
    """The Newton step z - f(z)/f'(z); without ``df``, ``f(z)`` returns (f(z), f'(z))
    (one evaluation sharing what the two have in common)."""
    def step(z, digits):
        value, slope = (f(z), df(z)) if df is not None else f(z)
        correction = value / slope
        return z - correction, abs(correction)
    return step


def deflated(f, df, known):
    """Newton on f(z)/(z - known): a second root next to the known root ``known``."""
    def step(z, digits):
        value = f(z)
        if value == 0:
            return z, 0 * abs(z)
        correction = 1 / (df(z) / value - 1 / (z - known))
        return z - correction, abs(correction)
    return step


def system(ctx, residual, jacobian):
    """The Newton step z - J(z)⁻¹F(z) for a system: ``z`` a tuple, ``residual(z)`` the
    list F, ``jacobian(z)`` the rows of J; the numbers are rounded to the step's
    precision first.  Its size is the largest component of the correction."""
    def step(z, digits):
        z = tuple(ctx.mpf(c) for c in z)
        correction = ctx.lu_solve(ctx.matrix(jacobian(z)), ctx.matrix(residual(z)))
        new = tuple(c - correction[i] for i, c in enumerate(z))
        return new, max(abs(correction[i]) for i in range(len(z)))
    return step
