"""The bypass stage in the Laplace domain, for short times τ = t* - t_e*.

The modal series (3.22)-(3.27) converges like e^{-λ_N τ}; for brittle slopes the
zero of γ* comes so early (τ_d ≈ 2e-3 at S_f* = 1e4, λ_n ≈ 0.0066 n²) that it would
need thousands of modes.  Every linear functional y = ℓ(S, u) of the bypass state
has instead the closed-form transform (:mod:`symbolic.bypass`, "Laplace domain")

    ŷ(p) = y(0)/p - w(λ) ν(λ)/E(λ),    λ = -p,    ν = C_numerator,

and ``(d/dτ)y`` has ``λ w ν/E``.  It is inverted by the fixed Talbot rule (Abate &
Valkó 2004, Int. J. Numer. Meth. Engng 60, 979-993): M nodes on the contour
s(θ) = rθ(cot θ + i), r = 2M/(5τ), at M digits of working precision give about 0.6M
digits.  Each value is computed with M and M' = 6M/5 nodes; the difference is its
error estimate and a disagreement beyond the requested digits raises CheckFailed.
The contour encloses every pole p = -λ_n while |Im λ_n| τ < 2M/5·π, which holds at
the short times this is used for (|Im λ_{1,2}| τ_d < 1 for S_f* ≥ 10).

Quadratic functionals need no quadrature.  The bypass operator L is symmetric for
the bilinear form B of :mod:`symbolic.bypass`, so e^{Lτ} is B-self-adjoint and
with W(s) = B((1, u_0), x(s)) (linear in the state x(s)):

    D1(τ) = B(x(τ), x(τ)) = W(2τ),    D2(τ) = -B(x(τ), L x(τ)) = -W'(2τ),

the two sums the shape factors (3.35) are made of (:mod:`series.model.bypass.shape`).
"""

import math
from dataclasses import dataclass, field
from functools import lru_cache

import mpmath
from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate
from slump.symbolic import generated as gen

KINDS = ("S", "q", "gamma", "W")
#: digits of the Talbot rule per node (Abate & Valkó: 0.6), used to choose M.
DIGITS_PER_NODE = 0.6
#: digits of the Bromwich bound of :meth:`Transform.slope_bound` (a bound needs few).
BOUND_DPS = 20
_WEIGHT = {kind: getattr(gen, f"transform_weight_{kind}") for kind in KINDS}
_INITIAL = {kind: getattr(gen, f"initial_{kind}") for kind in KINDS}
_F_AT = (gen.F23_at, gen.F53_at, gen.F83_at)


def _private(dps):
    """A new mpmath context at ``dps`` digits (its precision belongs to one computation)."""
    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


def talbot_nodes(tau, M, dps):
    """Fixed Talbot nodes s_k and weights c_k with f(τ) ≈ Re Σ c_k F(s_k), k < M
    (numbers of a private context at ``dps`` digits)."""
    ctx = _private(dps)
    tau = ctx.convert(tau)
    r = ctx.mpf(2 * M) / (5 * tau)
    nodes, weights = [r], [r / M * ctx.exp(r * tau) / 2]
    for k in range(1, M):
        theta = ctx.pi * k / M
        cot = ctx.cot(theta)
        s = r * theta * (cot + 1j)
        sigma = theta + (theta * cot - 1) * cot
        nodes.append(s)
        weights.append(r / M * ctx.exp(s * tau) * (1 + 1j * sigma))
    return tuple(nodes), tuple(weights)


@lru_cache(maxsize=64)
def _node_values(h, tau, M, dps):
    """(c_k, λ_k, ν/E, wall) at the Talbot nodes of (τ, M): everything a transform needs."""
    nodes, weights = talbot_nodes(tau, M, dps)
    ctx = _private(dps)
    h = ctx.convert(h)
    out = []
    for s, c in zip(nodes, weights):
        lam = -s
        f23, f53, f83 = (F(ctx, lam, h) for F in _F_AT)
        out.append((c, lam, gen.nu_over_E(ctx, lam, h, f23, f83),
                    gen.wall_of_values(ctx, f23, f53)))
    return tuple(out)


