"""A float64 numeric context for the generated closed forms (NumPy / SciPy).

``FLOAT64`` exposes the names the generated functions use (``hyp0f1``, ``hyp2f1``,
``besselj``, ``gamma``, ``sqrt``, ``pi``, ``mpf``, ...), so the same expressions from
:mod:`symbolic.generated` evaluate vectorised in double precision.  It serves the
cheap stages of the root search (counting, seeding) and the float64 fast path.
"""

from types import SimpleNamespace

import numpy as np
import scipy.special as sc


def _sqrt(x):
    return np.sqrt(x) if np.isrealobj(x) and np.all(np.asarray(x) >= 0) else np.sqrt(
        np.asarray(x, dtype=complex))


FLOAT64 = SimpleNamespace(
    mpf=float,
    pi=np.pi,
    sqrt=_sqrt,
    exp=np.exp,
    log=np.log,
    gamma=sc.gamma,
    hyp0f1=sc.hyp0f1,
    hyp2f1=sc.hyp2f1,
    besselj=sc.jv,
)
