"""Shape factors φ and ψ (3.35) of the profile u_d*(η) at the onset of detrainment.

The profile is a finite sum of eigenmodes, so both integrals follow from the
closed-form Gram entries derived in :mod:`symbolic.bypass` (no quadrature).
"""

from dataclasses import dataclass

from slump.eigen.estimate import Estimate
from slump.symbolic import generated as gen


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


def shape_from_sums(ctx, h, S, ub, D1, D2):
    """φ and ψ as Estimates from Estimates of S, ū, D1, D2 (first-order propagation).

    Used with :meth:`series.transform.Transform.sums`, where D1 = W(2τ) and
    D2 = -W'(2τ) come from the Laplace domain instead of the Gram sums.
    """
    phi = gen.shape_phi(ctx, S.value, ub.value, h, D1.value)
    psi = gen.shape_psi(ctx, S.value, ub.value, h, D2.value)
    rel_ub = 2 * ub.error / abs(ub.value)
    e_phi = (abs(S.value) * S.error / (4 * h) + D1.error) / ub.value**2 + abs(phi) * rel_ub
    e_psi = (h ** ctx.mpf(1.5) * (2 * abs(ub.value) * S.error + 2 * abs(S.value) * ub.error
                                  + D2.error) / ub.value**2 + abs(psi) * rel_ub)
    return ShapeFactors(phi=Estimate(phi, e_phi), psi=Estimate(psi, e_psi))
