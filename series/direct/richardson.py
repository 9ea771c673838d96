"""Richardson extrapolation and observed order from solutions on successively refined grids.

For a quantity f computed with spacing δ, δ/r, δ/r^2, ... whose error behaves as C δ^p, the
observed order from three levels is p_obs = log(|f_1 - f_0| / |f_2 - f_1|) / log r.  The returned
value is the extrapolation f_2 + (f_2 - f_1)/(r^p - 1) with the design order p, and the error bar
is the change of the extrapolant between the last two pairs of levels (see ``richardson``).  The
helper is tested on manufactured data a + b δ^2 + c δ^3.  Results are
:class:`~slump.eigen.estimate.Estimate` (value and error bar; arrays for ``richardson_array``);
the observed order is :func:`order_of` of the same levels.
"""

import math

import numpy as np
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.estimate import Estimate

#: observed orders accepted for a design order of 2 (coupled space-time refinement).  The upper
#: end admits quantities whose δ^2 coefficient nearly vanishes (S_d at S_f = 6 shows 2.8-2.9);
#: the error bar never relies on an order above the design order.
ORDER_BAND = (1.5, 3.2)


def observed_order(coarse, medium, fine, ratio=2.0):
    """p_obs from three levels; ``inf`` when the two differences vanish to round-off."""
    d1, d2 = abs(medium - coarse), abs(fine - medium)
    floor = 64 * np.finfo(float).eps * max(abs(coarse), abs(medium), abs(fine), 1e-300)
    if d2 <= floor:
        return math.inf
    if d1 <= floor:
        return 0.0
    return math.log(d1 / d2) / math.log(ratio)


def order_of(levels, ratio=2.0):
    """The observed order of the last three levels (None with two levels, or when the
    differences vanish to round-off)."""
    if len(levels) < 3:
        return None
    p_obs = observed_order(*(float(v) for v in levels[-3:]), ratio=ratio)
    return p_obs if math.isfinite(p_obs) else None


def _extrapolate(coarse, fine, ratio, order):
    return fine + (fine - coarse) / (ratio**order - 1.0)


def richardson(levels, ratio=2.0, order=2.0, band=ORDER_BAND, check=True):
    """Estimate from values on levels refined by ``ratio`` (coarse first; at least two).

    Two levels: the extrapolated value with the finest level's estimated error
    |f_1 - f_0|/(r^p - 1).  Three or more: the extrapolation of the last two levels with error
    |R_2 - R_1|, the change of the extrapolant between the last two pairs (an estimate of the
    error of the coarser extrapolant, hence conservative for the finer one), never less than
    the change its observed order implies.  The observed order of the last three levels must lie
    in ``band``, else CheckFailed (``check=False`` returns the estimate regardless).
    """
    values = [float(v) for v in levels]
    if len(values) < 2 or not all(math.isfinite(v) for v in values):
        raise InputError(f"richardson needs at least two finite levels, got {levels!r}")
    rounding = 8 * float(np.finfo(float).eps) * max(abs(v) for v in values)
    value = _extrapolate(values[-2], values[-1], ratio, order)
    if len(values) == 2:
        return Estimate(value, abs(values[-1] - values[-2]) / (ratio**order - 1.0) + rounding)
    p_obs = observed_order(*values[-3:], ratio=ratio)
    if check and math.isfinite(p_obs) and not band[0] <= p_obs <= band[1]:
        raise CheckFailed(
            f"observed order {p_obs:.2f} outside {band} (levels {values}); refine the grids"
        )
    previous = _extrapolate(values[-3], values[-2], ratio, order)
    q = max(min(order, p_obs), band[0]) if math.isfinite(p_obs) else order
    gap = abs(1.0 / (ratio**q - 1.0) - 1.0 / (ratio**order - 1.0))
    order_gap = abs(values[-1] - values[-2]) * gap
    return Estimate(value, max(abs(value - previous), order_gap) + rounding)


def richardson_array(levels, ratio=2.0, order=2.0):
    """Pointwise extrapolation of equally shaped arrays, coarse first: an Estimate of arrays
    (no order check: orders of single samples fluctuate where differences change sign; the
    error bar uses the design order)."""
    stack = np.asarray(levels, dtype=float)
    if stack.shape[0] < 2:
        raise InputError("richardson_array needs at least two levels")
    diff = stack[-1] - stack[-2]
    factor = ratio**order - 1.0
    rounding = 8 * np.finfo(float).eps * np.abs(stack[-1])
    return Estimate(stack[-1] + diff / factor, np.abs(diff) / factor + rounding)
