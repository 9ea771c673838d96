"""Values printed in the paper's Tables 1 and 2 (as strings, digits as printed).

Source: the paper in ``shared/paper``, Table 1 ("First calculated roots λ_n and
coefficients C_n of the bypass series solution") and Table 2 ("Calculated
solution properties for selected values of S_f*").  A complex entry "a ± bi"
is stored as (a, b); for λ_{1,2} the + sign belongs to λ_1.
"""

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

TABLE2_COLUMNS = ("te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")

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
