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

#: where each name of the face lives; imported on first use (``import slump`` itself
#: imports nothing, so that ``slump`` starts handling signals before the heavy imports).
_NAMES = {
    "Accuracy": "slump.eigen.accuracy", "CheckFailed": "slump.eigen.errors",
    "InputError": "slump.eigen.errors", "SlumpError": "slump.eigen.errors",
    "Estimate": "slump.eigen.estimate",
    **{name: "slump.series.app.api"
       for name in ("avalanche", "critical", "read_table", "roots", "scene", "scenes",
                    "table", "verify")},
}

__all__ = ["Accuracy", "CheckFailed", "Estimate", "InputError", "SlumpError", "avalanche",
           "critical", "read_table", "roots", "scene", "scenes", "table", "verify",
           "__version__"]


def __getattr__(name):
    if name == "__version__":
        from importlib import metadata

        value = metadata.version("slump")
    elif name in _NAMES:
        from importlib import import_module

        value = getattr(import_module(_NAMES[name]), name)
    else:
        raise AttributeError(f"module 'slump' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *__all__})
