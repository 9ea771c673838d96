"""One Radau IIA step of the collocated problem, with its error estimate.

The stage increments Z_i = Y_i - x_0 solve M ⊙ (A^{-1} Z)_i / h = F(x_0 + Z_i) (i = 1..s).
They are found by simplified Newton iterations whose linear systems are always solved in
doubles, factorised once per step (:mod:`series.direct.radau`); the residuals are evaluated in
the run's arithmetic.  In doubles this is the usual simplified Newton method; with mpmath
numbers it is mixed-precision iterative refinement: the iteration first converges on the
float64 copy of the model, then continues on the multiple-precision residual, each step
gaining the digits the double-precision solve resolves (about 16 less the condition
number's), until the correction is at the working precision's rounding.
"""

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

#: most Newton iterations in each precision before the step is retried with h/2.
NEWTON_MAX = 30
#: a correction this many times the unit roundoff (relative to the state's scale) ends Newton.
NEWTON_ULPS = 4
#: the corrections have stopped shrinking when one is at least this fraction of the last.
STAGNATION = 0.5
#: ... and within this many times the convergence threshold (the rounding floor).
FLOOR = 1e4


@dataclass(frozen=True)
class Step:
    """The state ``x`` at the end of a step (the run's arithmetic), the scaled error
    estimate ``error`` (≤ 1 accepts), the basal speed ``speed`` at the end (float), and the
    Newton iterations it took."""

    x: object
    error: float
    speed: float
    newton: int


def state_scale(model, x):
    """Scales of the error norm: max|w| for the profile, max(|S|, 1), 1 for ln H (an
    absolute error of ln H is a relative one of H), |t|; the constraint row is not
    measured."""
    n = model.n
    sc = np.ones(model.size)
    sc[:n] = max(float(np.max(np.abs(x[:n]))), 1e-300)
    sc[model.S] = max(abs(float(x[model.S])), 1.0)
    sc[model.T] = max(abs(float(x[model.T])), 1e-300)
    return sc


class RadauStepper:
    """Radau IIA steps for ``model`` (run arithmetic) with its float64 twin ``fmodel``."""

    def __init__(self, model, fmodel, tableau, rtol):
        self.model, self.fmodel, self.tab, self.rtol = model, fmodel, tableau, rtol
        self.ainv = model.arith.matrix(tableau.ainv)
        self.e = model.arith.array(tableau.e_exact)
        self.f_ainv = tableau.ainv_float()
        self.multi = model.arith.name != "float64"
        self.factorisations = self.iterations = 0
        self.differential = np.arange(model.size) != model.P

    def step(self, x0, h, stage, refine=True, restart=False):
        """The step of length ``h`` (σ) from ``x0`` in ``stage``, or None when Newton fails.

        ``refine=False`` stops after the float64 phase (a cheap trial step).  The error
        estimate needs F(x0) with the basal speed at the step's start: the one ``x0`` holds
        (the previous step's end), or with ``restart`` (after a switch, where P jumps) the
        stages' P extrapolated to the start."""
        multi = self.multi and refine
        model = self.model if multi else self.fmodel
        fx0 = self.model.arith.to_float(x0)
        J = self.fmodel.jacobian(fx0, stage)
        lus = self._factor(J, h)
        scale = state_scale(self.model, fx0)
        Z = np.zeros((self.tab.stages, self.model.size))
        Z, iterations = self._newton(self.fmodel, fx0, Z, h, stage, lus, scale)
        if Z is not None and multi:
            Z, more = self._newton(self.model, x0, self.model.arith.from_float(Z), h, stage,
                                   lus, scale)
            iterations += more
        self.iterations += iterations
        if Z is None:
            return None
        start = x0 if multi else fx0
        x1 = start + Z[-1]
        p0 = self._start_speed(Z, start) if restart else start[model.P]
        error = self._estimate(model, start, Z, p0, h, stage, lus[self._real], scale)
        return Step(x=x1, error=error, speed=float(x1[model.P]), newton=iterations)

    def _start_speed(self, Z, x0):
        """P at the step's start from the stage values P(c_i h), by the Lagrange polynomial
        on the nodes c_1..c_s at 0 (order s; P is the index-2 variable)."""
        c, P = self.tab.c, self.model.P
        weights = [np.prod([-c[k] / (c[i] - c[k]) for k in range(len(c)) if k != i])
                   for i in range(len(c))]
        return x0[P] + sum(float(w) * Z[i, P] for i, w in enumerate(weights))

    def _factor(self, J, h):
        M = np.diag(self.model.mass)
        self.factorisations += 1
        lus = []
        for k, (lam, _) in enumerate(self.tab.blocks):
            lus.append(lu_factor((lam / h) * M - J))
            if isinstance(lam, float):
                self._real = k
        return lus

    def _residual(self, model, x0, Z, h, stage):
        """R_i = F(x0 + Z_i) - M ⊙ (A^{-1} Z)_i / h in the model's arithmetic."""
        ainv = self.ainv if model is self.model and self.multi else self.f_ainv
        R = np.empty_like(Z)
        AZ = ainv.dot(Z)
        for i in range(self.tab.stages):
            F = model.rhs(x0 + Z[i], stage)
            R[i] = F - AZ[i] / h
            R[i, model.P] = F[model.P]
        return R

    def _correction(self, R, lus):
        """The Newton correction ΔZ = Re T (Λ/h ⊗ M - I ⊗ J)^{-1} T^{-1} R, in doubles."""
        G = self.tab.Tinv @ R
        dW = np.zeros_like(G)
        for (lam, col), lu in zip(self.tab.blocks, lus, strict=True):
            if isinstance(lam, float):
                dW[col] = lu_solve(lu, G[col].real)
            else:
                dW[col] = lu_solve(lu, G[col])
                dW[col + 1] = np.conj(dW[col])
        return (self.tab.T @ dW).real

    def _newton(self, model, x0, Z, h, stage, lus, scale):
        """Simplified Newton on the stages to the rounding of ``model``'s arithmetic:
        (Z or None when it fails, iterations)."""
        tol, previous, d = NEWTON_ULPS * model.arith.eps, None, self.differential
        for count in range(1, NEWTON_MAX + 1):
            R = model.arith.to_float(self._residual(model, x0, Z, h, stage))
            if not np.all(np.isfinite(R)):
                return None, count
            dZ = self._correction(R, lus)
            Z = Z + model.arith.lift(dZ)
            size = float(np.max(np.abs(dZ[:, d]) / scale[d]))
            if size <= tol:
                return Z, count
            if previous is not None:
                if STAGNATION * previous <= size <= FLOOR * tol:
                    return Z, count
                if size > previous and count > 3:
                    return None, count
            previous = size
        return None, NEWTON_MAX

    def _estimate(self, model, x0, Z, p0, h, stage, lu, scale):
        """Hairer's embedded error estimate (order s), scaled: max |err_i| / (rtol sc_i).
        Its right-hand side F(x0) + M e·Z/(γh) cancels to O(h^s), so it is formed in the
        step's arithmetic before the double-precision solve."""
        tab = self.tab
        x = x0.copy()
        x[model.P] = p0
        rhs = model.rhs(x, stage)
        eZ = (self.e if model is self.model and self.multi else tab.e).dot(Z)
        rhs[:model.P] = rhs[:model.P] + eZ[:model.P] / (tab.gamma * h)
        err = lu_solve(lu, model.arith.to_float(rhs))
        d = self.differential
        return float(np.max(np.abs(err[d]) / (self.rtol * scale[d])))
