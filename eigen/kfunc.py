"""Evaluation of the entire root function and its derivative.

``E(λ) = λ F_{2/3}(-aλ) - (16/5) h^{5/2} F_{8/3}(-aλ)`` with ``a = 4h^{3/2}/9`` is the
branch-free form of the paper's K(λ) (3.25): ``λ^{1/6} K(λ) = c(h) λ E(λ)``, see
:mod:`symbolic.bypass`.  The expressions come from :mod:`symbolic.generated`.
"""

import functools
import threading
from dataclasses import dataclass, field

from slump.symbolic import generated as gen

from .accuracy import private_context


@dataclass
class KFunction:
    """E and dE/dλ for one thickness ``h`` in context ``ctx``, counting evaluations.

    ``ctx`` is a private ``mpmath.MPContext`` (``h`` one of its numbers) or
    :data:`eigen.float64.FLOAT64`; E is evaluated at the current precision of ``ctx``.
    ``evaluations`` counts calls of E (the machine-independent unit of cost used in
    the benchmarks); ``derivative_evaluations`` counts calls of dE/dλ.
    """

    h: object
    ctx: object
    evaluations: int = field(default=0)
    derivative_evaluations: int = field(default=0)

    def E(self, lam):
        """E(λ) at the current precision of ``ctx``."""
        self.evaluations += 1
        return gen.E(self.ctx, lam, self.h)

    def dE(self, lam):
        """dE/dλ at the current precision of ``ctx``."""
        self.derivative_evaluations += 1
        return gen.dE(self.ctx, lam, self.h)

    def both(self, lam):
        """(E, dE/dλ) at λ, their 0F1 values evaluated once (counted as one E and one
        dE/dλ): the evaluation of a Newton step."""
        self.evaluations += 1
        self.derivative_evaluations += 1
        return gen.E_and_dE(self.ctx, lam, self.h)

    def checked(self, lam):
        """(E, dE/dλ, scale) at λ, the 0F1 values they share evaluated once (counted as
        one E and one dE/dλ); scale, the size of E's two terms, is the yardstick of a
        relative residual."""
        self.evaluations += 1
        self.derivative_evaluations += 1
        inertia, slope, dE, _, _ = gen.E_terms(self.ctx, lam, self.h)
        return inertia - slope, dE, abs(inertia) + abs(slope)


def thickness(sf, dps, ctx):
    """h_e* (3.7) at ``dps`` digits, a number of the mpmath context ``ctx``, from the exact
    S_f* ``sf`` (an :class:`~slump.eigen.inputs.ExactReal`) read again at ``dps`` digits
    (:meth:`~slump.eigen.inputs.ExactReal.at`: with every digit given, so S_f* − 1, which
    h_e* ∝ (S_f* − 1)^{1/2} rests on, keeps ``dps`` digits however close S_f* is to 1)."""
    with ctx.workdps(dps):
        return +gen.he(ctx, ctx.convert(sf.at(dps)))


@functools.lru_cache(maxsize=4096)
def float_root_check(lam, h, dps):
    """:func:`symbolic.generated.E_terms` — E's two terms, dE/dλ, C_n, C'_n — at a root
    ``lam`` (a float64 one, or an mpf) for the exact thickness ``h`` (an mpf), in mpmath
    at ``dps`` digits (a private context of its own): the second-precision values that
    the checks of a root (:mod:`eigen.roots`) and of its coefficients
    (:mod:`eigen.projection`) share.  Cached, so the second check costs nothing."""
    ctx = _check_context(dps)
    return gen.E_terms(ctx, ctx.convert(lam), ctx.convert(h))


def _check_context(dps):
    """The private context of :func:`float_root_check` at ``dps`` digits, one per thread
    and precision, made once (a context costs about a millisecond): mpmath's functions
    raise and restore their context's precision inside, so no two threads share one."""
    contexts = _THREAD.__dict__.setdefault("contexts", {})
    if dps not in contexts:
        contexts[dps] = private_context(dps)
    return contexts[dps]


_THREAD = threading.local()
