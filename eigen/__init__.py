"""Roots λ_n of the bypass root condition K(λ) = 0 (paper (3.25)), in arbitrary precision.

The names below are imported on first use (PEP 562): ``import slump.eigen.accuracy`` does
not load the root finder and its SciPy dependencies.
"""

from importlib import import_module
from typing import TYPE_CHECKING

_NAMES = {"KFunction": ".kfunc", "Root": ".roots", "RootSet": ".roots", "find_roots": ".roots"}
__all__ = ["KFunction", "Root", "RootSet", "find_roots"]

if TYPE_CHECKING:
    from .kfunc import KFunction
    from .roots import Root, RootSet, find_roots


def __getattr__(name):
    if name not in _NAMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(_NAMES[name], __name__), name)
    globals()[name] = value
    return value
