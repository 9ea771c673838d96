"""Physical units for the dimensionless avalanche: the scales of paper §2.3.

Units used throughout (and stated on every dimensional
:class:`~slump.eigen.estimate.Estimate`, in ASCII): lengths in mm, times in s,
velocities in mm/s, discharge per unit width in mm^2/s, angles in deg, angular rates
in deg/s, gravity in mm/s^2; dimensionless numbers carry the unit "".  The closed
forms are the generated ones of :mod:`symbolic.scaling` (2.29)-(2.31), (2.37); this
module only converts units and carries errors.

Precision: every function computes in a private mpmath context at ``dps`` + guard
digits (``dps`` defaults to :data:`slump.eigen.accuracy.DEFAULT_DPS`); the error of a
closed form is one rounding at that precision.
"""

from dataclasses import dataclass

from slump.eigen.accuracy import DEFAULT_DPS, Accuracy
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.symbolic import generated as gen


def context(dps=DEFAULT_DPS):
    """A private mpmath context at the working precision of ``dps`` digits."""
    return Accuracy.of(dps=dps).context()


def _rad(ctx, deg):
    return ctx.mpf(deg) * ctx.pi / 180


def _deg(ctx, rad):
    return rad * 180 / ctx.pi


def _rounded(ctx, value, unit):
    """A closed-form value with one rounding of ``ctx`` as its error."""
    return Estimate(+value, abs(value) * ctx.eps, unit)


@dataclass(frozen=True)
class Drum:
    """The fixed setting of one drum and grain: slope length ``L`` (mm), grain diameter
    ``D`` (mm), rheological coefficient ``chi``, gravity ``g`` (mm/s^2) and critical
    angle ``theta_c`` (deg); exact numbers (mpf, int or Fraction)."""

    L: object
    D: object
    chi: object
    g: object
    theta_c: object

    def args(self, ctx):
        """The scale arguments (L, D, χ, g, θ_c in radians) of the generated functions."""
        return (ctx.mpf(self.L), ctx.mpf(self.D), ctx.mpf(self.chi), ctx.mpf(self.g),
                _rad(ctx, self.theta_c))


def slope_length(R, fill, dps=DEFAULT_DPS):
    """§2.2: L = 2√(R² − l²) in mm from drum radius R and fill offset l (mm); l < R."""
    ctx = context(dps)
    R, fill = ctx.mpf(R), ctx.mpf(fill)
    if not 0 <= fill < R:
        raise InputError(f"fill offset l = {ctx.nstr(fill, 8)} mm must satisfy 0 <= l < R = "
                         f"{ctx.nstr(R, 8)} mm")
    return _rounded(ctx, gen.slope_length(ctx, R, fill), "mm")


def brittleness(theta_f, theta_c, theta_e, dps=DEFAULT_DPS):
    """(2.37): S_f* = (tan θ_f − tan θ_c)/(tan θ_e − tan θ_c), angles in degrees."""
    ctx = context(dps)
    v = gen.sf_of_angles(ctx, _rad(ctx, theta_f), _rad(ctx, theta_c), _rad(ctx, theta_e))
    return _rounded(ctx, v, "")


def slope_scale(theta_f, theta_c, sf, dps=DEFAULT_DPS):
    """(2.37) inverted: S_e = tan θ_e − tan θ_c from θ_f, θ_c (deg) and S_f*."""
    ctx = context(dps)
    v = gen.Se_of_failure(ctx, _rad(ctx, theta_f), _rad(ctx, theta_c), ctx.mpf(sf))
    return _rounded(ctx, v, "")


def erosion_angle(theta_c, Se, dps=DEFAULT_DPS):
    """θ_e (deg) with tan θ_e = tan θ_c + S_e (§2.3)."""
    ctx = context(dps)
    v = _deg(ctx, gen.theta_e_of_Se(ctx, _rad(ctx, theta_c), ctx.mpf(Se)))
    return _rounded(ctx, v, "deg")


