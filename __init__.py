"""slump: reference solutions of the continuum model of discrete granular avalanches.

>>> import slump
>>> av = slump.avalanche("3.0", dps=20)
>>> av.regime
'underdamped'

The functions here are the Python API (:mod:`slump.series.app.api`); the subpackages are
``slump.symbolic`` (SymPy derivations), ``slump.eigen`` (the eigenproblem),
``slump.series`` (the avalanche through its stages) and ``slump.papers`` (the
paper's tables and figures, and the cost report).  The repository root is this
package.
"""

from importlib import metadata

from slump.eigen.accuracy import Accuracy
from slump.eigen.errors import CheckFailed, InputError, SlumpError
from slump.eigen.estimate import Estimate
from slump.series.app.api import avalanche, critical, roots, scene, table, verify

__version__ = metadata.version("slump")

__all__ = ["Accuracy", "CheckFailed", "Estimate", "InputError", "SlumpError", "avalanche",
           "critical", "roots", "scene", "table", "verify", "__version__"]
