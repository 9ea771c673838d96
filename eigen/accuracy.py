"""One accuracy object: what precision a computation runs at, decided once.

Every entry point (the facade :mod:`slump`, the ``slump`` commands, the stage
objects) builds one :class:`Accuracy` from ``dps`` or ``rtol`` and passes it down;
below it nothing chooses digits of its own.  It decides

* the **backend**: ``"float64"`` (NumPy/SciPy on the generated closed forms) for
  ``rtol ≥ 1e-12`` where the inputs allow it, ``"mpmath"`` otherwise;
* the **digits**: ``dps`` significant digits are asked for; the work runs at
  ``working_dps = dps + guard`` and every check at ``check_dps = dps + 2·guard``
  (a second precision); an ``rtol`` asks for ``ceil(-log10 rtol) + RTOL_DIGITS`` digits;
* the **check threshold**: a value whose estimated relative error exceeds
  :attr:`Accuracy.target` has failed;
* the **context**: :meth:`Accuracy.context` makes a private ``mpmath.MPContext`` at
  the working precision.  Library code raises precision on that context
  (``ctx.workdps``) and never reads or changes the global ``mpmath.mp``, so threads
  and dask workers each compute with their own precision.

Inputs are read by :class:`~slump.eigen.inputs.ExactReal`, which keeps all the
digits the user gave, however many more than ``dps`` they are.
"""

import dataclasses
import math
from dataclasses import dataclass, replace

import mpmath

from .errors import InputError
from .inputs import read_count

#: guard digits: the work runs at dps + GUARD, the checks at dps + 2·GUARD.
GUARD = 10
#: the one default precision of the library and of every command.
DEFAULT_DPS = 20
#: accepted range of decimal digits.
DPS_MIN, DPS_MAX = 5, 5000
#: an rtol asks for ceil(-log10 rtol) + RTOL_DIGITS digits on the mpmath backend.
RTOL_DIGITS = 3
#: digits printed beyond those an rtol asks for (so the rounding stays below rtol/10).
RTOL_EXTRA_DIGITS = 2
#: largest accepted rtol, and the smallest rtol the float64 backend is trusted with.
RTOL_MAX = 1e-2
FLOAT64_RTOL = 1e-12
BACKENDS = ("float64", "mpmath")
#: a private 53-bit context for the targets (10^-dps to 15 digits, at any exponent).
_EXACT = mpmath.MPContext()


@dataclass(frozen=True)
class Accuracy:
    """Digits asked for, the relative tolerance they came from, and the backend.

    Build it with :meth:`Accuracy.of`; it is immutable and cheap to pass around.
    """

    dps: int
    rtol: float | None = None
    backend: str = "mpmath"
    guard: int = GUARD

    @classmethod
    def of(cls, dps=None, rtol=None, *, backend=None):
        """The accuracy for ``dps`` digits or relative tolerance ``rtol`` (not both;
        neither means :data:`DEFAULT_DPS` digits).  ``backend=None`` picks float64 for
        ``rtol ≥ 1e-12`` and mpmath otherwise.  Raises InputError on bad values."""
        if dps is not None and rtol is not None:
            raise InputError("give either dps or rtol, not both")
        if rtol is not None:
            rtol = check_rtol(rtol)
            dps = max(DPS_MIN, math.ceil(-math.log10(rtol)) + RTOL_DIGITS)
            chosen = "float64" if rtol >= FLOAT64_RTOL else "mpmath"
        else:
            dps = DEFAULT_DPS if dps is None else dps
            chosen = "mpmath"
        if backend is not None and backend not in BACKENDS:
            raise InputError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
        return cls(dps=check_dps(dps), rtol=rtol, backend=backend or chosen)

    def __repr__(self):
        asked = f"rtol={self.rtol:g}" if self.rtol is not None else f"dps={self.dps}"
        return f"Accuracy({asked}, backend={self.backend!r})"

    @property
    def digits(self):
        """Significant digits printed: ``dps``, or for an rtol two digits past it (at most
        ``dps``).  Every result prints its numbers to these digits, never more than one
        past the first uncertain digit."""
        if self.rtol is None:
            return self.dps
        return min(self.dps, math.ceil(-math.log10(self.rtol)) + RTOL_EXTRA_DIGITS)

    @property
    def working_dps(self):
        """Digits of the working precision."""
        return self.dps + self.guard

    @property
    def check_dps(self):
        """Digits of the second precision every check runs at."""
        return self.dps + 2 * self.guard

    @property
    def target(self):
        """The relative accuracy promised: rtol, or 10^-dps (an mpf, so that it stays
        nonzero beyond the float range, dps > 307)."""
        if self.rtol is not None:
            return _EXACT.mpf(self.rtol)
        return _EXACT.mpf(10) ** -self.dps

    def context(self, dps=None):
        """A new private context at ``dps`` (default :attr:`working_dps`) digits; the
        float64 context on the float64 backend."""
        if self.backend == "float64":
            from .float64 import FLOAT64

            return FLOAT64
        return private_context(self.working_dps if dps is None else dps)

    def on_mpmath(self, extra=0):
        """The same request on the mpmath backend with ``extra`` more digits (the next
        attempt when the float64 backend cannot meet it)."""
        return replace(self, backend="mpmath", dps=check_dps(self.dps + extra))


