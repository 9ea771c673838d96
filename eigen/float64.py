"""A float64 numeric context with the names of ``mpmath.mp`` that the code uses.

``FLOAT64`` lets the same code — the generated closed forms of
:mod:`symbolic.generated` and the series, onset and shape routines — run in double
precision with NumPy / SciPy (the fast path), or in arbitrary precision with
``mpmath.mp``.  Only the names used in this project are provided.
"""

from contextlib import nullcontext
from types import SimpleNamespace

import numpy as np


def _sqrt(x):
    arr = np.asarray(x)
    if np.isrealobj(arr) and np.all(arr >= 0):
        return np.sqrt(x)
    return np.sqrt(arr.astype(complex)) if arr.ndim else np.sqrt(complex(x))


def _findroot(f, bracket, solver=None, **_):
    """Bracketed root (Brent) for a ``(a, b)`` bracket; mirrors mpmath.findroot's call."""
    import scipy.optimize as so  # SciPy on first use: it takes most of a second to import

    a, b = (float(v) for v in bracket)
    return so.brentq(lambda x: float(np.real(f(x))), a, b, xtol=1e-300,
                     rtol=4 * np.finfo(float).eps)


def _nstr(x, n=6, **_):
    if isinstance(x, complex):
        return f"({x.real:.{n}g}{x.imag:+.{n}g}j)"
    return f"{float(x):.{n}g}"


#: mpmath names -> the NumPy and SciPy functions of the same meaning.
_NUMPY = dict(exp="exp", log="log", atan="arctan", re="real", im="imag", conj="conj",
              sign="sign", isfinite="isfinite")
_SCIPY = dict(gamma="gamma", hyp0f1="hyp0f1", hyp2f1="hyp2f1", besselj="jv")


class _Float64(SimpleNamespace):
    """The float64 context: NumPy names at once, SciPy's special functions on first use
    (SciPy takes most of a second to import; a command that never evaluates them should
    not pay for it)."""

    def __getattr__(self, name):
        if name not in _SCIPY:
            raise AttributeError(name)
        import scipy.special as sc

        value = getattr(sc, _SCIPY[name])
        setattr(self, name, value)
        return value


FLOAT64 = _Float64(
    name="float64",
    mpf=float,
    mpc=complex,
    pi=np.pi,
    inf=np.inf,
    eps=np.finfo(float).eps,
    dps=15,
    sqrt=_sqrt,
    findroot=_findroot,
    nstr=_nstr,
    workdps=lambda dps: nullcontext(),
    **{name: getattr(np, f) for name, f in _NUMPY.items()},
)
