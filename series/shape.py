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


def shape_factors(modes, amplitudes):
    """φ and ψ of u = Σ c_n f_n with ``amplitudes`` c_n (h cancels in both)."""
    h, ctx = modes.h, modes.ctx
    S = ctx.re(sum(amplitudes))
    ub = ctx.re(sum(c * gen.q_weight(ctx, lam) for c, lam in zip(amplitudes, modes.lam))) / h
    D1 = ctx.re(sum(c**2 * B for c, B in zip(amplitudes, modes.norm)))
    D2 = ctx.re(sum(c**2 * lam * B for c, lam, B in zip(amplitudes, modes.lam, modes.norm)))
    return ShapeFactors(phi=gen.shape_phi(ctx, S, ub, h, D1), psi=gen.shape_psi(ctx, S, ub, h, D2))
