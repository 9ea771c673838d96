"""The quantities every layer reports: how each prints as a JSON record.

:mod:`.records` turns estimates into the JSON shapes of the shipped schema
(``{"value", "error"}``, complex ``{"re", "im", "error"}``, ``"radius"`` where certified,
``"unit"`` where dimensional), every number a decimal string printed by the enclosure
rule of :mod:`slump.eigen.enclose`, and wraps a command's result in one envelope.  It sits
below every other part of :mod:`slump.series`, so each may use it.
"""
