"""Vertex-centred finite volumes in s = η^{3/4} for the operator of (2.34) on the fixed layer.

With η = y/h the diffusion term of (2.34) becomes h^{-3/2} ∂_η(η^{1/2} ∂_η u) (paper (3.19)).
Every regular solution near the free surface η = 0 is a smooth function of η^{3/2} (the Bagnold
profile (3.2) is 1 - η^{3/2}, the eigenfunctions (3.24) are series in η^{3/2}); in s = η^{3/4}
that is a smooth *even* function of s, so a uniform grid in s keeps second order up to η = 0,
whereas a uniform grid in η does not.  In s:

    ∂_η(η^{1/2} ∂_η w) = (dη/ds)^{-1} ∂_s((3/4) s^{1/3} ∂_s w),   dη/ds = (4/3) s^{1/3},
    η ∂_η w = (3/4) s ∂_s w.

Nodes s_j = j/N (j = 0..N); node N is the base η = 1 where w = 0 (2.36), node 0 the free surface
with the zero-flux condition (2.35).  Control volumes are the η-images of [s_{j-1/2}, s_{j+1/2}].
The discrete Bagnold profile w = 1 - s^2 is reproduced exactly by the diffusion, advection and
basal-derivative stencils (checked in the tests).
"""

from dataclasses import dataclass

import numpy as np
from slump.eigen.errors import InputError


@dataclass(frozen=True)
class Grid:
    """Uniform grid of ``n`` intervals in s = η^{3/4} on [0, 1]; arrays refer to nodes 0..n-1.

    ``lap_lower/diag/upper`` are the tridiagonal coefficients of ∂_η(η^{1/2}∂_η ·) with w_n = 0;
    ``adv_lower/upper`` those of η ∂_η · (central differences); ``volume`` the η-measure of each
    control volume (quadrature weights of ∫_0^1 · dη); ``base_stencil`` the coefficients of
    (w_{n-2}, w_{n-1}) in ∂_η w(1) (second-order one-sided, w_n = 0).
    """

    n: int
    s: np.ndarray
    volume: np.ndarray
    lap_lower: np.ndarray
    lap_diag: np.ndarray
    lap_upper: np.ndarray
    adv_lower: np.ndarray
    adv_upper: np.ndarray
    base_stencil: tuple[float, float]

    @property
    def eta(self):
        """Node positions in η = y/h."""
        return self.s ** (4.0 / 3.0)

    def laplacian(self, w):
        """∂_η(η^{1/2} ∂_η w) at nodes 0..n-1 (w_n = 0), (3.19) without the h^{-3/2} factor."""
        out = self.lap_diag * w
        out[1:] += self.lap_lower[1:] * w[:-1]
        out[:-1] += self.lap_upper[:-1] * w[1:]
        return out

    def advection(self, w):
        """η ∂_η w at nodes 0..n-1 (w_n = 0)."""
        out = np.zeros_like(w)
        out[1:] += self.adv_lower[1:] * w[:-1]
        out[:-1] += self.adv_upper[:-1] * w[1:]
        return out

    def integral(self, w):
        """∫_0^1 w dη by the control-volume rule (second order for smooth even w(s))."""
        return float(self.volume @ w)

    def base_slope(self, w):
        """∂_η w at the base η = 1 (w_n = 0)."""
        a, b = self.base_stencil
        return a * w[-2] + b * w[-1]

    def tridiagonal(self, lower, diag, upper):
        """Dense matrix from three coefficient arrays laid out as in the attributes."""
        m = np.diag(diag)
        m[np.arange(1, self.n), np.arange(self.n - 1)] = lower[1:]
        m[np.arange(self.n - 1), np.arange(1, self.n)] = upper[:-1]
        return m

    def interpolate(self, w, eta):
        """w at arbitrary η in [0, 1] by cubic interpolation in s (fourth order, w_n = 0)."""
        full = np.append(w, 0.0)
        nodes = np.append(self.s, 1.0)
        s = np.clip(np.asarray(eta, dtype=float), 0.0, 1.0) ** 0.75
        j = np.clip(np.floor(s * self.n).astype(int) - 1, 0, self.n - 3)
        out = np.zeros_like(s)
        for k in range(4):
            basis = np.ones_like(s)
            for m in range(4):
                if m != k:
                    basis *= (s - nodes[j + m]) / (nodes[j + k] - nodes[j + m])
            out += basis * full[j + k]
        return out


def make_grid(n):
    """Grid with ``n`` intervals in s (n ≥ 4)."""
    if not isinstance(n, (int, np.integer)) or n < 4:
        raise InputError(f"grid needs an integer number of intervals >= 4, got {n!r}")
    n = int(n)
    ds = 1.0 / n
    s = np.arange(n) * ds
    faces = (np.arange(n) + 0.5) * ds
    volume = np.diff(np.concatenate(([0.0], faces ** (4.0 / 3.0))))
    flux = 0.75 * faces ** (1.0 / 3.0) / ds
    flux_left = np.concatenate(([0.0], flux[:-1]))
    lap_lower = flux_left / volume
    lap_upper = flux / volume
    lap_diag = -(flux + flux_left) / volume
    adv = 0.75 * s / (2.0 * ds)
    return Grid(
        n=n,
        s=s,
        volume=volume,
        lap_lower=lap_lower,
        lap_diag=lap_diag,
        lap_upper=lap_upper,
        adv_lower=-adv,
        adv_upper=adv.copy(),
        base_stencil=(0.75 / (2.0 * ds), -0.75 * 4.0 / (2.0 * ds)),
    )
