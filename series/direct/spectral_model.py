"""The full problem (2.33)–(2.37) collocated in ζ = η^{3/2}: a DAE M x' = F(x) in stretched time.

Front fixing as in :mod:`series.direct.solver`: η = y/h, u = H w with H = h^{3/2}, the basal
speed P = dH/dt, and stretched time dt/dσ = H/H_s (H_s = (S_f* - 1)^{3/4}).  Then (2.34),
(2.33) read

    H_s w_σ = S - P w + P ζ ∂_ζ w + (9/4) ζ ∂_ζ² w + (3/2) ∂_ζ w,     w(1) = 0,
    H_s S_σ = -8 H^{8/3} ∫_0^1 w dη,   H_s (ln H)_σ = P,   H_s t_σ = H,

collocated at the Chebyshev–Lobatto nodes ζ_0..ζ_{n-1} (:mod:`series.direct.chebyshev`; no
condition at ζ = 0, where the solution is analytic).  The state is
x = (w_0..w_{n-1}, S, ln H, t, P).  P is the algebraic variable of the basal rule (2.10)–(2.12):

- bypass: P = 0 (the thickness is frozen, 0 ≤ γ ≤ h^{1/2});
- detrainment: γ = 0, i.e. ∂_ζ w(1) = 0, which fixes P as its Lagrange multiplier (a DAE of
  index 2: the constraint holds at every stage of the implicit step, so it does not drift).

M is the identity on the differential rows and zero on the constraint row.  Entrainment is not
integrated: it is the exact similarity solution (3.2)–(3.16), and the run starts from it at
t_e*.  The observables of a state: S, h = H^{2/3}, q = h H ∫w dη ((2.33)), the basal shear rate
γ_b = h^{1/2} g with g = -(3/2) ∂_ζ w(1) = -∂_η w(1) ((2.36)), and u_s = H w_0.
"""

from dataclasses import dataclass

import numpy as np

BYPASS = "bypass"
DETRAINMENT = "detrainment"


@dataclass(frozen=True)
class Observables:
    """S, h, q, γ_b, u_s of one state (numbers of the run's arithmetic)."""

    S: object
    h: object
    q: object
    gamma_b: object
    u_s: object

    FIELDS = ("S", "h", "q", "gamma_b", "u_s")