@dataclass(frozen=True)
class Scales:
    """H (2.29), T (2.30), U (2.31), the discharge scale Q = U·H and the angular-rate
    scale ``dtheta`` = cos²θ_c S_e/T (deg/s) of one drum and slope scale S_e, each an
    Estimate with its unit."""

    drum: Drum
    Se: object
    H: Estimate
    T: Estimate
    U: Estimate
    Q: Estimate
    dtheta: Estimate
    dps: int

    def _ctx(self):
        return context(self.dps)

    # --- dimensionless -> dimensional, each an Estimate -> Estimate with a unit ---------
    def _scaled(self, est, scale, unit):
        if est.value == float("inf"):
            return Estimate(est.value, 0, unit)
        ctx = self._ctx()
        value = Estimate(ctx.mpf(est.value), ctx.mpf(est.error))
        return (value * Estimate(scale.value, scale.error)).in_unit(unit)

    def time(self, est):
        """t − t_f (s) = T t* (2.32c)."""
        return self._scaled(est, self.T, "s")

    def depth(self, est):
        """y or h (mm) = H y* (2.32a,b)."""
        return self._scaled(est, self.H, "mm")

    def velocity(self, est):
        """u (mm/s) = U u* (2.32e)."""
        return self._scaled(est, self.U, "mm/s")

    def discharge(self, est):
        """q (mm^2/s) = U H q* (2.32)."""
        return self._scaled(est, self.Q, "mm^2/s")

    def shear_scale(self):
        """U/H (1/s), the shear-rate scale of (2.32f), with both scales' errors."""
        ctx = self._ctx()
        ratio = Estimate(ctx.mpf(self.U.value), self.U.error) / Estimate(self.H.value,
                                                                          self.H.error)
        return ratio.in_unit("1/s")

    def shear_rate(self, est):
        """γ (1/s) = (U/H) γ* (2.32f)."""
        return self._scaled(est, self.shear_scale(), "1/s")

    def rate(self, est):
        """dθ/dt (deg/s) from dS*/dt*, with dθ/dt ≈ cos²θ_c dS/dt (§2.2)."""
        return self._scaled(est, self.dtheta, "deg/s")

    def angle(self, est):
        """θ (deg) at dimensionless slope S*: tan θ = tan θ_c + S_e S* ((2.22), (2.32d)),
        with the error dθ/dS* times that of S* plus one rounding."""
        ctx = self._ctx()
        th = gen.theta_of_S(ctx, ctx.mpf(est.value), _rad(ctx, self.drum.theta_c),
                            ctx.mpf(self.Se))
        slope = ctx.mpf(self.Se) * ctx.cos(th) ** 2  # dθ/dS*
        deg = _deg(ctx, th)
        return Estimate(deg, _deg(ctx, slope * ctx.mpf(est.error)) + abs(deg) * ctx.eps, "deg")

    # --- arrays of doubles (sampled data), vectorized ------------------------------------
    def arrays(self, kind, values, errors):
        """(values, errors) of float arrays of dimensionless ``values`` ± ``errors`` in the
        unit of ``kind`` ("time", "depth", "velocity", "discharge", "shear_rate" or "angle"),
        in IEEE double; each error adds the rounding of the double arithmetic (a few ulps)
        and of the scale to a double."""
        import numpy as np

        v, e = np.asarray(values, dtype=float), np.abs(np.asarray(errors, dtype=float))
        eps = np.finfo(float).eps
        if kind == "angle":
            ctx = self._ctx()
            Se = float(self.Se)
            Se_err = float(abs(ctx.mpf(self.Se) - Se))
            rad = np.arctan(np.tan(np.radians(float(self.drum.theta_c))) + Se * v)
            slope = np.cos(rad) ** 2  # dθ/d(Se S*)
            out = np.degrees(rad)
            err = np.degrees(slope * (Se * e + np.abs(v) * Se_err)) + 16 * eps * np.abs(out)
            return out, err * (1 + 8 * eps)
        scale = {"time": self.T, "depth": self.H, "velocity": self.U, "discharge": self.Q,
                 "shear_rate": self.shear_scale()}[kind]
        factor = float(scale.value)
        factor_err = float(scale.error + abs(scale.value - factor))
        out = v * factor
        err = e * factor + np.abs(v) * factor_err + 2 * eps * np.abs(out)
        return out, err * (1 + 8 * eps)

    def angles(self, S_values):
        """Float angles (deg) of an array of S* (for sampled histories)."""
        ctx = self._ctx()
        tc, Se = _rad(ctx, self.drum.theta_c), ctx.mpf(self.Se)
        return [float(_deg(ctx, gen.theta_of_S(ctx, ctx.mpf(float(s)), tc, Se)))
                for s in S_values]


def scales(drum, Se, dps=DEFAULT_DPS):
    """The :class:`Scales` of ``drum`` with slope scale ``Se``, at ``dps`` digits.

    Each scale is a generated closed form; its error is one rounding at the working
    precision.  The angular-rate scale is converted from rad/s to deg/s.
    """
    ctx = context(dps)
    args, Se = drum.args(ctx), ctx.mpf(Se)
    q = {"H": _rounded(ctx, gen.scale_H(ctx, *args), "mm"),
         "T": _rounded(ctx, gen.scale_T(ctx, *args), "s"),
         "U": _rounded(ctx, gen.scale_U(ctx, *args, Se), "mm/s"),
         "Q": _rounded(ctx, gen.scale_Q(ctx, *args, Se), "mm^2/s"),
         "dtheta": _rounded(ctx, _deg(ctx, gen.scale_rate(ctx, *args, Se)), "deg/s")}
    return Scales(drum=drum, Se=Se, dps=dps, **q)


def dimensionless(q, scale):
    """The inverse conversion: ``q / scale`` as a dimensionless Estimate (round trips)."""
    if q.unit != scale.unit:
        raise InputError(f"cannot divide {q.unit} by a scale in {scale.unit}")
    return Estimate(q.value, q.error) / Estimate(scale.value, scale.error)
