"""python-flint's working precision is one process-wide setting: this module guards it.

Ball arithmetic (:mod:`slump.eigen.certify` and every other user of python-flint)
sets the precision only through :func:`workprec`, which holds :data:`FLINT_LOCK`
for the block, so threads computing with balls take turns instead of changing
each other's precision (worker processes each have their own).
"""

import threading
from contextlib import contextmanager

import flint

#: held while flint's precision is set; re-entrant, so nested blocks are allowed.
FLINT_LOCK = threading.RLock()


@contextmanager
def workprec(bits):
    """flint's working precision set to ``bits`` for the block, under :data:`FLINT_LOCK`."""
    with FLINT_LOCK, flint.ctx.workprec(bits):
        yield