class LayerModel:
    """F(x), its Jacobian (doubles) and the observables, for one collocation and S_f*.

    ``colloc`` is a :class:`~series.direct.chebyshev.Collocation`, ``sf`` S_f* as a number of
    ``arith`` (or anything it converts exactly), ``arith`` the arithmetic of the residuals.
    """

    def __init__(self, colloc, sf, arith):
        n = colloc.n
        self.n, self.size, self.arith, self.colloc = n, n + 4, arith, colloc
        self.S, self.LOGH, self.T, self.P = n, n + 1, n + 2, n + 3
        self.lap, self.adv = arith.matrix(colloc.lap), arith.matrix(colloc.adv)
        self.base, self.weights = arith.array(colloc.base), arith.array(colloc.weights)
        self.zeta = arith.array(colloc.zeta)
        self.hs = arith.number(arith.number(sf) - 1) ** arith.number(0.75)
        self.f_lap, self.f_adv = np.array(self.lap, float), np.array(self.adv, float)
        self.f_base, self.f_weights = np.array(self.base, float), np.array(self.weights, float)
        self.f_hs = float(self.hs)
        self.mass = np.ones(self.size)
        self.mass[self.P] = 0.0
        #: the constraint row is scaled to entries of order one.
        self.base_scale = 1.0 / float(np.max(np.abs(self.f_base)))

    # --- the DAE ---------------------------------------------------------------------
    def rhs(self, x, stage):
        """F(x) in the run's arithmetic (x of the same arithmetic)."""
        n, a = self.n, self.arith
        w, S, L, P = x[:n], x[self.S], x[self.LOGH], x[self.P]
        out = np.empty(self.size, dtype=x.dtype)
        lap_w = self.lap.dot(w)
        if stage == DETRAINMENT:
            out[:n] = (S + lap_w + P * self.adv.dot(w)) / self.hs
            out[self.P] = self.base.dot(w) * self.base_scale
        else:
            out[:n] = (S + lap_w) / self.hs
            out[self.P] = P
        out[self.S] = -8 * a.exp(8 * L / 3) * self.weights.dot(w) / self.hs
        out[self.LOGH] = P / self.hs
        out[self.T] = a.exp(L) / self.hs
        return out

    def jacobian(self, x, stage):
        """∂F/∂x in doubles at the float64 state ``x``."""
        n, hs = self.n, self.f_hs
        w, L, P = x[:n], x[self.LOGH], x[self.P]
        J = np.zeros((self.size, self.size))
        J[:n, :n] = self.f_lap / hs
        J[:n, self.S] = 1.0 / hs
        big = np.exp(8.0 * L / 3.0)
        J[self.S, :n] = -8.0 * big * self.f_weights / hs
        J[self.S, self.LOGH] = -8.0 * big * (8.0 / 3.0) * (self.f_weights @ w) / hs
        J[self.LOGH, self.P] = 1.0 / hs
        J[self.T, self.LOGH] = np.exp(L) / hs
        if stage == DETRAINMENT:
            J[:n, :n] += P * self.f_adv / hs
            J[:n, self.P] = (self.f_adv @ w) / hs
            J[self.P, :n] = self.f_base * self.base_scale
        else:
            J[self.P, self.P] = 1.0
        return J

    def consistent_speed(self, x):
        """P that keeps ∂_ζ w(1) = 0 to first order from the float64 state ``x`` (the
        derivative of the constraint; ill-conditioned, ~n^6 ε, so only the first Newton
        guess after t_d*)."""
        w, S = x[:self.n], x[self.S]
        num = -(self.f_base @ (S + self.f_lap @ w))
        return float(num / (self.f_base @ (self.f_adv @ w)))

    # --- observables -----------------------------------------------------------------
    def basal_ratio(self, x):
        """g = γ_b / h^{1/2} = -(3/2) ∂_ζ w(1), in [0, 1] by (2.36)."""
        return -1.5 * self.base.dot(x[:self.n])

    def observables(self, x):
        """:class:`Observables` of state ``x``."""
        a, n = self.arith, self.n
        H = a.exp(x[self.LOGH])
        h = H ** (a.number(2) / 3)
        q = h * H * self.weights.dot(x[:n])
        gamma = h ** (a.number(1) / 2) * self.basal_ratio(x)
        return Observables(S=x[self.S], h=h, q=q, gamma_b=gamma, u_s=H * x[0])

    def profile(self, x, y):
        """u(y) at depths ``y`` (floats ≥ 0) by barycentric interpolation of w in ζ;
        zero below the base."""
        a, c = self.arith, self.colloc
        H = a.exp(x[self.LOGH])
        h = H ** (a.number(2) / 3)
        w = list(x[:self.n]) + [a.number(0)]
        out = []
        for yk in y:
            eta = a.number(yk) / h
            if eta > 1:
                out.append(a.number(0))
                continue
            z = eta ** (a.number(3) / 2)
            terms, hit = [], None
            for zj, bj, wj in zip(self.zeta, c.bary, w, strict=True):
                if z == zj:
                    hit = wj
                    break
                terms.append((a.number(bj) / (z - zj), wj))
            if hit is None:
                num = sum(t * wj for t, wj in terms)
                hit = num / sum(t for t, _ in terms)
            out.append(H * hit)
        return out

    def bagnold_state(self, he, te):
        """The state at t_e*: w = (2/3)(1 - ζ) (the profile (3.2) with h = h_e*), S = 1,
        H = h_e*^{3/2}, t = t_e*, P = 0."""
        a, n = self.arith, self.n
        x = np.empty(self.size, dtype=self.lap.dtype)
        x[:n] = [a.number(2) / 3 * (1 - z) for z in self.zeta[:n]]
        x[self.S] = a.number(1)
        x[self.LOGH] = a.number(3) / 2 * a.log(a.number(he))
        x[self.T] = a.number(te)
        x[self.P] = a.number(0)
        return x
