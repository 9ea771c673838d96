"""The two arithmetics of the spectral solver: IEEE doubles, and MPFR numbers (gmpy2) held in
NumPy object arrays.

The spectral solver evaluates its residuals in one of them (:class:`Doubles` or
:class:`Multi`) and solves every linear system in doubles (mixed-precision refinement, see
:mod:`series.direct.radau_step`).  Both offer the same few operations: numbers and arrays
from a sequence, ``exp``/``log``, conversion to and from float64 arrays, ``export`` of a
result (a float, or an exact mpf of a private mpmath context) and ``active()``, the block in
which the arithmetic computes; matrix products are NumPy's ``dot`` on either dtype (about
ten times faster on MPFR numbers than on mpmath's, which matters at ~10^5 products a run).
Adding a float64 value to an MPFR number is exact before the one rounding of the sum.
"""

import math
from contextlib import nullcontext

import gmpy2
import numpy as np
from mpmath.libmp import from_man_exp
from slump.eigen.accuracy import private_context


class Doubles:
    """IEEE double precision (the default of ``slump verify`` and ``slump reference``)."""

    name = "float64"
    eps = float(np.finfo(float).eps)
    digits = 16

    @staticmethod
    def array(values):
        return np.array([float(v) for v in values], dtype=float)

    @staticmethod
    def matrix(rows):
        return np.array([[float(v) for v in row] for row in rows], dtype=float)

    @staticmethod
    def number(x):
        return float(x)

    exp = staticmethod(math.exp)
    log = staticmethod(math.log)

    @staticmethod
    def to_float(a):
        return np.asarray(a, dtype=float)

    @staticmethod
    def from_float(a):
        return np.array(a, dtype=float)

    lift = from_float

    @staticmethod
    def export(x):
        return float(x)

    @staticmethod
    def active():
        return nullcontext()

    def __repr__(self):
        return "Doubles()"


class Multi:
    """MPFR numbers (gmpy2) of ``dps`` digits: the arithmetic of ``--dps`` runs.

    MPFR (Fousse et al. 2007, *ACM TOMS* 33:13) rounds every operation correctly at the
    precision of gmpy2's current context, which is per thread; :meth:`active` sets it for
    a block and restores it after, so nothing outside the block changes precision.  Every
    operation on these numbers must happen inside :meth:`active`.  Results leave the
    arithmetic through :meth:`export`, exactly, as mpf of a private mpmath context.
    """

    name = "mpfr"

    def __init__(self, dps):
        self.dps = dps
        self.bits = math.ceil(dps * math.log2(10)) + 8
        self.eps = 2.0 ** (1 - self.bits)
        self.digits = dps
        self.ctx = private_context(dps + 5)

    def active(self):
        """The block in which these numbers compute (gmpy2's context of this thread)."""
        return gmpy2.context(precision=self.bits)

    def number(self, x):
        """``x`` (an mpf of any context, int, float, str or mpfr) as an mpfr, exactly when
        it fits the precision."""
        raw = getattr(x, "_mpf_", None)
        if raw is None:
            return gmpy2.mpfr(x)
        sign, man, exp, _ = raw
        if not man and exp:
            raise ValueError(f"cannot convert the non-finite number {x!r}")
        value = gmpy2.mul_2exp(gmpy2.mpfr(int(man)), int(exp))
        return -value if sign else value

    def array(self, values):
        return np.array([self.number(v) for v in values], dtype=object)

    def matrix(self, rows):
        return np.array([[self.number(v) for v in row] for row in rows], dtype=object)

    exp = staticmethod(gmpy2.exp)
    log = staticmethod(gmpy2.log)

    @staticmethod
    def to_float(a):
        return np.array([float(v) for v in np.ravel(a)], dtype=float).reshape(np.shape(a))

    @staticmethod
    def from_float(a):
        """Float64 values as an array of MPFR numbers (exact)."""
        flat = [gmpy2.mpfr(float(v)) for v in np.ravel(a)]
        return np.array(flat, dtype=object).reshape(np.shape(a))

    @staticmethod
    def lift(a):
        """Float64 values as Python floats in an object array: an MPFR array adds them
        exactly (one rounding per element), with no conversion cost."""
        return np.asarray(a, dtype=float).astype(object)

    def export(self, x):
        """``x`` as an exact mpf of the private mpmath context :attr:`ctx`."""
        man, exp = gmpy2.mpfr(x).as_mantissa_exp()
        return self.ctx.make_mpf(from_man_exp(int(man), int(exp)))

    def __repr__(self):
        return f"Multi(dps={self.dps})"


def arithmetic(dps=None):
    """:class:`Doubles` for ``dps`` None, else :class:`Multi` at ``dps`` digits."""
    return Doubles() if dps is None else Multi(dps)
