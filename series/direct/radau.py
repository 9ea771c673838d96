"""Radau IIA collocation methods with s stages (order 2s - 1), their coefficients at any
precision, and the transformation that splits the Newton matrix into s/2 small systems.

Radau IIA (Hairer & Wanner 1996, *Solving Ordinary Differential Equations II*, §IV.5, §IV.8)
is the collocation method at the zeros c_1 < ... < c_s = 1 of P*_s - P*_{s-1} (shifted Legendre
polynomials): A_ij = ∫_0^{c_i} ℓ_j.  It is L-stable and stiffly accurate (the step's end is
its last stage), so an index-2 constraint imposed at every stage holds at every step's end;
for index-2 DAEs the differential variables keep order 2s - 1 (ibid. §VII.4).

The Newton matrix I ⊗ M/h·A^{-1} - I ⊗ J is block-diagonalised by the eigenvectors T of
A^{-1} = T Λ T^{-1}: one real system (λ_0/h M - J) per real eigenvalue (one, for odd s) and
one complex system per conjugate pair (ibid. §IV.8).  The error estimate is Hairer's
embedded one of order s: with γ = 1/λ_0,

    err = (λ_0/h M - J)^{-1} (f(y_0) + M Σ_j e_j Z_j / (γ h)),
    e_j = Σ_i (b̂_i - b_i) (A^{-1})_ij,  b̂ from γ δ_{k1} + Σ_i b̂_i c_i^{k-1} = 1/k (k ≤ s),

which uses the real factorisation already made.  Coefficients are computed in a private
mpmath context at ``dps`` digits; A^{-1} is kept at that precision for the residuals of the
multiple-precision path, the rest in doubles for the solves.
"""

from dataclasses import dataclass, field
from functools import lru_cache
from math import comb

import numpy as np
from slump.eigen.accuracy import private_context
from slump.eigen.errors import InputError

#: the stage numbers offered (odd: one real eigenvalue of A^{-1} for the error estimate).
STAGES = (3, 5, 7, 9)


@dataclass(frozen=True)
class RadauTableau:
    """Coefficients of the s-stage Radau IIA method.

    ``c`` the nodes (floats); ``ainv`` A^{-1} as mpf tuples at ``dps`` digits;
    ``T``, ``Tinv`` the complex eigenvector matrices (float); ``blocks`` the eigenvalues of
    A^{-1} solved for, one per real eigenvalue and per conjugate pair, each with the
    index of its column in T (a pair's partner is the next column); ``gamma`` 1/λ_0 and
    ``e`` the error weights (``e_exact`` at ``dps`` digits).
    """

    stages: int
    dps: int
    c: np.ndarray = field(repr=False)
    ainv: tuple = field(repr=False)
    T: np.ndarray = field(repr=False)
    Tinv: np.ndarray = field(repr=False)
    blocks: tuple = field(repr=False)
    gamma: float = field(repr=False)
    e: np.ndarray = field(repr=False)
    e_exact: tuple = field(repr=False)

    @property
    def order(self):
        return 2 * self.stages - 1

    def ainv_float(self):
        return np.array([[float(v) for v in row] for row in self.ainv])


def _shifted_legendre(ctx, k):
    """Coefficients (constant first) of P*_k(c) = P_k(2c - 1), exact integers."""
    return [ctx.mpf((-1) ** (k + j) * comb(k, j) * comb(k + j, j)) for j in range(k + 1)]


def _nodes(ctx, s):
    """The zeros of P*_s - P*_{s-1} in (0, 1], increasing (c_s = 1)."""
    hi, lo = _shifted_legendre(ctx, s), _shifted_legendre(ctx, s - 1) + [ctx.mpf(0)]
    coeffs = [a - b for a, b in zip(hi, lo, strict=True)]
    roots = ctx.polyroots(coeffs[::-1], maxsteps=400, extraprec=4 * ctx.prec)
    return sorted(ctx.re(r) for r in roots)


def _collocation_matrix(ctx, c):
    """A_ij = ∫_0^{c_i} ℓ_j(τ) dτ for the Lagrange basis on the nodes."""
    s = len(c)
    A = ctx.matrix(s, s)
    for j in range(s):
        poly = [ctx.mpf(1)]  # coefficients, constant first
        for k in range(s):
            if k != j:
                poly = [(poly[i - 1] if i else 0) - c[k] * (poly[i] if i < len(poly) else 0)
                        for i in range(len(poly) + 1)]
                poly = [p / (c[j] - c[k]) for p in poly]
        for i in range(s):
            A[i, j] = ctx.fsum(p * c[i] ** (k + 1) / (k + 1) for k, p in enumerate(poly))
    return A


def _eigenbasis(ctx, ainv):
    """Representative eigenvalues of A^{-1} (real, or Im > 0 of each pair) and the matrix T
    with conjugate columns for the pairs."""
    values, vectors = ctx.eig(ainv)
    s = ainv.rows
    cols, blocks = [], []
    for k in sorted(range(s), key=lambda k: float(ctx.re(values[k]))):
        lam, vec = values[k], [vectors[i, k] for i in range(s)]
        if abs(ctx.im(lam)) <= ctx.eps ** 0.5 * abs(lam):
            blocks.append((ctx.re(lam), len(cols)))
            cols.append([ctx.re(v) for v in vec])
        elif ctx.im(lam) > 0:
            blocks.append((lam, len(cols)))
            cols += [vec, [ctx.conj(v) for v in vec]]
    T = ctx.matrix(s, s)
    for k, col in enumerate(cols):
        for i in range(s):
            T[i, k] = col[i]
    return blocks, T


def _error_weights(ctx, c, A, ainv, gamma):
    """e_j of the embedded estimate of order s."""
    s = len(c)
    V = ctx.matrix([[c[i] ** (k - 1) for i in range(s)] for k in range(1, s + 1)])
    r = ctx.matrix([ctx.mpf(1) / k - (gamma if k == 1 else 0) for k in range(1, s + 1)])
    bhat = ctx.lu_solve(V, r)
    return [ctx.fsum((bhat[i] - A[s - 1, i]) * ainv[i, j] for i in range(s)) for j in range(s)]


@lru_cache(maxsize=16)
def radau_tableau(stages, dps=40):
    """The :class:`RadauTableau` of ``stages`` stages at ``dps`` digits (cached)."""
    if stages not in STAGES:
        raise InputError(f"Radau IIA stages must be one of {STAGES}, got {stages!r}")
    ctx = private_context(dps)
    c = _nodes(ctx, stages)
    A = _collocation_matrix(ctx, c)
    ainv = A**-1
    blocks, T = _eigenbasis(ctx, ainv)
    real = [lam for lam, _ in blocks if not hasattr(lam, "imag") or lam.imag == 0]
    gamma = 1 / ctx.re(real[0])
    e = _error_weights(ctx, c, A, ainv, gamma)
    blocks = tuple((float(ctx.re(lam)) if lam in real else complex(lam), col)
                   for lam, col in blocks)
    Tinv = T**-1
    to_complex = lambda M: np.array([[complex(M[i, j]) for j in range(stages)]  # noqa: E731
                                     for i in range(stages)])
    return RadauTableau(
        stages=stages, dps=dps, c=np.array([float(v) for v in c]),
        ainv=tuple(tuple(ctx.re(ainv[i, j]) for j in range(stages)) for i in range(stages)),
        T=to_complex(T), Tinv=to_complex(Tinv), blocks=blocks, gamma=float(gamma),
        e=np.array([float(v) for v in e]), e_exact=tuple(e))
