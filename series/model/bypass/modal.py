"""What evaluates the bypass stage (3.22)-(3.28) at a time τ = t* - t_e*: truncated modal
series built from the roots of K(λ) = 0, or the Laplace-domain inversion.

Roots come from one growing set per precision, projected once per set (C_n, C'_n); near
critical damping λ_1, λ_2 are replaced by their confluent form (:mod:`slump.eigen.pair`).
Every number is moved into the avalanche's private context before it is summed, so
the sums run at the precision that context is set to, never the global one.  A series
with n modes takes the first n of its precision's set.
"""

from slump.eigen import find_roots
from slump.eigen.accuracy import hand_over
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.inputs import read_real
from slump.eigen.pair import build_pair
from slump.eigen.projection import project
from slump.series.model.bypass.sums import Series
from slump.series.model.bypass.transform import Transform

MODES_START, MODES_MAX = 8, 256
#: roots found beyond the first request at a precision (φ, ψ check with four more modes;
#: none in confluent form, where t_d* is late and the first request suffices).
ROOTS_AHEAD = 4
#: largest modal series the mpmath path sums (roots cost ~N dps² each); where more
#: modes would be needed the Laplace-domain inversion (series.model.bypass.transform) is used.
MODES_MAX_MPMATH = 64
KINDS = ("S", "q", "gamma")


class Evaluators:
    """Root sets, modal series and the Laplace inversion of one bypass stage.

    ``sf`` is the exact S_f* (an :class:`eigen.inputs.ExactReal` or any input it reads):
    the roots and the confluent pair read it at the digits they work at.  ``entrainment``
    is the stage that gives h_e*, ``regime`` the :class:`series.model.regime.Regime`, ``ran`` the
    record of stages run.
    """

    def __init__(self, sf, entrainment, accuracy, ctx, regime, ran):
        self.exact = read_real(sf, "S_f*")
        self.entrainment, self.accuracy, self.ctx = entrainment, accuracy, ctx
        self.regime, self._ran = regime, ran
        self._rootsets, self._projections, self._pairs = {}, {}, {}

    def _moved(self, obj):
        """``obj`` (modes or a pair contour) with its numbers taken exactly into the
        private context (nothing to move on the float64 backend)."""
        return obj if self.float64 else hand_over(obj, self.ctx)

    def _mark(self, stage):
        if stage not in self._ran:
            self._ran.append(stage)

    @property
    def float64(self):
        return self.accuracy.backend == "float64"

    def tol(self):
        """Absolute tolerance for series tails and the like on this backend."""
        if self.float64:
            return self.ctx.mpf(self.accuracy.rtol) * 1e-3
        return self.ctx.mpf(10) ** -self.accuracy.working_dps

    def rootset(self, n, dps=None):
        """At least the first ``n`` roots at ``dps`` digits (in confluent form λ_3 .. and
        the pair's disc): one growing set per precision.  A set is found with
        :data:`ROOTS_AHEAD` roots more than first asked for (outside confluent form; the
        truncation check of φ, ψ takes four more modes) and replaced by a larger one
        only when more are needed; callers take the first ``n`` (a root and its C_n do
        not depend on how many others were found)."""
        dps = dps or self.accuracy.working_dps
        rs = self._rootsets.get(dps)
        if rs is None or _size(rs) < n:
            self._mark("roots")
            size = n if self.regime.confluent else n + ROOTS_AHEAD
            if self.float64:
                rs = find_roots(self.exact, size, path="float64")
            else:
                rs = find_roots(self.exact, size, dps=dps, exclude_pair=self.regime.confluent)
            self._rootsets[dps] = rs
        return rs

    def modes(self, n, dps=None):
        """Projected modes (C_n, C'_n) of the first ``n`` roots, in the private context
        (n ≥ 3 in confluent form)."""
        rs = self.rootset(n, dps)
        self._mark("projection")
        if id(rs) not in self._projections:
            self._projections[id(rs)] = self._moved(project(rs))
        return self._projections[id(rs)].first(n - 2 if rs.pair else n)

    def _pair(self, dps):
        if dps not in self._pairs:
            rs = self.rootset(MODES_START, dps)
            pair = build_pair(rs.pair, self.exact, dps - self.accuracy.guard)
            self._pairs[dps] = self._moved(pair)
        return self._pairs[dps]

    def series_of(self, n, dps=None):
        """The bypass series with ``n`` modes in all (the pair counting as two)."""
        dps = dps or self.accuracy.working_dps
        pair = self._pair(dps) if self.regime.confluent else None
        return Series(self.modes(n, dps), pair=pair)

    def series(self, tau, tol, dps=None, best_effort=False, max_modes=MODES_MAX):
        """A truncated bypass series whose tails at ``tau`` (≥ 0) are below ``tol``.

        With ``best_effort`` the ``max_modes`` series is returned when no smaller one meets
        ``tol`` (its estimates then carry the larger tail); otherwise CheckFailed.
        """
        if tau < 0:
            raise InputError(f"bypass time τ = t* - t_e* must be ≥ 0, got {self.ctx.nstr(tau, 5)}")
        n = MODES_START
        while n <= max_modes:
            s = self.series_of(n, dps)
            if all(s.tail(kind, tau) <= tol for kind in KINDS):
                return s
            n *= 2
        if best_effort:
            return s
        raise CheckFailed(f"the bypass series needs more than {max_modes} modes at "
                          f"τ = {self.ctx.nstr(tau, 5)}; ask for a later time or fewer digits")

    def at(self, tau, tol, dps=None, best_effort=False):
        """What evaluates the bypass stage at ``tau``: the modal series when at most
        MODES_MAX_MPMATH modes (MODES_MAX on the float64 backend) meet ``tol``, otherwise
        the Laplace-domain inversion (:class:`series.model.bypass.transform.Transform`)."""
        if self.float64:
            return self.series(tau, tol, dps, best_effort)
        if not self._largest_set_fails(tau, tol, dps):
            try:
                return self.series(tau, tol, dps, max_modes=MODES_MAX_MPMATH)
            except CheckFailed:
                pass
        return self.transform(dps)

    def _largest_set_fails(self, tau, tol, dps):
        """True when the MODES_MAX_MPMATH-mode series at ``dps``, computed already, has a
        tail above ``tol`` at ``tau``: no smaller series can serve (a shortcut only)."""
        dps = dps or self.accuracy.working_dps
        rs = self._rootsets.get(dps)
        if rs is None or _size(rs) < MODES_MAX_MPMATH:
            return False
        s = self.series_of(MODES_MAX_MPMATH, dps)
        return any(s.tail(kind, tau) > tol for kind in KINDS)

    def transform(self, dps=None):
        """The Laplace-domain inversion at ``dps`` (default working) digits."""
        self._mark("laplace-inversion")
        digits = dps or self.accuracy.working_dps
        with self.ctx.workdps(digits):
            return Transform(+self.entrainment.he.value, digits, self.ctx)


def _size(rootset):
    """Number of roots a set holds (the unresolved pair counting as two)."""
    return len(rootset.roots) + (2 if rootset.pair is not None else 0)


def modes_used(evaluator):
    """Modes summed by a bypass evaluator (None for the Laplace-domain inversion)."""
    return None if isinstance(evaluator, Transform) else evaluator.modes.N
