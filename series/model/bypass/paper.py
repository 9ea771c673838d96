"""The shortcuts behind the paper's Table 2 (``variant="paper"``).

Evidence (see the README's reproduction section): with the exact first zero of
γ* the Table 2 entries t_d*, S_d*, q_d*, φ, ψ for S_f* = 3.8 and 4.6 are off in the
second or third digit.  The two-term estimate (3.30),
``t_d* ≈ t_e* + atan(-A/B)/β`` with C'_1 = A + iB the coefficient of λ_1 = α + iβ,
reproduces every printed t_d*; sampling S_d*, q_d* and u_d* (hence φ, ψ) with the
same two terms (3.29) — not the N = 8 of (3.23) — reproduces the printed S_d*, q_d*,
φ and ψ, whereas N = 3 or 8 does not (S_f* = 4.6: ψ = 3.43 with N ≥ 3, 3.29 printed,
3.291 with N = 2).
"""

from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate
from slump.series.model.bypass import onset as onset_search
from slump.series.model.bypass.sums import Series

#: modes used for the onset estimate and for sampling S_d*, q_d*, u_d*.
PAPER_MODES = 2


def two_term_onset(modes):
    """τ_d from (3.30): the first positive zero of the λ_1, λ_2 pair of (3.29)."""
    ctx = modes.ctx
    lam1, P1 = modes.lam[0], modes.Cprime[0]
    beta = ctx.im(lam1)
    if beta == 0:
        return None
    A, B = ctx.re(P1), ctx.im(P1)
    tau = ctx.atan(-A / B) / beta
    if tau <= 0:
        tau += ctx.pi / beta
    return tau


def paper_onset(evaluators, accuracy, regime):
    """The onset the paper used: (3.30) on the λ_1, λ_2 pair; no zero when λ_1 is real.

    ``evaluators`` is the bypass stage's :class:`~series.model.bypass.modal.Evaluators`; the error
    of
    τ_d is one rounding at the ``accuracy.dps`` digits asked for; ``regime`` its name.
    """
    ctx = evaluators.ctx
    with ctx.workdps(accuracy.working_dps):
        s = Series(evaluators.modes(PAPER_MODES), truncated=True)
        tau = two_term_onset(s.modes)
        if tau is None:
            if regime == "underdamped":
                raise CheckFailed("the two-term shortcut (3.29)-(3.30) needs λ_1, λ_2 to be the "
                                  "oscillating pair; at this S_f* real modes lie below it "
                                  "(use variant='exact')")
            return onset_search.Onset(None, 0, PAPER_MODES)
        if tau <= 0:
            raise CheckFailed("(3.30) gives no positive onset time")
        err = abs(tau) * ctx.mpf(10) ** -accuracy.dps
        return onset_search.Onset(Estimate(tau, err), 0, PAPER_MODES)
