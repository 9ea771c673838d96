"""Certified avalanche: balls that provably hold every number from failure to arrest.

:func:`certify_avalanche` proves, for one exact input S_f* > S_c, enclosures of

* h_e*, t_e*, q_e* (3.7), (3.16), (3.9): the closed forms evaluated on balls;
* λ_n, C_n, C'_n (3.25), (3.28): Krawczyk discs about the mpmath roots, the closed
  forms over them, and a proven count of a circle |λ| = R holding exactly these roots
  (:func:`slump.eigen.certify.certify_modes`);
* t_d* (the first zero of γ* (3.27) after t_e*), S_d* = S*(t_d*), q_d* = q*(t_d*) and
  φ, ψ (3.35) of u_d*: the series over every mode, the modes outside the circle
  enclosed by their sum rules (:mod:`series.proof.sums`), t_d* isolated by interval
  Newton with a proof that γ* > 0 before it (:mod:`series.proof.onset`);
* t_a*, S_a*: a validated Taylor integration of the detrainment stage in the arrest
  variables, with a proven tail to s = ∞ (:mod:`series.proof.arrest`).

mpmath supplies only starting points (:func:`slump.eigen.roots.find_roots`); every printed
digit comes from a ball.  The regime must be underdamped: S_f* above :data:`SC_UPPER` (an upper
bound of the certified S_c, checked exactly before any work, :func:`check_underdamped`),
and a certified non-real λ_1 (which also proves, by the one-negative-square argument,
that all other roots are real).  Just above S_c (closer than about 1e-7 at 20 digits),
where λ_1, λ_2 cannot be separated at the requested precision or the scan before
t_d* ~ π/(a(S_f* − S_c)^{1/2}) is too long, the certificate is refused with
:class:`~slump.eigen.errors.CheckFailed` saying so.

Each quantity is an :class:`~slump.eigen.estimate.Estimate` whose ``error`` is a proven
radius about ``value`` (the ball's exact midpoint), so ``printed()`` follows the
enclosure rule: the printed interval contains the ball, hence the true value.  The
:class:`AvalancheCertificate` is the proof; ``slump.avalanche(..., certify=True)`` returns
the same :class:`~slump.series.model.avalanche.Avalanche` as an uncertified call, its
milestones taken from the certificate.
"""

import math
import time
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
from slump.eigen.accuracy import Accuracy, private_context
from slump.eigen.arb import ARB, exact_ball, workprec
from slump.eigen.certify import START_DPS, as_estimate, certified_roots
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.inputs import read_real
from slump.series.model.text_table import table_text
from slump.series.proof.arrest import arrest as arrest_proof
from slump.series.proof.onset import first_zero
from slump.series.proof.sums import BallSeries
from slump.series.quantities import names
from slump.symbolic import generated as gen

__all__ = ["AvalancheCertificate", "SC_LOWER", "SC_UPPER", "certify_avalanche",
           "check_underdamped"]

#: S_c lies strictly between these decimals (the certified box of the double root,
#: :func:`slump.eigen.certify.certify_critical`, at 40 digits has radius 2.5e-52 about
#: 1.4976005746149367145070329363497298679186; tests/test_certified_wiring.py checks it).
SC_LOWER = "1.49760057461493671450703293634"
SC_UPPER = "1.49760057461493671450703293635"

#: digits beyond dps to which the exterior modes must be negligible at t_d*.
TAIL_DIGITS = 8
#: roots asked of the mpmath solver (the circle's further real roots are extrapolated).
FIRST_ROOTS = 6
#: points of the float64 search for the first sign change of γ* (starting point only).
GUESS_POINTS = 4000
#: circles tried: the second from the proven τ_d when the first guess was too late.
ATTEMPTS = 2
#: digits beyond dps of the private context holding the balls' midpoints.
BALL_GUARD = 20
#: what each quantity's ball rests on (the README table).
BASIS = {
    names.HE: "closed form (3.7) on balls",
    names.TE: "closed form (3.16) on balls",
    names.QE: "closed form (3.9) on balls",
    names.TD: "interval Newton on the full series (3.27) + proof of γ* > 0 before it",
    names.SD: "full series (3.22) at the t_d* ball",
    names.QD: "full series (3.26) at the t_d* ball",
    names.PHI: "full Gram sums (3.35a) at the t_d* ball",
    names.PSI: "full Gram sums (3.35b) at the t_d* ball",
    names.TA: "validated Taylor integration of (3.32), (3.36), (3.37) + invariant tail",
    names.SA: "validated Taylor integration of (3.32), (3.36), (3.37) + invariant tail",
}


