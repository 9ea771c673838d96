"""One name per quantity: the spelling, units and long name of everything slump reports.

Each output name is spelled once, here, and every output takes it from here: Python
attributes and sample columns, DataFrame columns, JSON keys, CSV headers and netCDF
variables (with ``units`` and ``long_name`` attributes in the CF conventions).  The
absolute error of a quantity ``x`` is ``x_error`` everywhere (:func:`error_of`); the real
and imaginary parts of a complex one in a CSV file are ``x_re``, ``x_im``
(:func:`parts_of`).  A test scans the writers for names spelled anywhere else.

Dimensionless quantities are those of the paper's scaling (2.32): their unit is ``"1"``
(CF).  Physical quantities (scenes, paper §5) carry the ASCII unit of the JSON output.

>>> QUANTITIES[S].long_name
'free-surface slope S* = (tan θ − tan θ_c)/S_e'
>>> error_of(S), parts_of(LAMBDA)
('S_error', ('lambda_re', 'lambda_im'))
"""

from dataclasses import dataclass

#: the unit of a dimensionless number (CF conventions).
DIMENSIONLESS = "1"
#: suffix of the column or key holding a quantity's absolute error.
ERROR_SUFFIX = "_error"
#: suffixes of the real and imaginary parts of a complex quantity in a CSV file.
RE_SUFFIX, IM_SUFFIX = "_re", "_im"

# --- the names ------------------------------------------------------------------------
# inputs, coordinates, labels
SF, SF_FROM, SF_TO, POINTS = "sf", "sf_from", "sf_to", "points"
T, Y, ETA, N, STAGE = "t", "y", "eta", "n", "stage"
REGIME, VARIANT = "regime", "variant"
# the state of the layer
S, H, Q, GAMMA_B, U_S, U = "S", "h", "q", "gamma_b", "u_s", "u"
#: the inclination θ (deg) of the free surface in physical units (the column a scene's or a
#: figure's tables name with its own unit; not a quantity of the dimensionless vocabulary).
THETA = "theta"
# milestones of one avalanche
HE, TE, QE, TD, SD, QD, PHI, PSI, TA, SA = (
    "he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")
# the eigenproblem
LAMBDA, C, CPRIME = "lambda", "C", "Cprime"
SF_CRIT, LAMBDA_CRIT, HE_CRIT, PUISEUX = "sf_crit", "lambda_crit", "he_crit", "puiseux"
COUNT, COUNT_PROVEN, CONTOUR, CENTRE, RADIUS = (
    "count", "count_proven", "contour", "centre", "radius")
MODES, PROVEN, ITERATIONS, CERTIFIED = "modes", "proven", "iterations", "certified"
# a comparison of the direct solver with the semi-analytic solution (verify)
NAME, DIRECT, SEMI_ANALYTIC = "name", "direct", "semi_analytic"
DIFFERENCE, COMBINED_ERROR, WITHIN_ERROR = "difference", "combined_error", "within_error"


@dataclass(frozen=True)
class Quantity:
    """``name`` (the one spelling), ``long_name`` (what it is, with the paper's symbol),
    ``units`` (``"1"`` when dimensionless) and ``equation`` (where the paper defines it)."""

    name: str
    long_name: str
    units: str = DIMENSIONLESS
    equation: str = ""

    def attrs(self):
        """CF attributes: ``units`` (empty for a label such as the stage) and ``long_name``."""
        return {"units": self.units, "long_name": self.long_name}


def _table(*quantities):
    return {q.name: q for q in quantities}


