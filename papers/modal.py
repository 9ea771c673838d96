"""The bypass series written out from the paper's formulas, on the roots ``slump.roots`` gives.

For what the public API does not offer and the reproduction needs: the series continued
past t_d* (the dashed curves of Fig. 3), the series truncated to N modes at a given
time (to test which truncation the paper's Table 2 used), and coefficients C_n other
than the biorthogonal projection (to test how the printed C_3 of Table 1 could have come
about).  Everything is the paper's own formulas on the library's roots λ_n and h_e*:

* eigenfunctions (3.24) in entire form: with a = 4h^{3/2}/9 and F_b(x) = 0F1(; b; x),
  η^{1/4} J_{-1/3}(κη^{3/4}) ∝ F_{2/3}(−aλη^{3/2}), so
  f(η; λ) = (F_{2/3}(−aλη^{3/2}) − F_{2/3}(−aλ))/(λ F_{2/3}(−aλ)) and
  f'(η; λ) = −(9/4) a η^{1/2} F_{5/3}(−aλη^{3/2})/F_{2/3}(−aλ);
* S*(τ) = Σ C_n e^{−λ_n τ} (3.22), q*(τ) = Σ λ_n C_n e^{−λ_n τ}/8 (3.26),
  u*(η, τ) = Σ C_n f_n(η) e^{−λ_n τ} (3.23), τ = t* − t_e*;
* φ = ∫u²dη/ū², ψ = ∫η^{1/2}u_η²dη/ū², ū = ∫u dη ((3.35) with y = h*η), by
  Gauss–Legendre quadrature in σ = η^{1/2} (smooth integrands: u is a series in η^{3/2}).

Computed in a private mpmath context at ``dps`` digits.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import slump
from slump.eigen.accuracy import Accuracy
from slump.eigen.errors import CheckFailed

#: Gauss-Legendre nodes in σ = η^{1/2} (the integrands are polynomial-like in σ).
NODES = 48


@dataclass(frozen=True)
class ModeSum:
    """What an N-term modal sum needs: h_e*, the first N roots λ_n and their biorthogonal
    coefficients C_n (slump.roots)."""

    sf: str
    dps: int
    he: object
    lam: tuple
    C: tuple

    @property
    def N(self):
        return len(self.lam)

    def context(self):
        return Accuracy.of(dps=self.dps).context()

    def with_coefficients(self, C):
        return ModeSum(self.sf, self.dps, self.he, self.lam, tuple(C))


@lru_cache(maxsize=64)
def modes(sf, n, dps=20):
    """The :class:`ModeSum` of ``slump.roots(sf, n, dps=dps)``."""
    r = slump.roots(sf, n, dps=dps)
    return ModeSum(sf, dps, r.he.value, tuple(m.lam.value for m in r.modes),
                 tuple(m.C.value for m in r.modes))


def eigenfunction(ctx, eta, lam, h):
    """f(η; λ) of (3.24) in entire form (f(1) = 0)."""
    a = 4 * h ** ctx.mpf(1.5) / 9
    third = ctx.mpf(2) / 3
    base = ctx.hyp0f1(third, -a * lam)
    return (ctx.hyp0f1(third, -a * lam * eta ** ctx.mpf(1.5)) - base) / (lam * base)


def eigenfunction_slope(ctx, eta, lam, h):
    """df/dη of (3.24): −(9/4) a η^{1/2} F_{5/3}(−aλη^{3/2})/F_{2/3}(−aλ)."""
    a = 4 * h ** ctx.mpf(1.5) / 9
    z = -a * lam * eta ** ctx.mpf(1.5)
    return (-ctx.mpf(9) / 4 * a * ctx.sqrt(eta) * ctx.hyp0f1(ctx.mpf(5) / 3, z)
            / ctx.hyp0f1(ctx.mpf(2) / 3, -a * lam))


def slope(m, tau):
    """S*(τ) of (3.22) with the modes ``m``."""
    ctx = m.context()
    return ctx.re(ctx.fsum(C * ctx.exp(-lam * tau) for lam, C in zip(m.lam, m.C)))


def discharge(m, tau):
    """q*(τ) of (3.26) with the modes ``m``."""
    ctx = m.context()
    return ctx.re(ctx.fsum(lam * C * ctx.exp(-lam * tau) / 8 for lam, C in zip(m.lam, m.C)))


def last_term(m, tau):
    """|λ_N C_N e^{−λ_N τ}|/8 + |C_N e^{−λ_N τ}|: the size of the last mode at τ."""
    ctx = m.context()
    lam, C = m.lam[-1], m.C[-1]
    return abs(C * ctx.exp(-lam * tau)) * (1 + abs(lam) / 8)


def continued(sf, taus, tol=1e-12, n_max=64):
    """(S*, q*) of (3.22), (3.26) at each τ > 0 of ``taus`` (also past t_d*, where the
    stage has ended: Fig. 3's continuations), with enough modes that the last one is
    below ``tol`` at the smallest τ (doubling from 8; CheckFailed beyond ``n_max``)."""
    tau_min = min(taus)
    if not tau_min > 0:
        raise CheckFailed("the modal series converges only for τ > 0")
    n = 8
    while n <= n_max:
        m = modes(sf, n)
        if last_term(m, tau_min) < tol:
            return [(float(slope(m, t)), float(discharge(m, t))) for t in taus]
        n *= 2
    raise CheckFailed(f"the modal series at S_f* = {sf} needs more than {n_max} modes at "
                      f"τ = {tau_min}")


@lru_cache(maxsize=4)
def _gauss(dps):
    """Nodes η_k and weights of ∫_0^1 g(η) dη = ∫_0^1 2σ g(σ²) dσ."""
    ctx = Accuracy.of(dps=dps).context()
    x, w = np.polynomial.legendre.leggauss(NODES)
    sig = [(ctx.mpf(float(v)) + 1) / 2 for v in x]
    return tuple((s * s, ctx.mpf(float(wk)) * s) for s, wk in zip(sig, w))


def quadrature_points(m):
    """(η, weight) pairs of the Gauss rule in σ = η^{1/2} (float64 nodes: the rule is
    exact to ~1e-16 for the smooth integrands here, far below what is compared)."""
    return _gauss(m.dps)


def profile(m, eta, tau):
    """u*(η, τ) of (3.23)."""
    ctx = m.context()
    return ctx.re(ctx.fsum(C * eigenfunction(ctx, eta, lam, m.he) * ctx.exp(-lam * tau)
                           for lam, C in zip(m.lam, m.C)))


def shape_factors(m, tau):
    """(φ, ψ) of (3.35) for the N-mode profile at τ, by quadrature."""
    ctx = m.context()
    u1 = u2 = g2 = 0
    for eta, w in quadrature_points(m):
        terms = [(C * ctx.exp(-lam * tau), lam) for lam, C in zip(m.lam, m.C)]
        u = ctx.re(ctx.fsum(c * eigenfunction(ctx, eta, lam, m.he) for c, lam in terms))
        du = ctx.re(ctx.fsum(c * eigenfunction_slope(ctx, eta, lam, m.he) for c, lam in terms))
        u1, u2, g2 = u1 + w * u, u2 + w * u * u, g2 + w * ctx.sqrt(eta) * du * du
    return u2 / u1**2, g2 / u1**2


# --- coefficients other than the biorthogonal projection --------------------------------
def initial_profile(ctx, eta, h):
    """u*(η, t_e*) of (3.21b): the Bagnold profile (2/3) h^{3/2} (1 − η^{3/2})."""
    return 2 * h ** ctx.mpf(1.5) * (1 - eta ** ctx.mpf(1.5)) / 3


def least_squares(m, weight=None):
    """C_n minimising ∫|Σ C_n f_n − u_0|² dη, either subject to Σ C_n = 1 (S*(t_e*) = 1,
    ``weight`` None) or with ``weight``·|Σ C_n − 1|² added (weighted least squares on
    (S*, u*)); Hermitian normal equations, so a conjugate pair gets conjugate C."""
    ctx, N = m.context(), m.N
    A, b = ctx.matrix(N, N), ctx.matrix(N, 1)
    for eta, w in quadrature_points(m):
        f = [eigenfunction(ctx, eta, lam, m.he) for lam in m.lam]
        u0 = initial_profile(ctx, eta, m.he)
        for i in range(N):
            b[i] += w * ctx.conj(f[i]) * u0
            for j in range(N):
                A[i, j] += w * ctx.conj(f[i]) * f[j]
    if weight is not None:
        for i in range(N):
            b[i] += weight
            for j in range(N):
                A[i, j] += weight
        x = ctx.lu_solve(A, b)
        return m.with_coefficients(x[i] for i in range(N))
    M, r = ctx.matrix(N + 1, N + 1), ctx.matrix(N + 1, 1)
    for i in range(N):
        for j in range(N):
            M[i, j] = A[i, j]
        M[i, N] = M[N, i] = 1
        r[i] = b[i]
    r[N] = 1
    x = ctx.lu_solve(M, r)
    return m.with_coefficients(x[i] for i in range(N))


def collocation(m, etas):
    """C_n with Σ C_n = 1 and Σ C_n f_n(η_k) = u_0(η_k) at the N − 1 depths ``etas``."""
    ctx, N = m.context(), m.N
    if len(etas) != N - 1:
        raise CheckFailed(f"collocation with {N} modes needs {N - 1} depths, got {len(etas)}")
    M, r = ctx.matrix(N, N), ctx.matrix(N, 1)
    for j in range(N):
        M[0, j] = 1
    r[0] = 1
    for i, eta in enumerate(etas, start=1):
        eta = ctx.mpf(eta)
        for j, lam in enumerate(m.lam):
            M[i, j] = eigenfunction(ctx, eta, lam, m.he)
        r[i] = initial_profile(ctx, eta, m.he)
    x = ctx.lu_solve(M, r)
    return m.with_coefficients(x[i] for i in range(N))
