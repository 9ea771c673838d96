"""The SymPy symbols shared by the derivations (dimensionless, paper §2.3)."""

import sympy as sp

S, Sf = sp.symbols("S Sf", real=True)
h, t, y, eta = sp.symbols("h t y eta", positive=True)
lam, z = sp.symbols("lam z")
phi, psi, ub, w = sp.symbols("phi psi ub w", positive=True)
k = sp.symbols("k", integer=True, nonnegative=True)
x = sp.symbols("x", real=True)


def hyp0f1(b, arg):
    """The confluent limit function 0F1(;b;arg) as a SymPy expression."""
    return sp.hyper([], [b], arg)
