"""Physical units for the dimensionless avalanche: the scales of paper §2.3.

Units used throughout (and stated on every :class:`Quantity`): lengths in mm,
times in s, velocities in mm/s, discharge per unit width in mm²/s, angles in
degrees, angular rates in deg/s, gravity in mm/s².  The closed forms are the
generated ones of :mod:`symbolic.scaling` (2.29)-(2.31), (2.37); this module
only converts units and carries errors.
"""

from dataclasses import dataclass

import mpmath
from slump.eigen.errors import InputError
from slump.symbolic import generated as gen

from .estimate import Estimate

GUARD = 10


@dataclass(frozen=True)
class Quantity:
    """A value with its absolute error estimate and its unit ("–" when dimensionless)."""

    value: object
    error: object
    unit: str

    def as_dict(self, digits=8):
        """JSON-ready ``{"value", "error", "unit"}`` with ``digits`` significant digits."""
        return {"value": _number(self.value, digits), "error": _number(self.error, 3),
                "unit": self.unit}

    def __str__(self):
        return f"{mpmath.nstr(self.value, 6)} ± {mpmath.nstr(self.error, 2)} {self.unit}"


def _number(v, digits):
    if v == mpmath.inf:
        return "inf"
    return float(mpmath.nstr(v, digits))


def _rad(deg):
    return mpmath.mpf(deg) * mpmath.pi / 180


def _deg(rad):
    return rad * 180 / mpmath.pi


def _rounding(value, dps):
    return abs(value) * mpmath.mpf(10) ** (-dps)


@dataclass(frozen=True)
class Drum:
    """The fixed setting of one drum and grain: slope length ``L`` (mm), grain diameter
    ``D`` (mm), rheological coefficient ``chi`` (–), gravity ``g`` (mm/s²) and critical
    angle ``theta_c`` (deg); all mpmath numbers."""

    L: object
    D: object
    chi: object
    g: object
    theta_c: object

    def args(self):
        """The scale arguments (L, D, χ, g, θ_c in radians) of the generated functions."""
        return (self.L, self.D, self.chi, self.g, _rad(self.theta_c))


def slope_length(R, fill, dps=15):
    """§2.2: L = 2√(R² - l²) in mm from drum radius R and fill offset l (mm); l < R."""
    with mpmath.workdps(dps + GUARD):
        R, fill = mpmath.mpf(R), mpmath.mpf(fill)
        if not 0 <= fill < R:
            raise InputError(f"fill offset l = {fill} mm must satisfy 0 ≤ l < R = {R} mm")
        v = gen.slope_length(mpmath.mp, R, fill)
        return Quantity(+v, _rounding(v, dps + GUARD), "mm")


def brittleness(theta_f, theta_c, theta_e, dps=15):
    """(2.37): S_f* = (tan θ_f - tan θ_c)/(tan θ_e - tan θ_c), angles in degrees."""
    with mpmath.workdps(dps + GUARD):
        v = gen.sf_of_angles(mpmath.mp, _rad(theta_f), _rad(theta_c), _rad(theta_e))
        return Quantity(+v, _rounding(v, dps + GUARD), "–")


def slope_scale(theta_f, theta_c, sf, dps=15):
    """(2.37) inverted: S_e = tan θ_e - tan θ_c from θ_f, θ_c (deg) and S_f* (–)."""
    with mpmath.workdps(dps + GUARD):
        v = gen.Se_of_failure(mpmath.mp, _rad(theta_f), _rad(theta_c), mpmath.mpf(sf))
        return Quantity(+v, _rounding(v, dps + GUARD), "–")


def erosion_angle(theta_c, Se, dps=15):
    """θ_e (deg) with tan θ_e = tan θ_c + S_e (§2.3)."""
    with mpmath.workdps(dps + GUARD):
        v = _deg(gen.theta_e_of_Se(mpmath.mp, _rad(theta_c), mpmath.mpf(Se)))
        return Quantity(+v, _rounding(v, dps + GUARD), "deg")


