"""§5.2 of the paper as a table: the inverse step (θ_f from q_e) and the ratios Ω/(−dθ̄/dt)_e.

(i) **Inverse step.**  For Table 4 the paper set θ_f "by matching the peak flow rates q_e
of the theory, as calculated using (3.9), with the simulated flow rates".  With S_f* =
2.70 and χ = 0.95 fixed, q_e = q_e*(S_f*)·U·H where U is proportional to S_e (2.31), so
S_e = q_e/(q_e*·Q_1), Q_1 the discharge scale U·H at S_e = 1, and tan θ_f = tan θ_c +
S_f*·S_e ((2.37) inverted): a closed form, no root finding.  It is done for g = 9.81
m/s² (the scenes' value) and for g = 9.8 m/s²; only the latter rounds to all three
printed θ_f (see docs/reproduction.md).

(ii) **Rotation-rate ratios.**  "Ω is only approximately 1% of the peak slope relaxation
rate −(dθ̄/dt)_e ... the corresponding ratios are, respectively, 12% and 36% (see table
3)": Ω/(−(dθ̄/dt)_e) from the printed Table 3, and, for comparison, with the model's
(dθ/dt)_e = −8 q_e* cos²θ_c S_e/T ((2.33), §2.2; S_f* = 1/Θ_e, the mean θ_f, χ = 1).

Command: ``python -m slump.papers.table5 [--out DIR]``; writes ``table5.csv`` and
``table5.md`` (value, error, rounded as printed, printed, difference per cell).  The
``variant`` column names the assumption: ``g = 9.81`` or ``g = 9.8`` (m/s²) for θ_f,
``Table 3 rate`` or ``model rate`` for the ratios.
Runtime: about a second (closed forms only).
"""

from fractions import Fraction

import slump
from slump.eigen.estimate import Estimate, closed_form
from slump.series.quantities import names

from . import drums
from .compare import entry, table_commands
from .printed import (
    ROTATION_RATIO_PERCENT,
    TABLE3,
    TABLE3_CHI,
    TABLE4,
    TABLE4_CHI,
    TABLE4_SF,
)

DPS = 20
#: gravity (mm/s²): the scenes' value and the one that reproduces Table 4's θ_f.
GRAVITY = {"g = 9.81": "9810", "g = 9.8": "9800"}


def _decimal(ctx, text):
    """A printed decimal read in ``ctx`` (its error: the binary rounding)."""
    return closed_form(ctx.mpf(text), ctx)


def _estimate(q):
    """A scale (Quantity or Estimate) as a unitless Estimate."""
    return Estimate(q.value, q.error)


def failure_angle(case, g, qe=None):
    """θ_f (deg, an Estimate) that gives the peak discharge ``qe`` (mm²/s; default the
    printed q_e of ``case`` in Table 4) with S_f* = 2.70, χ = 0.95 and gravity ``g``
    (mm/s², a decimal string): S_e = q_e/(q_e* Q_1), tan θ_f = tan θ_c + S_f* S_e."""
    ctx, row = drums.context(DPS), TABLE4[case]
    qe_star = _estimate(slump.avalanche(TABLE4_SF, dps=DPS).qe)
    q1 = _estimate(drums.scales(row, TABLE4_CHI, 1, g, DPS).Q)
    Se = _decimal(ctx, qe or row[names.QE]) / (qe_star * q1)
    tan_c = ctx.tan(ctx.mpf(row["theta_c"]) * ctx.pi / 180)
    slope = Se * ctx.mpf(TABLE4_SF) + tan_c
    angle = slope.map(ctx.atan, lambda x: 1 / (1 + x * x))
    return angle * (180 / ctx.pi)


def failure_angle_bracket(case, g, printed):
    """The q_e interval (mm²/s) whose θ_f rounds to ``printed`` (deg) at gravity ``g``:
    θ_f increases with q_e, so the ends are the q_e of θ_f = printed ∓ half a unit of its
    last digit (from (3.9) and (2.29)-(2.31) solved for q_e)."""
    ctx, row = drums.context(DPS), TABLE4[case]
    half = ctx.mpf(10) ** -len(printed.split(".")[1]) / 2
    qe_star = slump.avalanche(TABLE4_SF, dps=DPS).qe.value
    q1 = drums.scales(row, TABLE4_CHI, 1, g, DPS).Q.value
    tan_c = ctx.tan(ctx.mpf(row["theta_c"]) * ctx.pi / 180)
    ends = []
    for angle in (ctx.mpf(printed) - half, ctx.mpf(printed) + half):
        Se = (ctx.tan(angle * ctx.pi / 180) - tan_c) / ctx.mpf(TABLE4_SF)
        ends.append(qe_star * q1 * Se)
    return tuple(ends)


def model_peak_rate(case):
    """The model's (dθ/dt)_e (deg/s, an Estimate) of a Table 3 case: −8 q_e* (2.33) times
    the rate scale cos²θ_c S_e/T (§2.2), S_f* = 1/Θ_e, S_e from the mean θ_f."""
    row = TABLE3[case]
    sf = 1 / Fraction(row["Theta_e"])
    Se = drums.slope_scale(row, row["theta_f"], sf, DPS)
    scale = _estimate(drums.scales(row, TABLE3_CHI, Se, dps=DPS).dtheta)
    return _estimate(slump.avalanche(sf, dps=DPS).qe) * -8 * scale


def rotation_ratio(case, rate):
    """100 Ω/(−rate) in percent (rate in deg/s, an Estimate or a printed string)."""
    ctx = drums.context(DPS)
    rate = _decimal(ctx, rate) if isinstance(rate, str) else rate
    return _decimal(ctx, TABLE3[case]["Omega"]) * 100 / -rate


def entries():
    out = []
    for case, row in TABLE4.items():
        for label, g in GRAVITY.items():
            out.append(entry("5", case, "theta_f from q_e", label, failure_angle(case, g),
                             row["theta_f"], "deg"))
    for case, printed in ROTATION_RATIO_PERCENT.items():
        out.append(entry("5", case, "Omega / -(dtheta/dt)_e", "Table 3 rate",
                         rotation_ratio(case, TABLE3[case]["rate_e"]), printed, "%"))
        out.append(entry("5", case, "Omega / -(dtheta/dt)_e", "model rate",
                         rotation_ratio(case, model_peak_rate(case)), printed, "%"))
    return out


main, status = table_commands(__doc__, "table5", "Table 5: §5.2, the inverse step and the "
                              "rotation-rate ratios", entries, case_label="case")

if __name__ == "__main__":
    raise SystemExit(main())