# --- the root set ------------------------------------------------------------------
def _mpmath_roots(value, n, dps):
    """The first ``n`` roots at ``dps`` digits by :func:`slump.eigen.roots.find_roots`."""
    from slump.eigen.roots import find_roots

    return find_roots(value, n, dps=dps)


# --- the avalanche ----------------------------------------------------------------------
def check_underdamped(value):
    """InputError unless the exact S_f* (an ExactReal) is above :data:`SC_UPPER`, hence
    above S_c: below it there is no avalanche (S_f* ≤ 1) or no detrainment to certify
    (overdamped).  Exact comparison, no computation."""
    if value.compare(1) <= 0:
        raise InputError(f"no avalanche for S_f* = {value} ≤ 1: nothing to certify")
    if value.compare(Fraction(SC_UPPER)) <= 0:
        raise InputError(f"S_f* = {value} ≤ S_c = {SC_LOWER[:14]}… (overdamped: γ* never "
                         "vanishes, no t_d* or t_a*): an avalanche is certified only for "
                         f"S_f* > {SC_UPPER}")


def _guess_onset(result):
    """A float approximation of the first zero of γ* from the mpmath modes (a starting
    point only; the sums are scaled by e^{ατ}, α the smallest decay rate, so that they do
    not underflow when the zero comes late, just above S_c)."""
    from slump.eigen.projection import project

    lam = np.array([complex(r.value) for r in result.roots])
    weight = np.array([complex(c) for c in project(result).Cprime])
    beta = max(abs(lam.imag))
    if beta == 0:
        raise CheckFailed("no complex pair among the roots: S_f* ≤ S_c (overdamped), where "
                          "γ* never vanishes; only S_f* > S_c is certified")
    alpha = min(lam.real)

    def scaled(t):
        return (weight[None, :] * np.exp(-np.outer(t, lam - alpha))).real.sum(axis=1)

    tau = np.linspace(0, 4 * np.pi / beta, GUESS_POINTS)[1:]
    negative = np.nonzero(scaled(tau) < 0)[0]
    if negative.size == 0:
        raise CheckFailed("γ* has no sign change within four periods of the pair")
    i = negative[0]
    lo, hi = (tau[i - 1] if i else 0.0), tau[i]
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if scaled(np.array([mid]))[0] > 0 else (lo, mid)
    return (lo + hi) / 2


def _onset_balls(value, roots, series, tau):
    """The balls of h_e*, t_e*, q_e* (closed forms) and of t_d*, S_d*, q_d*, φ, ψ at τ_d."""
    sf_ball = exact_ball(value)
    balls = {names.HE: roots.h, names.TE: gen.te(ARB, sf_ball), names.QE: gen.qe(ARB, sf_ball)}
    balls[names.TD] = balls[names.TE] + tau
    balls[names.SD] = series.value("S", tau)
    balls[names.QD] = series.value("q", tau)
    balls[names.PHI], balls[names.PSI] = series.shape(tau)
    return balls


def _wide(balls, dps):
    """The first quantity whose ball is wider than 10^-dps relative, or None."""
    for k, b in balls.items():
        if not b.rad() <= abs(b).abs_lower() * ARB.mpf(10) ** (-dps):
            return k
    return None