@dataclass(frozen=True)
class Scales:
    """H (2.29), T (2.30), U (2.31), the discharge scale Q = U·H and the angular-rate
    scale ``dtheta`` = cos²θ_c S_e/T (deg/s) of one drum and slope scale S_e, as
    :class:`Quantity`."""

    drum: Drum
    Se: object
    H: Quantity
    T: Quantity
    U: Quantity
    Q: Quantity
    dtheta: Quantity
    dps: int

    # --- dimensionless -> dimensional, each an Estimate -> Quantity ---------------------
    def _scaled(self, est, scale, unit):
        with mpmath.workdps(self.dps + GUARD):
            v = est.value * scale.value
            if v == mpmath.inf:
                return Quantity(mpmath.inf, mpmath.mpf(0), unit)
            err = abs(est.error * scale.value) + abs(est.value) * scale.error
            return Quantity(v, err, unit)

    def time(self, est):
        """t - t_f (s) = T t* (2.32c)."""
        return self._scaled(est, self.T, "s")

    def depth(self, est):
        """y or h (mm) = H y* (2.32a,b)."""
        return self._scaled(est, self.H, "mm")

    def velocity(self, est):
        """u (mm/s) = U u* (2.32e)."""
        return self._scaled(est, self.U, "mm/s")

    def discharge(self, est):
        """q (mm²/s) = U H q* (2.32)."""
        return self._scaled(est, self.Q, "mm^2/s")

    def shear_scale(self):
        """U/H (1/s), the shear-rate scale of (2.32f), with both scales' roundings."""
        with mpmath.workdps(self.dps + GUARD):
            v = self.U.value / self.H.value
            rel = self.U.error / self.U.value + self.H.error / self.H.value
            return Quantity(v, abs(v) * rel, "1/s")

    def shear_rate(self, est):
        """γ (1/s) = (U/H) γ* (2.32f)."""
        return self._scaled(est, self.shear_scale(), "1/s")

    def rate(self, est):
        """dθ/dt (deg/s) from dS*/dt*, with dθ/dt ≈ cos²θ_c dS/dt (§2.2)."""
        return self._scaled(est, self.dtheta, "deg/s")

    def angle(self, est):
        """θ (deg) at dimensionless slope S*: tan θ = tan θ_c + S_e S* ((2.22), (2.32d))."""
        with mpmath.workdps(self.dps + GUARD):
            tc = _rad(self.drum.theta_c)
            th = gen.theta_of_S(mpmath.mp, est.value, tc, self.Se)
            slope = self.Se * mpmath.cos(th) ** 2  # dθ/dS*
            err = _deg(slope * est.error) + _rounding(_deg(th), self.dps + GUARD)
            return Quantity(_deg(th), err, "deg")

    def angles(self, S_values):
        """Float angles (deg) of an array of S* (for sampled histories)."""
        with mpmath.workdps(self.dps + GUARD):
            tc = _rad(self.drum.theta_c)
            return [float(_deg(gen.theta_of_S(mpmath.mp, mpmath.mpf(s), tc, self.Se)))
                    for s in S_values]


def scales(drum, Se, dps=15):
    """The :class:`Scales` of ``drum`` with slope scale ``Se`` (–), at ``dps`` digits.

    Each scale is a generated closed form; its error is one rounding at dps + GUARD.
    The angular-rate scale is converted from rad/s to deg/s.
    """
    with mpmath.workdps(dps + GUARD):
        ctx, args, Se = mpmath.mp, drum.args(), mpmath.mpf(Se)
        values = {
            "H": (gen.scale_H(ctx, *args), "mm"),
            "T": (gen.scale_T(ctx, *args), "s"),
            "U": (gen.scale_U(ctx, *args, Se), "mm/s"),
            "Q": (gen.scale_Q(ctx, *args, Se), "mm^2/s"),
            "dtheta": (_deg(gen.scale_rate(ctx, *args, Se)), "deg/s"),
        }
        q = {k: Quantity(+v, _rounding(v, dps + GUARD), u) for k, (v, u) in values.items()}
    return Scales(drum=drum, Se=Se, dps=dps, **q)


def dimensionless(q, scale):
    """The inverse conversion: ``q / scale`` as an Estimate (for round trips)."""
    if q.unit != scale.unit:
        raise InputError(f"cannot divide {q.unit} by a scale in {scale.unit}")
    v = q.value / scale.value
    return Estimate(v, q.error / abs(scale.value) + abs(v) * scale.error / abs(scale.value))
