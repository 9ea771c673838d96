"""SymPy derivations of the closed forms of the avalanche model (paper §3).

The derivation modules (:mod:`symbolic.entrainment`, :mod:`symbolic.bypass`,
:mod:`symbolic.detrainment`) import SymPy and are the single source of every
formula.  :mod:`symbolic.codegen` prints them into :mod:`symbolic.generated`,
plain Python that the numerics import without SymPy.
"""
