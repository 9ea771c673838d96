"""Shape factors φ and ψ (3.35) of the profile u_d*(η) at the onset of detrainment.

The profile is a finite sum of eigenmodes, so both integrals follow from the
closed-form Gram entries derived in :mod:`symbolic.bypass` (no quadrature).
"""

from dataclasses import dataclass

from symbolic import generated as gen


@dataclass(frozen=True)
class ShapeFactors:
    """φ (Boussinesq coefficient) and ψ (dissipation factor) of one profile."""

    phi: object
    psi: object


def shape_factors(series, tau):
    """φ and ψ of the bypass profile u*(η, τ) of ``series`` (h cancels in both).

    S = Σ c_n and ū = Σ c_n λ_n/(8h) are the series' own sums; the diagonal Gram
    sums D1 = Σ c_n² B_n and D2 = Σ c_n² λ_n B_n come from :meth:`Series.diagonal`
    (which also covers a confluent pair).
    """
    ctx, h = series.ctx, series.modes.h
    S = series.value("S", tau)
    ub = series.value("q", tau) / h
    D1, D2 = series.diagonal(tau, 0), series.diagonal(tau, 1)
    return ShapeFactors(phi=gen.shape_phi(ctx, S, ub, h, D1), psi=gen.shape_psi(ctx, S, ub, h, D2))
