"""Values printed in the paper (as strings, digits as printed).

Source: the paper in ``shared/paper``: Table 1 ("First calculated roots λ_n and
coefficients C_n of the bypass series solution"), Table 2 ("Calculated solution
properties for selected values of S_f*"), Table 3 ("Test conditions and model
parameters determined from inclination history data"), Table 4 ("Test conditions and
avalanche event parameters for the velocity profiles obtained by Kasper et al. (2021)")
and the statements of §5.2.  A complex entry "a ± bi" is stored as (a, b); for λ_{1,2}
the + sign belongs to λ_1.  Units: mm, deg, deg/s, s, mm²/s.
"""

from slump.series.quantities import names

SF = ("1.4", "2.2", "3.0", "3.8", "4.6")

TABLE1 = {
    "1.4": {"lambda1": "0.9497", "lambda2": "3.714", "lambda3": "33.16",
            "C1": "1.0690", "C2": "-0.0689", "C3": "-0.0000"},
    "2.2": {"lambda1": ("1.0531", "2.2412"), "lambda3": "14.50",
            "C1": ("0.5004", "0.4359"), "C3": "-0.0008"},
    "3.0": {"lambda1": ("0.7565", "2.7199"), "lambda3": "9.82",
            "C1": ("0.5028", "0.9137"), "C3": "-0.0056"},
    "3.8": {"lambda1": ("0.6284", "3.0203"), "lambda3": "7.57",
            "C1": ("0.5096", "1.3494"), "C3": "-0.0187"},
    "4.6": {"lambda1": ("0.5597", "3.2546"), "lambda3": "6.21",
            "C1": ("0.5221", "1.7721"), "C3": "-0.0431"},
}

#: the columns of Table 2, by their names in the vocabulary (the avalanche's attributes).
TABLE2_COLUMNS = (names.TE, names.QE, names.TD, names.SD, names.QD, names.PHI, names.PSI,
                  names.TA, names.SA)

TABLE2 = {
    "1.4": dict(zip(TABLE2_COLUMNS, ("1.016", "0.095", None, None, None, None, None, "inf", "0"))),
    "2.2": dict(zip(TABLE2_COLUMNS, ("0.772", "0.375", "1.547", "-0.453", "0.045", "1.57", "3.70",
                                     "1.692", "-0.474"))),
    "3.0": dict(zip(TABLE2_COLUMNS, ("0.680", "0.709", "1.197", "-1.109", "0.191", "1.55", "3.59",
                                     "1.391", "-1.228"))),
    "3.8": dict(zip(TABLE2_COLUMNS, ("0.625", "1.080", "1.034", "-1.711", "0.406", "1.52", "3.44",
                                     "1.255", "-2.000"))),
    "4.6": dict(zip(TABLE2_COLUMNS, ("0.587", "1.479", "0.935", "-2.279", "0.659", "1.49", "3.29",
                                     "1.169", "-2.777"))),
}

#: Table 3: the three test cases of §5 (θ_f is the mean of "mean ± std").  Sources:
#: Fischer et al. (2008) (case 1), Balmforth & McElwaine (2018) (case 2), Kasper et
#: al. (2021) (case 3a).  ``colour`` is the paper's colour of each source (figs 9, 10).
TABLE3 = {
    "case1": {"L": "500", "W": "50", "D": "1", "Omega": "0.018", "theta_f": "25.1",
              "theta_f_std": "0.3", "theta_c": "23.7", "Theta_e": "0.45", "te_tf": "0.83",
              "rate_e": "-1.8", "Theta_a": "-0.22", "ta_tf": "1.96",
              "source": "Fischer et al. (2008)", "colour": "tab:blue"},
    "case2": {"L": "287", "W": "110", "D": "3", "Omega": "0.23", "theta_f": "27.6",
              "theta_f_std": "0.4", "theta_c": "26.4", "Theta_e": "0.27", "te_tf": "0.92",
              "rate_e": "-1.9", "Theta_a": "-0.53", "ta_tf": "1.91",
              "source": "Balmforth & McElwaine (2018)", "colour": "m"},
    "case3a": {"L": "118", "W": "22", "D": "2.5", "Omega": "3.0", "theta_f": "29.3",
               "theta_f_std": "1.4", "theta_c": "26.2", "Theta_e": "0.37", "te_tf": "0.37",
               "rate_e": "-8.4", "Theta_a": "-0.31", "ta_tf": "0.77",
               "source": "Kasper et al. (2021)", "colour": "tab:green"},
}
#: χ of §5.1 for Table 3 (the reference value χ ≈ 1).
TABLE3_CHI = "1"

#: Table 4: Kasper et al. (2021) velocity-profile runs; S_f* = 2.70 and χ = 0.95 (§5.2).
#: ``colour``: the paper's Fig. 11 colour of each grain diameter.
TABLE4 = {
    "case3a": {"L": "118", "W": "22", "D": "2.5", "Omega": "3.0", "theta_c": "26.2",
               names.QE: "1525", "theta_f": "33.9", "colour": "m"},
    "case3b": {"L": "118", "W": "22", "D": "4", "Omega": "3.0", "theta_c": "27.9",
               names.QE: "2670", "theta_f": "39.3", "colour": "tab:blue"},
    "case3c": {"L": "118", "W": "22", "D": "6", "Omega": "3.0", "theta_c": "29.9",
               names.QE: "4280", "theta_f": "45.2", "colour": "tab:green"},
}
TABLE4_SF = "2.70"
TABLE4_CHI = "0.95"

#: §5.2: "the drum rotation rate Ω is only approximately 1% of the peak slope relaxation
#: rate -(dθ/dt)_e ... the corresponding ratios are, respectively, 12% and 36%".
ROTATION_RATIO_PERCENT = {"case1": "1", "case2": "12", "case3a": "36"}

#: §5.2, Fig. 10(d-f): the failure angles of the two events of Fischer et al. (2008).
FISCHER_EVENTS = ("25.64", "24.70")
