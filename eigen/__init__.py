"""Roots λ_n of the bypass root condition K(λ) = 0 (paper (3.25)), in arbitrary precision."""

from .kfunc import KFunction
from .roots import Root, RootSet, find_roots

__all__ = ["KFunction", "Root", "RootSet", "find_roots"]
