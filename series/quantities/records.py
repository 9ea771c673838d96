"""JSON records of computed quantities, by the enclosure rule.

A quantity prints as ``{"value": v, "error": e}`` (complex: ``{"re", "im", "error"}``)
where v is the computed value rounded to a number of significant digits and e covers
the estimated error *plus* that rounding, rounded up (:func:`slump.eigen.enclose.record`):
the truth lies in [v − e, v + e] (for a complex value, within e of v).  One error per
number: where the error is a proven radius (a certified result) the record says so with
``"proven": true``.  A dimensional quantity adds ``"unit"`` (ASCII).

How many digits: those asked for (``dps``, or two past the digits of ``rtol``:
:attr:`slump.eigen.accuracy.Accuracy.digits`), never more than one past the first
uncertain digit (:func:`~slump.eigen.enclose.printed_digits`): a 1000-digit S_c prints in
full.  An infinite value (t_a* of an overdamped avalanche) prints as ``"inf"`` with error
``"0"``; a NaN is never printed (it raises CheckFailed).  :func:`shown` is the one line of
text of a record, the same line the Python repr of the Estimate prints.

Every command's ``--json`` output is one :func:`envelope`: the slump version, the
command, the inputs exactly as given, the accuracy (dps or rtol, backend, certified or
not) and the command's result; it validates against ``schema.json``.
"""

import json
import math
from importlib import metadata

from slump.eigen.enclose import record, text
from slump.eigen.errors import CheckFailed

FORMAT = "slump-output"
#: 2: one error per number (``"proven"`` replaces ``"radius"``), one vocabulary of names
#: (:mod:`.names`), complex numbers spelled with ``j``.
FORMAT_VERSION = 2


def version():
    """The installed slump version (package metadata)."""
    return metadata.version("slump")


def asked_digits(accuracy):
    """Significant digits printed for an :class:`~slump.eigen.accuracy.Accuracy`
    (:attr:`~slump.eigen.accuracy.Accuracy.digits`)."""
    return accuracy.digits


def quantity(value, error, digits, *, proven=False, unit="", complex_=False):
    """The record of ``value`` with absolute ``error`` printed to at most ``digits``
    significant digits; ``proven`` marks the error as a proven radius, ``unit`` adds a
    unit; ``complex_`` prints a real value as a complex one (im = 0)."""
    out = record(value, error, digits, complex_=complex_)
    if proven:
        out["proven"] = True
    if unit:
        if not unit.isascii():
            raise ValueError(f"units are ASCII, got {unit!r}")
        out["unit"] = unit
    return out


def estimate(est, digits=None, *, proven=False, unit=None, complex_=False):
    """The record of an :class:`~slump.eigen.estimate.Estimate` (None stays None), to
    ``digits`` (default: the digits the Estimate was asked for)."""
    if est is None:
        return None
    return quantity(est.value, est.error, digits or est.digits, proven=proven,
                    unit=est.unit if unit is None else unit, complex_=complex_)


def number(x):
    """A plain decimal string (shortest repr of the float) for a measured number that
    has no error model (norms, timings, counts of a statistic); NaN and ∞ refused."""
    f = float(x)
    if not math.isfinite(f):
        raise CheckFailed(f"a measured number is not finite: {x!r}")
    return repr(f)


def accuracy_block(accuracy=None, *, certified=False, backend=None):
    """The ``"accuracy"`` member: dps, rtol (decimal string or null), backend, certified."""
    return {"dps": None if accuracy is None else accuracy.dps,
            "rtol": None if accuracy is None or accuracy.rtol is None else repr(accuracy.rtol),
            "backend": backend or (None if accuracy is None else accuracy.backend),
            "certified": bool(certified)}


def envelope(command, inputs, accuracy, result):
    """The one JSON object a command prints with ``--json``."""
    return {"format": FORMAT, "format_version": FORMAT_VERSION, "slump": version(),
            "command": command, "inputs": inputs, "accuracy": accuracy, "result": result}


def dumps(obj, indent=1):
    """JSON text; NaN or ∞ anywhere raise ValueError (they are never written)."""
    return json.dumps(obj, indent=indent, allow_nan=False)


def shown(rec):
    """``v ± e unit`` (or ``(re+imj) ± e``) of a record, for the text output: the line
    ``str()`` of the same Estimate prints; ``-`` for None."""
    if rec is None:
        return "-"
    line = text(rec)
    return f"{line} {rec['unit']}" if "unit" in rec else line
