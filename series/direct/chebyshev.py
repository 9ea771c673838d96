"""Chebyshev–Lobatto collocation in ζ = η^{3/2} for the layer operator of (2.34).

With η = y/h the diffusion term of (2.34) is h^{-3/2} ∂_η(η^{1/2} ∂_η u) (paper (3.19)).  In
ζ = η^{3/2} it has polynomial coefficients,

    ∂_η(η^{1/2} ∂_η w) = (9/4) ζ ∂_ζ² w + (3/2) ∂_ζ w,        η ∂_η w = (3/2) ζ ∂_ζ w,

and ζ = 0 is a regular singular point with indicial exponents 0 and 1/3: the zero-flux
condition (2.35) selects the exponent 0, so a solution is analytic in ζ at the free surface
(it needs no boundary condition there).  Every bypass eigenfunction (3.24) is an *entire*
function of ζ (η^{1/4} J_{-1/3}(κ η^{3/4}) = κ^{-1/3} × a power series in κ²ζ), and the
Bagnold profile (3.2) is 1 - ζ.  Polynomial interpolation in ζ therefore converges
spectrally where one in η (or η^{3/4} on a uniform grid) cannot.

Nodes ζ_j = (1 - cos(πj/n))/2, j = 0..n; ζ_n = 1 is the base, where w = 0 (2.36).  The
matrices are formed in a private mpmath context at ``dps`` digits (the differentiation
matrix by the barycentric formula with the negative-sum diagonal, the quadrature weights of
∫_0^1 · dη exactly for the degree-n interpolant, by Gauss–Legendre in x = ζ^{1/3}, where
dη = 2x dx), and rounded once to the arithmetic a run uses.
"""

from dataclasses import dataclass, field
from functools import lru_cache

from slump.eigen.accuracy import private_context
from slump.eigen.errors import InputError

#: fewest and most intervals in ζ.
NODES_MIN, NODES_MAX = 4, 200


@dataclass(frozen=True)
class Collocation:
    """The collocation operators on ``n`` intervals, as tuples of mpf at ``dps`` digits.

    ``lap`` (rows and columns 0..n-1) is ∂_η(η^{1/2}∂_η ·) with w_n = 0; ``adv`` is
    ζ∂_ζ - 1 = (2/3)η∂_η - 1, the operator the basal speed multiplies on the fixed layer;
    ``base`` the row of ∂_ζ w(1); ``weights`` the quadrature of ∫_0^1 w dη;
    ``bary`` the barycentric weights of the nodes ``zeta`` (0..n).
    """

    n: int
    dps: int
    zeta: tuple = field(repr=False)
    lap: tuple = field(repr=False)
    adv: tuple = field(repr=False)
    base: tuple = field(repr=False)
    weights: tuple = field(repr=False)
    bary: tuple = field(repr=False)


def _differentiation(ctx, zeta, bary):
    """Barycentric differentiation matrix on the nodes (rows sum to zero)."""
    n1 = len(zeta)
    D = [[ctx.mpf(0)] * n1 for _ in range(n1)]
    for i in range(n1):
        for j in range(n1):
            if i != j:
                D[i][j] = bary[j] / bary[i] / (zeta[i] - zeta[j])
        D[i][i] = -ctx.fsum(D[i][j] for j in range(n1) if j != i)
    return D


def gauss_legendre(ctx, k):
    """Nodes and weights of the k-point Gauss–Legendre rule on [0, 1] (Newton on P_k)."""
    nodes, weights = [], []
    for i in range(1, k + 1):
        x = ctx.cos(ctx.pi * (i - ctx.mpf(1) / 4) / (k + ctx.mpf(1) / 2))
        for _ in range(100):
            p, dp = _legendre(ctx, k, x)
            dx = p / dp
            x -= dx
            if abs(dx) <= 4 * ctx.eps:
                break
        _, dp = _legendre(ctx, k, x)
        nodes.append((1 + x) / 2)
        weights.append(1 / ((1 - x * x) * dp * dp))
    return nodes, weights


def _legendre(ctx, k, x):
    """P_k(x) and P_k'(x) by the three-term recurrence."""
    p0, p1 = ctx.mpf(1), x
    for j in range(2, k + 1):
        p0, p1 = p1, ((2 * j - 1) * x * p1 - (j - 1) * p0) / j
    return p1, k * (x * p1 - p0) / (x * x - 1)


def barycentric_row(ctx, zeta, bary, point):
    """Weights ℓ_j(point) of the interpolant on the nodes (exact at a node)."""
    terms = []
    for zj, bj in zip(zeta, bary, strict=True):
        if point == zj:
            return [ctx.mpf(1) if z == zj else ctx.mpf(0) for z in zeta]
        terms.append(bj / (point - zj))
    total = ctx.fsum(terms)
    return [t / total for t in terms]


def _eta_weights(ctx, zeta, bary):
    """W_j = ∫_0^1 ℓ_j(ζ) dη = ∫_0^1 ℓ_j(x³) 2x dx, exact (degree 3n + 1 in x)."""
    n = len(zeta) - 1
    xs, ws = gauss_legendre(ctx, (3 * n + 2) // 2 + 1)
    W = [ctx.mpf(0)] * (n + 1)
    for x, wq in zip(xs, ws, strict=True):
        for j, lj in enumerate(barycentric_row(ctx, zeta, bary, x**3)):
            W[j] += 2 * wq * x * lj
    return W


@lru_cache(maxsize=32)
def collocation(n, dps):
    """The :class:`Collocation` with ``n`` intervals formed at ``dps`` digits (cached)."""
    if not isinstance(n, int) or not NODES_MIN <= n <= NODES_MAX:
        raise InputError(f"collocation needs an integer number of intervals in "
                         f"[{NODES_MIN}, {NODES_MAX}], got {n!r}")
    ctx = private_context(dps)
    zeta = [(1 - ctx.cos(ctx.pi * j / n)) / 2 for j in range(n + 1)]
    zeta[0], zeta[n] = ctx.mpf(0), ctx.mpf(1)
    bary = [(-1) ** j * (ctx.mpf(1) / 2 if j in (0, n) else ctx.mpf(1)) for j in range(n + 1)]
    D = _differentiation(ctx, zeta, bary)
    D2 = [[ctx.fdot(D[i], [D[k][j] for k in range(n + 1)]) for j in range(n + 1)]
          for i in range(n)]
    lap = tuple(tuple(ctx.mpf(9) / 4 * zeta[i] * D2[i][j] + ctx.mpf(3) / 2 * D[i][j]
                      for j in range(n)) for i in range(n))
    adv = tuple(tuple(zeta[i] * D[i][j] - (1 if i == j else 0) for j in range(n))
                for i in range(n))
    W = _eta_weights(ctx, zeta, bary)
    return Collocation(n=n, dps=dps, zeta=tuple(zeta), lap=lap, adv=adv,
                       base=tuple(D[n][:n]), weights=tuple(W[:n]), bary=tuple(bary))
