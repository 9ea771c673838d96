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

``import slump`` loads nothing but this file: each name below is imported the first time
it is used (PEP 562), so that the package and the ``slump`` command start fast.
"""

from importlib import import_module as _import_module
from typing import TYPE_CHECKING as _TYPE_CHECKING

#: public name -> the module it comes from.
_FACE = {
    "Accuracy": "slump.eigen.accuracy",
    "CheckFailed": "slump.eigen.errors",
    "InputError": "slump.eigen.errors",
    "SlumpError": "slump.eigen.errors",
    "Estimate": "slump.eigen.estimate",
    "avalanche": "slump.series.app.api",
    "critical": "slump.series.app.api",
    "read_table": "slump.series.app.api",
    "roots": "slump.series.app.api",
    "scene": "slump.series.app.api",
    "scenes": "slump.series.app.api",
    "table": "slump.series.app.api",
    "verify": "slump.series.app.api",
}

__all__ = ["Accuracy", "CheckFailed", "Estimate", "InputError", "SlumpError", "avalanche",
           "critical", "read_table", "roots", "scene", "scenes", "table", "verify",
           "__version__"]

if _TYPE_CHECKING:  # what type checkers and IDEs see; at run time the names come lazily
    from slump.eigen.accuracy import Accuracy
    from slump.eigen.errors import CheckFailed, InputError, SlumpError
    from slump.eigen.estimate import Estimate
    from slump.series.app.api import (
        avalanche,
        critical,
        read_table,
        roots,
        scene,
        scenes,
        table,
        verify,
    )

    __version__: str


def __getattr__(name):
    if name == "__version__":
        from importlib import metadata

        value = metadata.version("slump")
    elif name in _FACE:
        value = getattr(_import_module(_FACE[name]), name)
    else:
        raise AttributeError(f"module 'slump' has no attribute {name!r}")
    globals()[name] = value  # looked up once
    return value


def __dir__():
    return sorted({*globals(), *__all__})
