"""slump: reference solutions of the continuum model of discrete granular avalanches.

The repository root is this package: ``slump.symbolic`` (SymPy derivations),
``slump.eigen`` (the eigenproblem), ``slump.series`` (the avalanche through its
stages) and ``slump.papers`` (the paper's tables and figures, the cost report).
"""

__version__ = "0.2.0"