@dataclass(frozen=True, repr=False)
class AvalancheCertificate:
    """The proof of one avalanche from failure to arrest (internal: the face returns an
    :class:`~slump.series.model.avalanche.Avalanche` whose milestones are these).

    ``quantities`` maps ``he, te, qe, td, Sd, qd, phi, psi`` and (unless left out) ``ta,
    Sa`` to Estimates whose error is a proven radius; ``balls`` holds the same as Arb
    balls; ``roots`` is the certified root set (with its proven count), ``onset`` the
    proof of t_d*, ``arrest`` that of t_a*, S_a* (or None); ``basis`` says what each ball
    rests on.
    """

    sf: object
    dps: int
    regime: str
    quantities: dict
    balls: dict = field(compare=False)
    roots: object = field(compare=False)
    onset: object = field(compare=False)
    arrest: object = field(default=None, compare=False)
    seconds: float = field(default=0.0, compare=False)

    #: the certificate is of the full-series solution (``variant="exact"``).
    variant = "exact"

    @property
    def basis(self):
        """{quantity: what its ball rests on}."""
        return {k: BASIS[k] for k in self.quantities}

    def __repr__(self):
        rows = [[k, str(self.quantities[k].asked(self.dps)), BASIS[k]]
                for k in names.MILESTONES if k in self.quantities]
        c = self.roots.count
        head = (f"AvalancheCertificate(sf={self.sf}, dps={self.dps}, regime={self.regime!r}, "
                f"{len(self.roots.modes)} certified roots, count {c.count} proven in "
                f"|λ| < {float(c.radius):.6g}, {self.onset.steps} positivity steps)")
        return head + "\n" + table_text(rows, ["quantity", "value ± radius", "proven by"])


def certify_avalanche(sf, dps=None, arrest=True):
    """Proven enclosures of h_e*, t_e*, q_e*, t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a* for one
    S_f* > S_c.

    Parameters
    ----------
    sf : str, int, Fraction, Decimal, mpf or float
        Failure slope S_f* (read exactly; a float by its shortest repr).
    dps : int, optional
        Digits (default 20): every ball is checked to have a relative radius below
        10^-dps.
    arrest : bool
        Also t_a*, S_a* (the validated integration of the detrainment stage,
        :mod:`series.proof.arrest`; most of the cost).

    Returns
    -------
    AvalancheCertificate

    Raises
    ------
    InputError
        S_f* ≤ S_c (decided exactly before any work, :func:`check_underdamped`).
    CheckFailed
        If any step of the proof fails (too close to S_c, too many modes, a ball wider
        than 10^-dps relative); nothing unproven is returned.

    Examples
    --------
    >>> proof = certify_avalanche("2.6", dps=20, arrest=False)
    >>> proof.quantities["td"].printed(12)
    {'value': '1.33045292439', 'error': '1.7e-12'}
    >>> proof.roots.count.proven, proof.roots.count.count == len(proof.roots.modes)
    (True, True)
    """
    started = time.perf_counter()
    value, dps = read_real(sf, "S_f*"), Accuracy.of(dps=dps).dps
    check_underdamped(value)
    start = _mpmath_roots(value, FIRST_ROOTS, START_DPS)
    guess, he = _guess_onset(start), float(start.h)
    for _ in range(ATTEMPTS):
        # the exterior modes below 10^-(dps + TAIL_DIGITS) at 0.9 τ_d, and R² > 8h (their sign)
        needed = max((dps + TAIL_DIGITS) * math.log(10) / (0.9 * guess), 1.1 * math.sqrt(8 * he))
        roots = certified_roots(value, 2, dps, start=start, radius_needed=needed)
        with workprec(roots.bits):
            series = BallSeries(roots)
            onset = first_zero(series, guess)
            balls = _onset_balls(value, roots, series, onset.tau)
            wide = _wide(balls, dps)
            proven = float(onset.tau.lower())
        if not wide or proven >= 0.99 * guess:  # a better guess would not move the circle
            break
        guess = proven  # the first guess (few modes) was too late: a larger circle
    ctx = private_context(dps + BALL_GUARD)
    with workprec(roots.bits):
        proof = None
        if arrest and not wide:
            proof = arrest_proof(balls[names.TD], balls[names.SD], balls[names.HE], balls[names.QD],
                                 balls[names.PHI], balls[names.PSI], dps)
            balls[names.TA], balls[names.SA] = proof.ta, proof.Sa
            wide = _wide(balls, dps)
        if wide:
            raise CheckFailed(f"the ball of {wide} is wider than 10^-{dps} relative "
                              f"({balls[wide]}); raise dps")
        quantities = {k: as_estimate(b, ctx) for k, b in balls.items()}
    return AvalancheCertificate(sf=value, dps=dps, regime="underdamped", quantities=quantities,
                              balls=balls, roots=roots, onset=onset, arrest=proof,
                              seconds=time.perf_counter() - started)

