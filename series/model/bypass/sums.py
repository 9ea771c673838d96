"""Bypass stage: the modal series (3.22)-(3.27) and the first zero of γ* (t_d*).

Truncating after N modes leaves a tail bounded here from the asymptotics of the
modes: for large n, κ_n = (4/3) λ_n^{1/2} h^{3/4} is spaced by π (zeros of
J_{-1/3}) and |C_n| decays like λ_n^{-4} (|C'_n| like λ_n^{-2}); the decay exponent is
also measured on the last two computed modes and the slower of the two is used.
"""

from dataclasses import dataclass
from functools import lru_cache

from slump.eigen import pair as confluent
from slump.eigen.estimate import Estimate
from slump.symbolic import generated as gen

#: terms of the tail summed explicitly before the integral bound takes over.
_TAIL_TERMS = 2000
#: decay exponents of |C_n|, |λ_n C_n/8| and |C'_n| in λ_n.
DECAY = {"S": 4, "q": 3, "gamma": 2}


@dataclass(frozen=True)
class Series:
    """Modal sums of one bypass stage: h = h_e*, τ = t* - t_e*.

    With ``truncated=True`` the N-term sum *is* the quantity (the paper's
    shortcut): the tail is not part of its error.  With ``pair`` (a
    :class:`eigen.pair.PairContour`) modes 1 and 2 are summed in confluent form and
    ``modes`` holds n ≥ 3.
    """

    modes: object
    truncated: bool = False
    pair: object = None

    @property
    def ctx(self):
        return self.modes.ctx

    @property
    def h(self):
        return self.modes.h

    def weights(self, kind):
        """Coefficients of S (C_n), q (λ_n C_n/8) or γ (C'_n) in (3.22), (3.26), (3.27)."""
        m = self.modes
        if kind == "S":
            return m.C
        if kind == "q":
            return tuple(gen.q_weight(self.ctx, lam) * C for lam, C in zip(m.lam, m.C))
        if kind == "gamma":
            return m.Cprime
        raise ValueError(kind)

    def value(self, kind, tau, derivative=0):
        """Σ w_n (-λ_n)^d e^{-λ_n τ} for the first N modes (real part)."""
        total = sum(self._terms(kind, tau, derivative))
        if self.pair is not None:
            total += self.pair.sum(pair_numerator(self.pair, kind, derivative), tau)[0]
        return self.ctx.re(total)

    def _terms(self, kind, tau, derivative):
        ctx = self.ctx
        return [wn * (-lam) ** derivative * ctx.exp(-lam * tau)
                for lam, wn in zip(self.modes.lam, self.weights(kind))]

    def tail(self, kind, tau, derivative=0):
        """Bound on the modes n > N of ``value(kind, tau, derivative)``."""
        ctx = self.ctx
        if self.truncated:
            return ctx.mpf(0)
        m, w = self.modes, self.weights(kind)
        lam_n, w_n = ctx.re(m.lam[-1]), abs(w[-1])
        p = DECAY[kind] - derivative
        if m.N >= 2 and ctx.im(m.lam[-2]) == 0:
            measured = ctx.log(abs(w[-2]) / w_n) / ctx.log(lam_n / ctx.re(m.lam[-2]))
            p = min(p, measured - derivative)
        kappa = 4 * ctx.sqrt(lam_n) * m.h ** (ctx.mpf(3) / 4) / 3
        total, j = ctx.mpf(0), 1
        while True:
            lam_j = (3 * (kappa + j * ctx.pi) / 4) ** 2 / m.h ** (ctx.mpf(3) / 2)
            term = w_n * (lam_n / lam_j) ** p * ctx.exp(-lam_j * tau)
            total += term
            if term <= total * ctx.eps:
                return 2 * total
            if j >= _TAIL_TERMS:
                return 2 * (total + _remainder(ctx, term, kappa, j, p, lam_j, m.h, tau))
            j += 1

    def weight_errors(self, kind):
        """Absolute errors of the weights of ``kind`` from those of C_n, C'_n and λ_n."""
        m = self.modes
        if kind == "S":
            return m.C_error
        if kind == "q":
            return tuple((abs(lam) * eC + abs(C) * eL) / 8
                         for lam, C, eC, eL in zip(m.lam, m.C, m.C_error, m.lam_error))
        if kind == "gamma":
            return m.Cprime_error
        raise ValueError(kind)

    def estimate(self, kind, tau, derivative=0):
        """Truncated sum with its error: tail bound, weight errors, root errors and the
        error of the sum itself (:meth:`summed`)."""
        m, ctx = self.modes, self.ctx
        coeff_err = 0
        for lam, w, ew, el in zip(m.lam, self.weights(kind), self.weight_errors(kind),
                                  m.lam_error):
            decay = abs(ctx.exp(-lam * tau))
            lam_d = abs(lam) ** derivative
            # d/dλ of (-λ)^d e^{-λτ}: (d/|λ| + τ) |λ|^d e^{-Re λ τ}
            sens = (derivative / abs(lam) + tau) * lam_d * decay * abs(w)
            coeff_err += ew * lam_d * decay + sens * el
        summed = self.summed(kind, tau, derivative)
        return Estimate(summed.value,
                        self.tail(kind, tau, derivative) + coeff_err + summed.error)

    def summed(self, kind, tau, derivative=0):
        """:meth:`value` with the error of the sum itself (truncation and the weights'
        errors are the caller's)."""
        pair = None if self.pair is None else self.pair.sum(
            pair_numerator(self.pair, kind, derivative), tau)
        return self._summed(self._terms(kind, tau, derivative), pair)

    def _summed(self, terms, pair):
        """Σ terms (+ the pair sum ``pair`` = (value, error)) with its error: ε per term of
        the sum of the terms' magnitudes (which covers the cancellation between C_1, C_2
        ~ |S_f* - S_c|^{-1/2} near S_c), and the confluent pair's own error (quadrature,
        δ²)."""
        ctx = self.ctx
        total, magnitude, error = sum(terms), sum(abs(t) for t in terms), 0
        if pair is not None:
            total, magnitude, error = total + pair[0], magnitude + abs(pair[0]), pair[1]
        return Estimate(ctx.re(total), error + ctx.eps * (self.modes.N + 2) * magnitude)

    def profile(self, eta, tau):
        """u*(η, τ) from (3.23) (real part; the modes come in conjugate pairs)."""
        ctx, total = self.ctx, 0
        for lam, C in zip(self.modes.lam, self.modes.C):
            total += C * gen.f_mode(ctx, eta, lam, self.modes.h) * ctx.exp(-lam * tau)
        if self.pair is not None:
            total += self.pair.sum(confluent.profile_numerator(self.pair, eta), tau)[0]
        return ctx.re(total)

    def diagonal(self, tau, power):
        """Σ C_n² B_n λ_n^p e^{-2λ_n τ}: the diagonal Gram sums D1 (p = 0), D2 (p = 1)."""
        total = sum(self._diagonal_terms(tau, power))
        if self.pair is not None:
            total += self.pair.sum(_pair_diagonal(self.pair, power), 2 * tau)[0]
        return self.ctx.re(total)

    def diagonal_estimate(self, tau, power):
        """:meth:`diagonal` with the error of the sum itself, as :meth:`summed` gives it
        for the linear sums (the coefficients' errors are the caller's)."""
        pair = None if self.pair is None else self.pair.sum(
            _pair_diagonal(self.pair, power), 2 * tau)
        return self._summed(self._diagonal_terms(tau, power), pair)

    def _diagonal_terms(self, tau, power):
        ctx, m = self.ctx, self.modes
        return [C**2 * B * lam**power * ctx.exp(-2 * lam * tau)
                for lam, C, B in zip(m.lam, m.C, m.norm)]

    def pair_bound(self, tau, derivative=0):
        """Bound, valid for all τ' ≥ τ, on |d^k/dτ^k| of the confluent pair part of γ*."""
        if self.pair is None:
            return 0
        m0, m1 = self.pair.moments(pair_numerator(self.pair, "gamma", derivative))
        return self.pair.decay_bound(m0, m1, tau)

    def amplitudes(self, tau):
        """c_n = C_n e^{-λ_n τ}: the modal content of the profile at τ."""
        ctx = self.ctx
        return tuple(C * ctx.exp(-lam * tau) for lam, C in zip(self.modes.lam, self.modes.C))


@lru_cache(maxsize=64)
def pair_numerator(pair, kind, derivative):
    return confluent.numerator(kind, pair, derivative)


@lru_cache(maxsize=16)
def _pair_diagonal(pair, power):
    return confluent.diagonal_numerator(pair, power)


def _remainder(ctx, term, kappa, j, p, lam_j, h, tau):
    """Bound on the tail terms after the j-th: the factor (κ/π + j)^{-2p} gives an
    integral bound for p > 1/2; otherwise e^{-λτ} with spacing Δλ ≥ λ_{j+1} - λ_j
    gives a geometric one."""
    if p > ctx.mpf(1) / 2:
        return term * (kappa / ctx.pi + j) / (2 * p - 1)
    spacing = (3 * (kappa + (j + 1) * ctx.pi) / 4) ** 2 / h ** (ctx.mpf(3) / 2) - lam_j
    if spacing * tau <= 0:
        return ctx.inf
    return term / (1 - ctx.exp(-spacing * tau))
