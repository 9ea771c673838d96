"""The colliding pair λ_1, λ_2 in confluent form, for S_f* near critical damping.

As S_f* → S_c the roots λ_1, λ_2 merge and C_1, C_2 grow like (S_f* - S_c)^{-1/2}
with opposite signs, so the modal sum loses digits to cancellation and fails at
S_c itself.  Any pair sum is a residue sum: with a disc D holding exactly λ_1 and
λ_2 (:class:`eigen.roots.PairRegion`), c = (λ_1 + λ_2)/2 and δ² = ((λ_1 - λ_2)/2)²,

    Σ_{j=1,2} ν(λ_j)/E'(λ_j) e^{-λ_j T} = e^{-cT} [m_0 cosh(δT) - m_1 sinh(δT)/δ],
    m_k = (1/2πi) ∮_∂D (λ - c)^k ν(λ)/E(λ) dλ,

which is analytic in S_f* through S_c (at S_c, δ = 0, it is the Jordan-chain form
(m_0 - m_1 T) e^{-λ_c T}).  c and δ² are symmetric functions of the pair, taken from
the moments of E'/E; nothing needs the two roots separately.  ν is one of the
residue numerators of :mod:`symbolic.bypass` (C_n, C_n f_n(η), C_n² B_n) times the
weight of the quantity.  Integrals use the trapezoidal rule on ∂D, doubled until
converged; the difference from the rule on half the nodes is the error estimate.
"""

from dataclasses import dataclass

from slump.symbolic import generated as gen

from .accuracy import GLOBAL, GUARD, in_context
from .inputs import read_real
from .kfunc import KFunction
from .roots import pair_moments

#: how often :func:`build_pair` raises the digits for the cancellation in δ².
RAISES = 4


@dataclass(frozen=True)
class PairContour:
    """Nodes and weights of the pair disc, the pair's midpoint c and δ² with its error,
    numbers of context ``ctx`` (the sums below compute in it) carrying ``digits``
    digits; the residue numerators at the nodes are evaluated at those digits, so they
    do not depend on the precision of whoever asks first."""

    h: object
    centre: object
    delta2: object
    nodes: tuple
    weights: tuple
    ctx: object = None
    delta2_error: object = 0
    digits: int = 0

    def sum(self, numerator, T):
        """(pair sum of ν/E' e^{-λT}, error) for node values ``numerator`` of ν.

        The error adds the trapezoidal estimate (the rule on half the nodes), the
        rounding of the sum and the effect of δ²'s error, which near S_c (β = |δ²|^{1/2},
        βT ≈ π at t_d*) dominates.
        """
        m0, m1 = self.moments(numerator)
        full = self._combine(m0, m1, T, self.delta2)
        half = self._combine(*self.moments(numerator, 2), T, self.delta2)
        return full, (abs(full - half) + self._delta2_effect(m0, m1, T, full)
                      + abs(full) * self.ctx.eps)

    def _delta2_effect(self, m0, m1, T, full):
        """|∂(sum)/∂δ²| times δ²'s error, by a difference over a step that the working
        precision resolves (δ²'s error itself may lie below its last digit)."""
        if not self.delta2_error:
            return 0
        step = max(self.delta2_error, abs(self.delta2) * self.ctx.sqrt(self.ctx.eps))
        moved = self._combine(m0, m1, T, self.delta2 + step)
        return abs(moved - full) * (self.delta2_error / step)

    def moments(self, nu, stride=1):
        """m_0, m_1 of ν/E about the midpoint c (trapezoidal rule, every ``stride`` node)."""
        c, m0, m1 = self.centre, 0, 0
        for lam, w, v in zip(self.nodes[::stride], self.weights[::stride], nu[::stride]):
            m0 += stride * w * v
            m1 += stride * w * v * (lam - c)
        return m0, m1

    def decay_bound(self, m0, m1, tau):
        """Bound on |e^{-cτ'}(m_0 cosh δτ' - m_1 sinh(δτ')/δ)| for all τ' ≥ τ.

        Uses |cosh δτ| ≤ e^{|δ|τ} and |sinh(δτ)/δ| ≤ τ e^{|δ|τ}; the second bound's
        maximum over τ' ≥ τ sits at τ* = max(τ, 1/(c - |δ|)).
        """
        ctx = self.ctx
        rate = self.centre - ctx.sqrt(abs(self.delta2))
        peak = max(tau, 1 / rate)
        return abs(m0) * ctx.exp(-rate * tau) + abs(m1) * peak * ctx.exp(-rate * peak)

    def _combine(self, m0, m1, T, delta2):
        ctx, c = self.ctx, self.centre
        delta = ctx.sqrt(delta2)
        if delta == 0:
            shape_c, shape_s = 1, T
        else:
            shape_c, shape_s = ctx.cosh(delta * T), ctx.sinh(delta * T) / delta
        return ctx.re(ctx.exp(-c * T) * (m0 * shape_c - m1 * shape_s))


def _nodes(ctx, h, centre, radius, points):
    """Trapezoidal nodes on |λ - centre| = radius and weights (λ - centre)/(M E(λ))."""
    nodes, weights = [], []
    for j in range(points):
        lam = centre + radius * ctx.expjpi(ctx.mpf(2 * j + 1) / points)
        nodes.append(lam)
        weights.append((lam - centre) / (points * gen.E(ctx, lam, h)))
    return tuple(nodes), tuple(weights)


