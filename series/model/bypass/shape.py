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


def shape_estimates(series, tau):
    """φ and ψ of ``series`` at ``tau`` as Estimates carrying the errors of the sums
    S, ū, D1, D2 themselves (:meth:`Series.summed`, :meth:`Series.diagonal_estimate`),
    propagated by :func:`shape_from_sums`; truncation and the coefficients' errors are
    the caller's."""
    h = series.modes.h
    S, q = series.summed("S", tau), series.summed("q", tau)
    ub = Estimate(q.value / h, q.error / h)
    return shape_from_sums(series.ctx, h, S, ub, series.diagonal_estimate(tau, 0),
                           series.diagonal_estimate(tau, 1))


def shape_rates(series, tau):
    """dφ/dτ and dψ/dτ of the bypass profile of ``series`` at ``tau``
    (:func:`symbolic.generated.shape_phi_rate`, ``shape_psi_rate``), from the same sums
    differentiated term by term: S' and ū' from the series, D1' = -2 D2 and
    D2' = -2 Σ c_n² λ_n² B_n (each c_n² decays like e^{-2λ_n τ})."""
    ctx, h = series.ctx, series.modes.h
    S, dS = series.value("S", tau), series.value("S", tau, derivative=1)
    ub, dub = series.value("q", tau) / h, series.value("q", tau, derivative=1) / h
    D1, D2 = series.diagonal(tau, 0), series.diagonal(tau, 1)
    dD1, dD2 = -2 * D2, -2 * series.diagonal(tau, 2)
    return ShapeFactors(phi=gen.shape_phi_rate(ctx, S, ub, h, D1, dS, dub, dD1),
                        psi=gen.shape_psi_rate(ctx, S, ub, h, D2, dS, dub, dD2))


def shape_from_sums(ctx, h, S, ub, D1, D2):
    """φ and ψ as Estimates from Estimates of S, ū, D1, D2 (first-order propagation).

    Used with :meth:`series.model.bypass.transform.Transform.sums`, where D1 = W(2τ) and
    D2 = -W'(2τ) come from the Laplace domain instead of the Gram sums.
    """
    phi = gen.shape_phi(ctx, S.value, ub.value, h, D1.value)
    psi = gen.shape_psi(ctx, S.value, ub.value, h, D2.value)
    rel_ub = 2 * ub.error / abs(ub.value)
    e_phi = (abs(S.value) * S.error / (4 * h) + D1.error) / ub.value**2 + abs(phi) * rel_ub
    e_psi = (h ** ctx.mpf(1.5) * (2 * abs(ub.value) * S.error + 2 * abs(S.value) * ub.error
                                  + D2.error) / ub.value**2 + abs(psi) * rel_ub)
    return ShapeFactors(phi=Estimate(phi, e_phi), psi=Estimate(psi, e_psi))
