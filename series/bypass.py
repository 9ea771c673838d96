"""Bypass stage: the modal series (3.22)-(3.27) and the first zero of γ* (t_d*).

Truncating after N modes leaves a tail bounded here from the asymptotics of the
modes: for large n, κ_n = (4/3) λ_n^{1/2} h^{3/4} is spaced by π (zeros of
J_{-1/3}) and |C_n| decays like λ_n^{-4} (|C'_n| like λ_n^{-2}); the decay exponent is
also measured on the last two computed modes and the slower of the two is used.
"""

from dataclasses import dataclass

import mpmath

from symbolic import generated as gen

from .estimate import Estimate

#: decay exponents of |C_n|, |λ_n C_n/8| and |C'_n| in λ_n.
DECAY = {"S": 4, "q": 3, "gamma": 2}


@dataclass(frozen=True)
class Series:
    """Modal sums of one bypass stage: h = h_e*, τ = t* - t_e*.

    With ``truncated=True`` the N-term sum *is* the quantity (the paper's
    shortcut): the tail is not part of its error.
    """

    modes: object
    truncated: bool = False

    def weights(self, kind):
        """Coefficients of S (C_n), q (λ_n C_n/8) or γ (C'_n) in (3.22), (3.26), (3.27)."""
        m = self.modes
        if kind == "S":
            return m.C
        if kind == "q":
            return tuple(gen.q_weight(mpmath.mp, lam) * C for lam, C in zip(m.lam, m.C))
        if kind == "gamma":
            return m.Cprime
        raise ValueError(kind)

    def value(self, kind, tau, derivative=0):
        """Σ w_n (-λ_n)^d e^{-λ_n τ} for the first N modes (real part)."""
        total = mpmath.mpf(0)
        for lam, wn in zip(self.modes.lam, self.weights(kind)):
            total += wn * (-lam) ** derivative * mpmath.exp(-lam * tau)
        return mpmath.re(total)

    def tail(self, kind, tau, derivative=0):
        """Bound on the modes n > N of ``value(kind, tau, derivative)``."""
        if self.truncated:
            return mpmath.mpf(0)
        m, w = self.modes, self.weights(kind)
        lam_n, w_n = mpmath.re(m.lam[-1]), abs(w[-1])
        p = DECAY[kind] - derivative
        if m.N >= 2 and mpmath.im(m.lam[-2]) == 0:
            measured = mpmath.log(abs(w[-2]) / w_n) / mpmath.log(lam_n / mpmath.re(m.lam[-2]))
            p = min(p, measured - derivative)
        h34 = m.h ** (mpmath.mpf(3) / 4)
        kappa = 4 * mpmath.sqrt(lam_n) * h34 / 3
        total, j = mpmath.mpf(0), 1
        while True:
            lam_j = (3 * (kappa + j * mpmath.pi) / 4) ** 2 / m.h ** (mpmath.mpf(3) / 2)
            term = w_n * (lam_n / lam_j) ** p * mpmath.exp(-lam_j * tau)
            total += term
            if term < total * mpmath.eps or j > 10**6:
                return 2 * total
            j += 1

    def estimate(self, kind, tau, derivative=0):
        """Truncated sum with its error: tail bound plus the coefficients' errors."""
        m = self.modes
        errs = m.C_error if kind != "gamma" else m.Cprime_error
        coeff_err = sum(e * abs(mpmath.exp(-lam * tau)) * abs(lam) ** derivative
                        for lam, e in zip(m.lam, errs))
        if kind == "q":
            coeff_err *= max(abs(lam) for lam in m.lam) / 8
        return Estimate(self.value(kind, tau, derivative),
                        self.tail(kind, tau, derivative) + coeff_err)

    def profile(self, eta, tau):
        """u*(η, τ) from (3.23) (real part; the modes come in conjugate pairs)."""
        total = mpmath.mpf(0)
        for lam, C in zip(self.modes.lam, self.modes.C):
            total += C * gen.f_mode(mpmath.mp, eta, lam, self.modes.h) * mpmath.exp(-lam * tau)
        return mpmath.re(total)

    def amplitudes(self, tau):
        """c_n = C_n e^{-λ_n τ}: the modal content of the profile at τ."""
        return tuple(C * mpmath.exp(-lam * tau) for lam, C in zip(self.modes.lam, self.modes.C))
