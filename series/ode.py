"""Gragg–Bulirsch–Stoer extrapolation: an arbitrary-precision ODE integrator.

The modified midpoint rule has an error expansion in even powers of its substep,
so polynomial extrapolation of its results for n = 2, 4, 6, ... substeps raises
the order by two per column (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.9).
Each step is accepted when the last two diagonal entries of the tableau agree to
the tolerance; the step size adapts to the observed error.  Accepted steps are
kept, so the solution can be evaluated anywhere by one more step from the
nearest stored point.
"""

from bisect import bisect_right
from dataclasses import dataclass, field

import mpmath
from slump.eigen.errors import CheckFailed

_SEQUENCE = (2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30, 32)
#: step-size factor after a step that converged in column k (deeper columns at high
#: precision are cheaper than many short steps, so the step only stops growing at k > 9).
_GROWTH = {2: 2, 3: 2, 4: 2, 5: 2, 6: mpmath.mpf(3) / 2, 7: mpmath.mpf(3) / 2,
           8: mpmath.mpf(5) / 4, 9: 1}


def _midpoint(f, x, y, H, n):
    h = H / n
    z0 = y
    z1 = [a + h * b for a, b in zip(y, f(x, y))]
    for i in range(1, n):
        z0, z1 = z1, [a + 2 * h * b for a, b in zip(z0, f(x + i * h, z1))]
    end = f(x + H, z1)
    return [(a + b + h * c) / 2 for a, b, c in zip(z0, z1, end)]


def gbs_step(f, x, y, H, tol, scale=None):
    """One extrapolated step; returns (y_new, error estimate, columns) or None.

    The error test is componentwise: |Δy_i| ≤ tol·max(|y_i|, scale_i), so components
    of very different sizes (S* tiny, w huge near critical damping) are each held
    to the relative tolerance.
    """
    scale = scale or [1] * len(y)
    table = []
    for k, n in enumerate(_SEQUENCE):
        row = [_midpoint(f, x, y, H, n)]
        for j in range(1, k + 1):
            factor = (mpmath.mpf(n) / _SEQUENCE[k - j]) ** 2 - 1
            row.append([a + (a - b) / factor for a, b in zip(row[j - 1], table[k - 1][j - 1])])
        table.append(row)
        if k >= 2:
            err = max(abs(a - b) / max(abs(a), s)
                      for a, b, s in zip(row[-1], table[k - 1][-1], scale))
            if err <= tol:
                return row[-1], err, k
    return None


@dataclass
class Solution:
    """Accepted steps of an integration: ``xs`` and ``ys`` (lists), the rhs and tolerance."""

    f: object
    tol: object
    scale: list = None
    xs: list = field(default_factory=list)
    ys: list = field(default_factory=list)
    error: object = 0
    evaluations: int = 0

    def __call__(self, x):
        """y(x) for x inside the integrated range (one more step from the nearest point)."""
        i = max(0, bisect_right(self.xs, x) - 1)
        if x == self.xs[i]:
            return list(self.ys[i])
        out = gbs_step(self.f, self.xs[i], self.ys[i], x - self.xs[i], self.tol, self.scale)
        if out is None:
            raise CheckFailed("extrapolation did not converge inside an accepted step")
        return out[0]


def integrate(f, x0, y0, x1, tol, first_step=None):
    """Integrate y' = f(x, y) from x0 to x1 > x0 to relative tolerance ``tol``.

    Each component is measured against the larger of its current and initial size
    (1 for a component that starts at 0).
    """
    counted = {"n": 0}

    def g(x, y):
        counted["n"] += 1
        return f(x, y)

    scale = [abs(v) if v != 0 else 1 for v in y0]
    sol = Solution(g, tol, scale, [mpmath.mpf(x0)], [list(y0)])
    x, y = mpmath.mpf(x0), list(y0)
    H = mpmath.mpf(first_step or (x1 - x0) / 20)
    while x < x1:
        H = min(H, x1 - x)
        out = gbs_step(g, x, y, H, tol, scale)
        if out is None:
            H /= 2
            if H < (x1 - x0) * mpmath.mpf(10) ** -12:
                raise CheckFailed("ODE step size underflow: the right-hand side is not smooth")
            continue
        y, err, k = out
        x += H
        sol.xs.append(x)
        sol.ys.append(list(y))
        sol.error += err
        H *= _GROWTH.get(k, mpmath.mpf(4) / 5)
    sol.evaluations = counted["n"]
    return sol
