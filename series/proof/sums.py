"""The bypass series (3.22)-(3.27) in ball arithmetic, with proven tails.

A certified root set (:func:`slump.eigen.certify.certify_modes`) holds every root in
|λ| < R, with balls of C_n, C'_n and B_n.  The modes outside the circle are summed
without knowing where they are, from three facts:

1. *They are real and larger than R* (the one-negative-square argument of
   :mod:`slump.eigen.certify`, given a certified non-real root in the disc).
2. *Their coefficients are negative* when R² > 8h.  At a real root, f_n = f(·; λ_n)
   of (3.24) is real with ∫f_n dη = λ_n/(8h) (the root condition, ``root_residual``),
   so by Cauchy–Schwarz B_n = −1/(8h) + ∫f_n² ≥ λ_n²/(64h²) − 1/(8h) > 0 for λ_n² > 8h,
   and C_n = B((1, u_0), φ_n)/B_n = −(2/5)h^{3/2}/(λ_n B_n) < 0; hence also
   λ_nC_n/8 < 0 and C'_n = C_n(h^{1/2} + λ_n²/(8h^{1/2})) < 0.
3. *Their sums are known*: the series take their initial values (3.21) as τ → 0+,
   S*(0) = 1, q*(0) = (2/5)h^{5/2}, γ*(0) = h^{1/2}, and the terms of one sign converge
   monotonically, so for each weight w ∈ {C_n, λ_nC_n/8, C'_n} the exterior sum is
   Σ_ext w_n = X(0) − Σ_{|λ_n| < R} w_n =: −T_X, computed in balls.

So for every τ ≥ 0 the exterior part of d^k/dτ^k of X lies between 0 and
(−1)^{k+1} T_X sup_{λ ≥ R} λ^k e^{−λτ} (a one-sided enclosure).  For the diagonal Gram
sums of the shape factors (3.35), C_n²B_n λ_n^p = (2/5)h^{3/2}|C_n| λ_n^{p−1} ≥ 0, so
the exterior part of Σ C_n²B_n λ_n^p e^{−2λ_nτ} lies in [0, (2/5)h^{3/2} T_S R^{p−1} e^{−2Rτ}]
for p ∈ {0, 1}.  What is assumed, not computed: that the modal series is the bypass
solution for τ > 0 and tends to the initial state (3.21) as τ → 0+ (the completeness
of the modes, on which the paper's method (3.22)-(3.27) rests).
"""

from flint import acb, arb
from slump.eigen.arb import ARB, interval, to_arb
from slump.eigen.errors import CheckFailed
from slump.symbolic import generated as gen

KINDS = ("S", "q", "gamma")


def sup_power_exp(R, k, t):
    """sup over λ ≥ R of λ^k e^{−λt} (balls R > 0, t ≥ 0; infinite for k > 0 at t = 0)."""
    if k == 0:
        return (-R * t).exp()
    if not t > 0:
        return arb("inf")
    if R * t >= k:
        return R**k * (-R * t).exp()
    return (arb(k) / t) ** k * arb(-k).exp()


class BallSeries:
    """Modal sums of one bypass stage on a complete certified root set, as balls.

    ``roots`` is a :class:`~slump.eigen.certify.CertifiedRoots` whose every exterior root
    is proven real; the circle must satisfy R² > 8h (module docstring).  Balls are
    computed at the current flint precision (set by the caller).
    """

    def __init__(self, roots):
        if not roots.complete:
            raise CheckFailed("the root set is not proven complete inside its circle")
        if not roots.exterior_real:
            raise CheckFailed(f"the roots outside the circle are not proven real: {roots.reason}")
        self.h = roots.h
        self.R = to_arb(roots.radius)
        if not self.R**2 > 8 * self.h:
            raise CheckFailed("the circle is too small for the sign of the exterior "
                              "coefficients (R² ≤ 8h): use more roots")
        self.lam = [m.lam for m in roots.modes]
        self.C = [m.C for m in roots.modes]
        self.norm = [m.norm for m in roots.modes]
        self.weights = {"S": self.C,
                        "q": [gen.q_weight(ARB, lam) * C for lam, C in zip(self.lam, self.C)],
                        "gamma": [m.Cprime for m in roots.modes]}
        initial = {"S": arb(gen.initial_S(ARB, self.h)), "q": gen.initial_q(ARB, self.h),
                   "gamma": gen.initial_gamma(ARB, self.h)}
        self.excess = {}
        for kind in KINDS:
            excess = sum(self.weights[kind], acb(0)).real - initial[kind]
            if excess < 0:
                raise CheckFailed(f"the sum rule of {kind} fails: the certified modes sum to "
                                  f"less than its initial value ({excess})")
            self.excess[kind] = excess.abs_upper()

    def head(self, kind, tau, derivative=0):
        """Σ over the certified modes of w_n (−λ_n)^k e^{−λ_nτ} (real part), τ a ball."""
        total = acb(0)
        for lam, w in zip(self.lam, self.weights[kind]):
            total += w * (-lam) ** derivative * (-lam * tau).exp()
        return total.real

    def tail(self, kind, tau, derivative=0):
        """Enclosure of the exterior modes' part of d^k/dτ^k of ``kind`` on the ball τ."""
        bound = self.excess[kind] * sup_power_exp(self.R, derivative, tau.lower())
        return interval(-bound, 0) if derivative % 2 == 0 else interval(0, bound)

    def value(self, kind, tau, derivative=0):
        """d^k/dτ^k of S*, q* or γ* on the ball τ ≥ 0 (every mode, proven)."""
        return self.head(kind, tau, derivative) + self.tail(kind, tau, derivative)

    def diagonal(self, tau, power):
        """Σ C_n² B_n λ_n^p e^{−2λ_nτ} over every mode (p = 0: D1, p = 1: D2)."""
        total = acb(0)
        for lam, C, B in zip(self.lam, self.C, self.norm):
            total += C**2 * B * lam**power * (-2 * lam * tau).exp()
        scale = gen.initial_q(ARB, self.h) / self.h  # (2/5) h^{3/2} = −λ_n B((1, u_0), φ_n)
        bound = scale * self.excess["S"] * self.R ** (power - 1) * (-2 * self.R * tau.lower()).exp()
        return total.real + interval(0, bound)

    def shape(self, tau):
        """(φ, ψ) of (3.35) for the profile at the ball τ (:mod:`series.model.bypass.shape`)."""
        S = self.value("S", tau)
        ub = self.value("q", tau) / self.h
        return (gen.shape_phi(ARB, S, ub, self.h, self.diagonal(tau, 0)),
                gen.shape_psi(ARB, S, ub, self.h, self.diagonal(tau, 1)))