#: compiled hypergeometric-series summators, shared by the private contexts: mpmath
#: compiles one per (p, q, parameter types) and context, which a new context per
#: computation would otherwise pay again each time (the code depends on the key only).
_HYP_SUMMATORS = {}


def private_context(dps):
    """A new private ``mpmath.MPContext`` at ``dps`` digits (never the global ``mpmath.mp``)."""
    ctx = mpmath.MPContext()
    ctx.dps = dps
    ctx.hyp_summators = _HYP_SUMMATORS
    return ctx


#: the global context.  Library code never computes in it, nor reads or changes its
#: precision; a public function called without a context of the caller's hands its
#: results over in it (an exact conversion, :func:`hand_over`), because such callers
#: go on computing with them at the global precision.
GLOBAL = mpmath.mp


def in_context(compute, ctx, dps):
    """``compute(ctx)`` in the caller's context ``ctx``; for ``ctx`` None (or the global
    context) in a new private context at ``dps`` digits, its results handed over in the
    global one.  The pattern of every public eigen function that takes ``ctx=``."""
    if ctx is None or ctx is GLOBAL:
        return hand_over(compute(private_context(dps)), GLOBAL)
    return compute(ctx)


def hand_over(result, ctx):
    """``result`` with every mpmath number in it taken exactly (no rounding) into context
    ``ctx``: numbers, tuples and lists of them, and (frozen) dataclasses, whose ``ctx``
    field, if an mpmath context, becomes ``ctx``."""
    if hasattr(result, "_mpf_") or hasattr(result, "_mpc_"):
        return ctx.convert(result)
    if isinstance(result, (tuple, list)):
        return type(result)(hand_over(x, ctx) for x in result)
    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        changes = {}
        for f in dataclasses.fields(result):
            value = getattr(result, f.name)
            if f.name == "ctx":
                changes[f.name] = ctx if isinstance(value, mpmath.MPContext) else value
            else:
                changes[f.name] = hand_over(value, ctx)
        return replace(result, **changes)
    return result


def check_dps(dps):
    """``dps`` as an int in [DPS_MIN, DPS_MAX] (an int or a NumPy integer), or InputError."""
    return read_count(dps, "dps", DPS_MIN, DPS_MAX)


def check_rtol(rtol):
    """``rtol`` as a float in (0, 1e-2], or InputError."""
    if isinstance(rtol, bool) or getattr(getattr(rtol, "dtype", None), "kind", "") in ("b", "c"):
        raise InputError(f"rtol must be a number, got {rtol!r}")
    try:
        value = float(rtol)
    except (TypeError, ValueError) as exc:
        raise InputError(f"rtol must be a number, got {rtol!r}") from exc
    if not (math.isfinite(value) and 0 < value <= RTOL_MAX):
        raise InputError(f"rtol must be in (0, {RTOL_MAX:g}], got {rtol!r}")
    return value
