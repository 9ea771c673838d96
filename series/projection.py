"""Bypass-series coefficients C_n and C'_n by biorthogonal projection.

The modes (1, f_n) are orthogonal for the bilinear form
``B((S,u),(T,v)) = -ST/(8h) + ∫_0^1 uv dη`` (derived in :mod:`symbolic.bypass`), so
the initial state (3.21) projects as ``C_n = B((1,u_0), φ_n)/B(φ_n, φ_n)``.  Both
integrals have closed forms (Green's identity: the Lommel-type integrals of the
Bessel modes), giving ``C_n = (16/5) h^{5/2} F_{2/3}(-aλ_n)/(λ_n E'(λ_n))``; the
basal shear-rate coefficients are ``C'_n = C_n (h^{1/2} + λ_n²/(8h^{1/2}))``, which
equals (3.28) at a root.  Quadrature is kept for the tests only.
"""

from dataclasses import dataclass

import mpmath

from symbolic import generated as gen

GUARD = 10


@dataclass(frozen=True)
class Modes:
    """Roots and projected coefficients of the first N bypass modes.

    ``lam``, ``C``, ``Cprime`` and ``norm`` (= B(φ_n, φ_n)) are tuples of mpmath
    numbers; ``C_error`` and ``Cprime_error`` are absolute error estimates from
    a second precision plus the propagated root error.
    """

    h: object
    lam: tuple
    lam_error: tuple
    C: tuple
    C_error: tuple
    Cprime: tuple
    Cprime_error: tuple
    norm: tuple

    @property
    def N(self):
        return len(self.lam)


def _coefficients(lam, h):
    ctx = mpmath.mp
    C = gen.C_coef(ctx, lam, h)
    return C, C * gen.Cprime_ratio(ctx, lam, h), gen.norm(ctx, lam, h)


def project(rootset):
    """Project the initial state (3.21) on the modes of ``rootset`` (an eigen.RootSet)."""
    dps = rootset.dps
    out = {k: [] for k in ("C", "Ce", "P", "Pe", "B")}
    for root in rootset.roots:
        with mpmath.workdps(dps + GUARD):
            C, P, B = _coefficients(root.value, rootset.h)
            # sensitivity to the root error through dC/dλ (numerical, step = error scale)
            step = max(root.error, abs(root.value) * mpmath.mpf(10) ** (-dps))
            C2, P2, _ = _coefficients(root.value + step, rootset.h)
        with mpmath.workdps(dps + 2 * GUARD):
            Cx, Px, _ = _coefficients(root.value, rootset.h)
        out["C"].append(C)
        out["Ce"].append(abs(C - Cx) + abs(C2 - C) * root.error / step)
        out["P"].append(P)
        out["Pe"].append(abs(P - Px) + abs(P2 - P) * root.error / step)
        out["B"].append(B)
    return Modes(h=rootset.h, lam=tuple(r.value for r in rootset.roots),
                 lam_error=tuple(r.error for r in rootset.roots),
                 C=tuple(out["C"]), C_error=tuple(out["Ce"]), Cprime=tuple(out["P"]),
                 Cprime_error=tuple(out["Pe"]), norm=tuple(out["B"]))