def _numerator_points(ctx, centre, radius, digits):
    """Nodes for ``digits`` digits in the numerator sums: the residue numerators have a
    pole at λ = 0 (the factor 1/λ of C_numerator), so the trapezoidal rule on the circle
    converges like (centre/radius)^-M, slower than the moments of E'/E."""
    need = digits * ctx.log(10) / ctx.log(centre / radius)
    return 2 ** int(ctx.ceil(ctx.log(need, 2)))


def _lost(ctx, moments, radius):
    """Digits of δ² lost to cancellation: the moments are sums on the scale radius² of
    the disc, so near S_c (δ² ≈ -a²(S_f* - S_c)) about log10(radius²/|δ²|) working
    digits are gone from δ², and β = |δ²|^{1/2} (hence t_d* ~ π/β) keeps only the rest."""
    if moments.delta2 == 0:
        return ctx.inf
    return max(0, ctx.log10(radius**2 / abs(moments.delta2)))


def _digits_needed(ctx, lost):
    """Digits to add so that t_d* ~ π/β keeps the working precision *absolutely*: δ²
    loses ``lost`` digits, and τ_d ≈ π/β has about ``lost``/2 digits before the point,
    which the products βτ, cτ of the pair sums lose again."""
    return int(ctx.ceil(3 * lost / 2)) + 1


def _delta2_error(ctx, moments, radius):
    """Error of δ²: its last change under doubling of the nodes plus the rounding of the
    moments, sums on the scale radius² of the disc (at the current precision)."""
    return moments.change + 16 * ctx.eps * radius**2


def build_pair(region, sf, dps, *, ctx=None):
    """The converged :class:`PairContour` for ``region`` at ``dps`` digits.

    ``sf`` is read exactly (any input of :func:`eigen.inputs.read_real`; pass the
    exact value, not one rounded already: near S_c, δ² ∝ S_f* - S_c needs every digit of
    S_f* at the precision of the moments).  c and δ² come from
    :func:`eigen.roots.pair_moments`.  While δ² has lost more digits
    to cancellation (:func:`_lost`) than the digits added allow for
    (:func:`_digits_needed`), they are computed again with more digits (h_e*
    recomputed from S_f* to match), so that β and t_d* ~ π/β keep the working
    precision; at most :data:`RAISES` times (at S_f* = S_c to every precision δ²
    stays noise, which its error says).  The contour carries the
    error of δ² (:func:`_delta2_error`), which every pair sum propagates.

    Computed in ``ctx`` (the contour's context), or (``None``) in a new private context
    with the contour handed over in the global one (:func:`eigen.accuracy.hand_over`).
    """
    if ctx is None or ctx is GLOBAL:
        return in_context(lambda c: build_pair(region, sf, dps, ctx=c), None, dps)
    centre, radius, exact = ctx.mpf(region.centre), ctx.mpf(region.radius), read_real(sf)
    wp = dps
    for attempt in range(RAISES + 1):
        with ctx.workdps(wp + GUARD):
            h = gen.he(ctx, ctx.convert(exact.at(wp + GUARD)))
            moments = pair_moments(KFunction(h, ctx), centre, radius,
                                   tol=ctx.mpf(10) ** (-(wp + GUARD // 2)))
            lost = _lost(ctx, moments, radius)
            need = _digits_needed(ctx, lost)
            if need <= wp - dps + GUARD // 2 or lost == ctx.inf or attempt == RAISES:
                points = max(moments.points,
                             _numerator_points(ctx, centre, radius, wp + GUARD))
                nodes, weights = _nodes(ctx, h, centre, radius, points)
                return PairContour(h=h, centre=moments.centre, delta2=moments.delta2,
                                   nodes=nodes, weights=weights, ctx=ctx,
                                   delta2_error=_delta2_error(ctx, moments, radius),
                                   digits=wp + GUARD)
        wp = dps + need


def numerator(kind, pair, derivative=0):
    """Node values of ν for quantity ``kind`` ("S", "q", "gamma") and d/dτ order."""
    ctx, h = pair.ctx, pair.h
    weight = {"S": lambda lam: 1, "q": lambda lam: gen.q_weight(ctx, lam),
              "gamma": lambda lam: gen.Cprime_ratio(ctx, lam, h)}[kind]
    with ctx.workdps(pair.digits or ctx.dps):
        return tuple(weight(lam) * (-lam) ** derivative * gen.C_numerator(ctx, lam, h)
                     for lam in pair.nodes)


def diagonal_numerator(pair, power):
    """Node values of C_n² B_n λ_n^p residue numerators (shape factors)."""
    ctx, h = pair.ctx, pair.h
    with ctx.workdps(pair.digits or ctx.dps):
        return tuple(gen.diagonal_numerator(ctx, lam, h) * lam**power for lam in pair.nodes)


def profile_numerator(pair, eta):
    """Node values of the C_n f_n(η) residue numerator."""
    ctx, h = pair.ctx, pair.h
    with ctx.workdps(pair.digits or ctx.dps):
        return tuple(gen.profile_numerator(ctx, eta, lam, h) for lam in pair.nodes)