@dataclass(frozen=True)
class Transform:
    """Bypass quantities at τ > 0 by Talbot inversion, to about ``digits`` digits.

    ``ctx`` is the context the results are numbers of (default: a private one at
    ``digits`` digits); the inversion itself runs in private contexts of its own.
    """

    h: object
    digits: int
    ctx: object = field(default=None, compare=False)

    def __post_init__(self):
        if self.ctx is None:
            object.__setattr__(self, "ctx", _private(self.digits))

    @property
    def nodes(self):
        """(M, M'): the two node counts whose results are compared."""
        m = math.ceil(self.digits / DIGITS_PER_NODE) + 4
        return m, m + m // 5

    def _invert(self, term, tau, scale):
        """Re Σ c_k term(λ_k, ν/E, wall) for both node counts, as an Estimate; their
        difference must be below 10^-digits relative to max(``scale``, |value|)."""
        out = self.ctx
        if not tau > 0:
            raise CheckFailed(f"the Laplace inversion needs τ > 0, got {out.nstr(tau, 5)}")
        m1, m2 = self.nodes
        dps = m2 + 10
        wide = _private(dps)
        values = []
        for M in (m1, m2):
            values.append(wide.re(wide.fsum(
                c * term(wide, lam, nu_E, wall)
                for c, lam, nu_E, wall in _node_values(self.h, tau, M, dps))))
        err = abs(values[1] - values[0])
        if err > max(scale, abs(values[1])) * wide.mpf(10) ** (-self.digits):
            raise CheckFailed(f"Talbot inversion at τ = {out.nstr(tau, 8)} did not converge "
                              f"to {self.digits} digits (two node counts differ by "
                              f"{wide.nstr(err, 3)})")
        return Estimate(out.mpf(values[1]), out.mpf(err + abs(values[1]) * out.eps))

    def estimate(self, kind, tau, derivative=0):
        """d^k/dτ^k (k = 0, 1) of S, q, γ or W at τ, with its error estimate."""
        if derivative not in (0, 1):
            raise ValueError(f"derivative must be 0 or 1, got {derivative}")
        weight, initial = _WEIGHT[kind], _INITIAL[kind]

        def term(ctx, lam, nu_E, wall):
            h = ctx.convert(self.h)
            modal = weight(ctx, lam, h, wall) * nu_E
            return lam * modal if derivative else -initial(ctx, h) / lam - modal  # y(0)/p, p = -λ

        return self._invert(term, tau, max(abs(initial(self.ctx, self.h)), 1))

    def value(self, kind, tau, derivative=0):
        return self.estimate(kind, tau, derivative).value

    def profile(self, eta, tau):
        """u*(η, τ): the profile (3.23) as u_0(η)/p + f(η; λ) s̃."""
        def term(ctx, lam, nu_E, wall):
            h, e = ctx.convert(self.h), ctx.convert(eta)
            return -gen.u0(ctx, e, h) / lam - gen.f_mode(ctx, e, lam, h) * nu_E

        return self._invert(term, tau, max(abs(gen.u0(self.ctx, eta, self.h)), 1)).value

    def slope_bound(self, T):
        """A bound on |γ*'(τ)| for all 0 ≤ τ ≤ T from the Bromwich integral on Re p = 1/T:
        |γ*'(τ)| ≤ e^{τ/T}/π ∫_0^∞ |L[γ*'](1/T + iy)| dy ≤ (e/π) ∫ ..., finite because
        L[γ*'] = O(p^{-3/2}) (γ*' ~ τ^{1/2}); it grows like T^{1/2}.  The quadrature's
        own error estimate is added."""
        ctx = _private(BOUND_DPS)
        h, c = ctx.convert(self.h), 1 / ctx.convert(T)

        def size(y):
            lam = -(c + 1j * y)
            f23, f53, f83 = (F(ctx, lam, h) for F in _F_AT)
            wall = gen.wall_of_values(ctx, f23, f53)
            return abs(lam * _WEIGHT["gamma"](ctx, lam, h, wall)
                       * gen.nu_over_E(ctx, lam, h, f23, f83))

        integral, err = ctx.quad(size, [0, c, 10 * c, ctx.inf], error=True)
        return self.ctx.mpf(ctx.e / ctx.pi * (integral + 2 * err))

    def sums(self, tau):
        """(S, ū, D1, D2) at τ with their errors: the inputs of the shape factors (3.35)."""
        S, q = self.estimate("S", tau), self.estimate("q", tau)
        W, dW = self.estimate("W", 2 * tau), self.estimate("W", 2 * tau, derivative=1)
        h = self.ctx.convert(self.h)
        return S, Estimate(q.value / h, q.error / h), W, Estimate(-dW.value, dW.error)
