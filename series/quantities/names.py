"""One name per quantity: the spelling, units and long name of everything slump reports.

Each :class:`Quantity` is spelled once here and every output takes it from here: Python
attributes and sample columns, DataFrame columns, JSON keys, CSV headers and netCDF
variables (with ``units`` and ``long_name`` attributes in the CF conventions).  The
absolute error of a quantity ``x`` is ``x_error`` everywhere (:func:`error_of`).

Dimensionless quantities are those of the paper's scaling (2.32): their unit is ``"1"``
(CF).  Physical quantities (scenes, paper §5) carry the ASCII unit of the JSON output.

>>> QUANTITIES["S"].long_name
'free-surface slope S* = (tan θ − tan θ_c)/S_e'
>>> error_of("S")
'S_error'
"""

from dataclasses import dataclass

#: the unit of a dimensionless number (CF conventions).
DIMENSIONLESS = "1"
#: suffix of the column or key holding a quantity's absolute error.
ERROR_SUFFIX = "_error"


@dataclass(frozen=True)
class Quantity:
    """``name`` (the one spelling), ``long_name`` (what it is, with the paper's symbol),
    ``units`` (``"1"`` when dimensionless) and ``equation`` (where the paper defines it)."""

    name: str
    long_name: str
    units: str = DIMENSIONLESS
    equation: str = ""

    def attrs(self):
        """CF attributes: ``units`` and ``long_name``."""
        return {"units": self.units, "long_name": self.long_name}


def _table(*quantities):
    return {q.name: q for q in quantities}


#: every quantity slump reports, by its one name.
QUANTITIES = _table(
    # inputs and coordinates
    Quantity("sf", "failure slope S_f*", equation="(2.32)"),
    Quantity("t", "time since failure t*", equation="(2.32)"),
    Quantity("y", "depth below the free surface y*", equation="(2.32)"),
    Quantity("eta", "relative depth η = y*/h*", equation="(3.19)"),
    Quantity("n", "root index n"),
    Quantity("stage", "stage of the avalanche (entrainment, bypass, detrainment, rest)", ""),
    # the state of the layer
    Quantity("S", "free-surface slope S* = (tan θ − tan θ_c)/S_e", equation="(2.32)"),
    Quantity("h", "flowing-layer thickness h*", equation="(2.32)"),
    Quantity("q", "discharge q* = ∫ u* dy* over the layer", equation="(2.33)"),
    Quantity("gamma_b", "basal shear rate γ_b* = −∂u*/∂y* at y* = h*", equation="(2.36)"),
    Quantity("u_s", "surface velocity u_s* = u*(0, t*)", equation="(2.34)"),
    Quantity("u", "velocity u*(y*, t*)", equation="(2.34)"),
    # milestones of one avalanche
    Quantity("he", "thickness at the end of entrainment h_e*", equation="(3.7)"),
    Quantity("te", "end of entrainment t_e*", equation="(3.16)"),
    Quantity("qe", "discharge at the end of entrainment q_e*", equation="(3.9)"),
    Quantity("td", "onset of detrainment t_d*", equation="(3.27)"),
    Quantity("Sd", "slope at the onset of detrainment S_d*", equation="(3.22)"),
    Quantity("qd", "discharge at the onset of detrainment q_d*", equation="(3.26)"),
    Quantity("phi", "shape factor φ of the profile at t_d*", equation="(3.35)"),
    Quantity("psi", "shape factor ψ of the profile at t_d*", equation="(3.35)"),
    Quantity("ta", "arrest time t_a*", equation="(3.32), (3.36), (3.37)"),
    Quantity("Sa", "slope at arrest S_a*", equation="(3.32), (3.36), (3.37)"),
    # the eigenproblem
    Quantity("lambda", "root λ_n of K(λ) = 0", equation="(3.25)"),
    Quantity("C", "bypass coefficient C_n", equation="(3.28)"),
    Quantity("Cprime", "bypass coefficient C'_n", equation="(3.28)"),
    Quantity("sf_crit", "critical failure slope S_f,crit* (λ_1 = λ_2)", equation="§3.2"),
    Quantity("lambda_crit", "double root λ_c at critical damping", equation="§3.2"),
    Quantity("he_crit", "thickness h_e* at critical damping", equation="(3.7)"),
)


def error_of(name):
    """The name of the absolute error of quantity ``name`` (``S`` -> ``S_error``)."""
    if name not in QUANTITIES:
        raise KeyError(f"no quantity named {name!r}")
    return name + ERROR_SUFFIX
