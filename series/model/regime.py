"""Which avalanche a failure slope S_f* gives (paper §3.1, §3.2), decided on its exact digits.

S_f* ≤ 1: no avalanche ("none").  Otherwise the bypass operator has a complex pair of
eigenvalues λ_1,2 when S_f* > S_f,crit* = S_c ("underdamped": γ* has a first zero t_d*,
detrainment follows and the avalanche arrests) and only real ones when S_f* ≤ S_c
("overdamped": it relaxes for all time).  Both comparisons use every digit the user
gave (:class:`slump.eigen.inputs.ExactReal`), never a rounded S_f*: 1 + 1e-40 at 10 digits
is an avalanche, and the 62-digit truncation of S_c lies below S_c.

Within :data:`PAIR_WINDOW` of S_c the pair λ_1, λ_2 is summed in confluent form
(:mod:`series.pair`): there |λ_1 - λ_2| ≈ 2a|S_f* - S_c|^{1/2} < 0.25 and C_1, C_2
cancel to more than a digit.
"""

from functools import cached_property, lru_cache

from slump.eigen.critical import find_critical
from slump.eigen.errors import CheckFailed
from slump.eigen.inputs import ExactReal

#: |S_f* - S_c| up to which the pair is summed in confluent form.
PAIR_WINDOW = "1e-3"
#: S_f,crit* to 5 digits: only to decide whether S_c itself is needed.
SF_CRIT_APPROX = 1.4976
#: how far (in units of PAIR_WINDOW) from SF_CRIT_APPROX the exact S_c is consulted.
NEAR = 2
REGIMES = ("none", "overdamped", "underdamped")


@lru_cache(maxsize=8)
def critical_point(dps):
    """S_c and λ_c at ``dps`` digits (cached: it depends on nothing else)."""
    return find_critical(dps)


class Regime:
    """The regime of one exact S_f* and whether its pair is confluent (lazy: S_c is
    computed only for S_f* near it; ``ran`` gets "critical-point" when it is)."""

    def __init__(self, exact: ExactReal, accuracy, ran):
        self.exact, self.accuracy, self._ran = exact, accuracy, ran

    @cached_property
    def name(self):
        """"none", "overdamped" or "underdamped"."""
        if self.exact.compare(1) <= 0:
            return "none"
        if self.gap is not None:
            return "overdamped" if self.gap < 0 else "underdamped"
        return "overdamped" if float(self.exact) < SF_CRIT_APPROX else "underdamped"

    @property
    def near_critical(self):
        """Whether S_f* may lie within PAIR_WINDOW of S_c (a float64 look)."""
        return abs(float(self.exact) - SF_CRIT_APPROX) < NEAR * float(PAIR_WINDOW)

    @cached_property
    def gap(self):
        """S_f* - S_c with its sign certain (an mpf), or None far from S_c.

        S_c is computed at the check precision, then, while |S_f* - S_c| is below its
        error, with as many digits as S_f* was given (plus guard digits); CheckFailed
        when even those do not decide the side.
        """
        if self.exact.compare(1) <= 0 or not self.near_critical:
            return None
        acc = self.accuracy
        needed = max(acc.check_dps, (self.exact.digits or 0) + 2 * acc.guard)
        dps = acc.check_dps
        while True:
            if "critical-point" not in self._ran:
                self._ran.append("critical-point")
            cp = critical_point(dps)
            sf = self.exact.at(dps)
            gap = sf - cp.sf_crit  # in the exact value's own (wider) precision
            if abs(gap) > 2 * (cp.sf_error + abs(cp.sf_crit) * sf.context.mpf(10) ** -dps):
                return gap
            if dps >= needed:
                raise CheckFailed(f"S_f* = {self.exact} agrees with S_f,crit* to {dps} digits: "
                                  "its side of critical damping (the regime) is undecided")
            dps = min(needed, 2 * dps)

    @cached_property
    def confluent(self):
        """True when λ_1, λ_2 are summed in confluent form: |S_f* - S_c| ≤ PAIR_WINDOW.
        The float64 backend has no confluent form (CheckFailed there)."""
        if self.gap is None or abs(self.gap) > self.gap.context.mpf(PAIR_WINDOW):
            return False
        if self.accuracy.backend == "float64":
            raise CheckFailed("S_f* is within 1e-3 of critical damping, where the float64 "
                              "path has no confluent form; use the mpmath path")
        self._ran.append("confluent-pair")
        return True