#: every quantity slump reports, by its one name.
QUANTITIES = _table(
    # inputs and coordinates
    Quantity(SF, "failure slope S_f*", equation="(2.32)"),
    Quantity(T, "time since failure t*", equation="(2.32)"),
    Quantity(Y, "depth below the free surface y*", equation="(2.32)"),
    Quantity(ETA, "relative depth η = y*/h*", equation="(3.19)"),
    Quantity(N, "root index n"),
    Quantity(STAGE, "stage of the avalanche (entrainment, bypass, detrainment, rest)", ""),
    # the state of the layer
    Quantity(S, "free-surface slope S* = (tan θ − tan θ_c)/S_e", equation="(2.32)"),
    Quantity(H, "flowing-layer thickness h*", equation="(2.32)"),
    Quantity(Q, "discharge q* = ∫ u* dy* over the layer", equation="(2.33)"),
    Quantity(GAMMA_B, "basal shear rate γ_b* = −∂u*/∂y* at y* = h*", equation="(2.36)"),
    Quantity(U_S, "surface velocity u_s* = u*(0, t*)", equation="(2.34)"),
    Quantity(U, "velocity u*(y*, t*)", equation="(2.34)"),
    # milestones of one avalanche
    Quantity(HE, "thickness at the end of entrainment h_e*", equation="(3.7)"),
    Quantity(TE, "end of entrainment t_e*", equation="(3.16)"),
    Quantity(QE, "discharge at the end of entrainment q_e*", equation="(3.9)"),
    Quantity(TD, "onset of detrainment t_d*", equation="(3.27)"),
    Quantity(SD, "slope at the onset of detrainment S_d*", equation="(3.22)"),
    Quantity(QD, "discharge at the onset of detrainment q_d*", equation="(3.26)"),
    Quantity(PHI, "shape factor φ of the profile at t_d*", equation="(3.35)"),
    Quantity(PSI, "shape factor ψ of the profile at t_d*", equation="(3.35)"),
    Quantity(TA, "arrest time t_a*", equation="(3.32), (3.36), (3.37)"),
    Quantity(SA, "slope at arrest S_a*", equation="(3.32), (3.36), (3.37)"),
    # the eigenproblem
    Quantity(LAMBDA, "root λ_n of K(λ) = 0", equation="(3.25)"),
    Quantity(C, "bypass coefficient C_n", equation="(3.28)"),
    Quantity(CPRIME, "bypass coefficient C'_n", equation="(3.28)"),
    Quantity(SF_CRIT, "critical failure slope S_f,crit* (λ_1 = λ_2)", equation="§3.2"),
    Quantity(LAMBDA_CRIT, "double root λ_c at critical damping", equation="§3.2"),
    Quantity(HE_CRIT, "thickness h_e* at critical damping", equation="(3.7)"),
)

#: the milestones of one avalanche, in the order of the paper's Table 2.
MILESTONES = (HE, TE, QE, TD, SD, QD, PHI, PSI, TA, SA)
#: the state of the layer at one time (a State, a sample row, a reference series row).
STATE = (S, H, Q, GAMMA_B, U_S)
#: the quantities of one root (complex).
MODE = (LAMBDA, C, CPRIME)
#: what the critical point reports.
CRITICAL = (SF_CRIT, LAMBDA_CRIT, HE_CRIT)
#: the Puiseux coefficients of λ_{1,2} about the double root.
PUISEUX_COEFFICIENTS = ("a", "b", "c")
#: the fields of one milestone compared by ``verify``.
AGREEMENT = (NAME, DIRECT, DIRECT + ERROR_SUFFIX, SEMI_ANALYTIC, SEMI_ANALYTIC + ERROR_SUFFIX,
             DIFFERENCE, COMBINED_ERROR, WITHIN_ERROR)

#: names of earlier file formats, read back as the names above (old tables, references).
OLD_NAMES = {"S_err": "S_error", "h_err": "h_error", "q_err": "q_error",
             "gamma_b_err": "gamma_b_error", "u_s_err": "u_s_error", "u_err": "u_error",
             "S_f": SF, "gamma": GAMMA_B, "u_surface": U_S}


def error_of(name):
    """The name of the absolute error of quantity ``name`` (``S`` -> ``S_error``)."""
    if name not in QUANTITIES:
        raise KeyError(f"no quantity named {name!r}")
    return name + ERROR_SUFFIX


def parts_of(name):
    """The CSV names of the real and imaginary parts of the complex quantity ``name``."""
    if name not in QUANTITIES:
        raise KeyError(f"no quantity named {name!r}")
    return name + RE_SUFFIX, name + IM_SUFFIX


def attrs(name):
    """CF attributes of quantity ``name``, or of the error of one (``S_error``)."""
    if name.endswith(ERROR_SUFFIX) and name[: -len(ERROR_SUFFIX)] in QUANTITIES:
        q = QUANTITIES[name[: -len(ERROR_SUFFIX)]]
        return {**q.attrs(), "long_name": f"absolute error of the {q.long_name}"}
    return QUANTITIES[name].attrs()


def current(name):
    """The name of today's vocabulary for a name of an earlier file format."""
    return OLD_NAMES.get(name, name)
