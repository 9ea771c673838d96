"""Bypass-series coefficients C_n and C'_n by biorthogonal projection.

The modes (1, f_n) are orthogonal for the bilinear form
``B((S,u),(T,v)) = -ST/(8h) + ∫_0^1 uv dη`` (derived in :mod:`symbolic.bypass`), so
the initial state (3.21) projects as ``C_n = B((1,u_0), φ_n)/B(φ_n, φ_n)``.  Both
integrals have closed forms (Green's identity: the Lommel-type integrals of the
Bessel modes), giving ``C_n = (16/5) h^{5/2} F_{2/3}(-aλ_n)/(λ_n E'(λ_n))``, evaluated in
the form exact at a root (``C_coef_root``) that stays accurate for high modes; the
basal shear-rate coefficients are ``C'_n = C_n (h^{1/2} + λ_n²/(8h^{1/2}))``, which
equals (3.28) at a root.  Quadrature is kept for the tests only.

Errors: the coefficients are recomputed at a second precision with h_e* read again
from S_f* there (``check_h``): the values of the root's own check (the same 0F1 values,
:func:`eigen.kfunc.float_root_check`, at ``dps + 2·GUARD`` digits on the mpmath path, at
``CHECK_DPS`` on the float64 path).  Both add the propagated root error (|dC/dλ| times
the root's error).  C_n, C'_n and B(φ_n, φ_n) share their 0F1 values
(:func:`symbolic.generated.mode_terms`).
"""

from dataclasses import dataclass, replace

from slump.symbolic import generated as gen

from .accuracy import GLOBAL, GUARD, hand_over, private_context
from .float64 import FLOAT64
from .kfunc import float_root_check
from .roots import CHECK_DPS


@dataclass(frozen=True)
class Modes:
    """Roots and projected coefficients of the first N bypass modes.

    ``lam``, ``C``, ``Cprime`` and ``norm`` (= B(φ_n, φ_n)) are tuples of numbers of
    context ``ctx``; ``C_error`` and ``Cprime_error`` are absolute error estimates.
    """

    h: object
    lam: tuple
    lam_error: tuple
    C: tuple
    C_error: tuple
    Cprime: tuple
    Cprime_error: tuple
    norm: tuple
    ctx: object = None

    @property
    def N(self):
        return len(self.lam)

    def first(self, n):
        """The first ``n`` modes."""
        return replace(self, **{k: v[:n] for k, v in self.__dict__.items()
                                if isinstance(v, tuple)})


def coefficients(ctx, lam, h):
    """(C_n, C'_n) at a root λ_n in context ``ctx``."""
    return gen.mode_terms(ctx, lam, h)[:2]


#: relative step of the difference quotient dC/dλ in doubles: rounding then costs about
#: ε/1e-9 ~ 2e-7 of the derivative, and accepted float64 roots lie farther apart (their
#: error, which grows as the pair closes, stays below 1e-9 |λ|).
FLOAT64_STEP = 1e-9


def _checked(ctx, check, root, h, dps, check_h):
    """Coefficients of one root with errors from a second evaluation (at ``dps`` digits
    with h_e* ``check_h`` read again from S_f* at a second precision, so the rounding of h
    counts: the values of the root's own check, :func:`eigen.kfunc.float_root_check`) and
    from λ's error: |dC/dλ| by a difference (in the mpmath context ``check`` over a step
    of half its digits; in doubles on the float64 path)."""
    C, P, B = gen.mode_terms(ctx, root.value, h)
    with check.workdps(dps):
        lam, hm = check.convert(root.value), check.convert(check_h)
        Cx, Px = (check.convert(v) for v in float_root_check(root.value, check_h, dps)[3:])
        error = check.convert(root.error)
        if ctx is FLOAT64:
            step = max(root.error, abs(root.value) * FLOAT64_STEP)
            rates = _rates(FLOAT64, root.value, h, step, (C, P))
        else:
            step = max(error, abs(lam) * check.mpf(10) ** (-dps // 2))
            rates = _rates(check, lam, hm, step, (Cx, Px))
        errs = (abs(C - Cx) + rates[0] * error, abs(P - Px) + rates[1] * error)
    return C, P, B, tuple(ctx.mpf(e) for e in errs)


def _rates(fd, lam, h, step, at_lam):
    """|dC/dλ|, |dC'/dλ| by a difference in context ``fd`` over ``step`` (at least λ's
    error: a secant over the error where the derivative varies on that scale), from the
    values ``at_lam`` at λ."""
    moved = coefficients(fd, lam + step, h)
    return tuple(abs(m - v) / step for m, v in zip(moved, at_lam))


def project(rootset, *, ctx=None):
    """Project the initial state (3.21) on the modes of ``rootset`` (an eigen.RootSet, or
    a continuation PathPoint).

    Computed in the context of the roots: float64, a private context of the caller's
    (or ``ctx``), or — for roots handed over in the global context — a new private
    context at ``rootset.dps`` digits, the results handed over in the global one.
    """
    rctx, dps = rootset.ctx, rootset.dps
    if rctx is FLOAT64:
        return _project(rootset, FLOAT64, private_context(CHECK_DPS), CHECK_DPS)
    if ctx is None and rctx is GLOBAL:
        work = private_context(dps)
        return hand_over(_project(hand_over(rootset, work), work, work, dps + 2 * GUARD),
                         GLOBAL)
    work = rctx if ctx is None else ctx
    return _project(hand_over(rootset, work), work, work, dps + 2 * GUARD)


def _project(rootset, ctx, check, second):
    rows = []
    check_h = getattr(rootset, "check_h", None)
    check_h = rootset.h if check_h is None else check_h
    for root in rootset.roots:
        with ctx.workdps(rootset.dps + GUARD):
            rows.append(_checked(ctx, check, root, rootset.h, second, check_h))
    C, P, B, errs = zip(*rows)
    return Modes(h=rootset.h, lam=tuple(r.value for r in rootset.roots),
                 lam_error=tuple(r.error for r in rootset.roots), C=C,
                 C_error=tuple(e[0] for e in errs), Cprime=P,
                 Cprime_error=tuple(e[1] for e in errs), norm=B, ctx=ctx)
