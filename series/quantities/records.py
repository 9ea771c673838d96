"""JSON records of computed quantities, by the enclosure rule.

A quantity prints as ``{"value": v, "error": e}`` (complex: ``{"re", "im", "error"}``)
where v is the computed value rounded to a number of significant digits and e covers
the estimated error *plus* that rounding, rounded up (:func:`slump.eigen.enclose.enclose`):
the truth lies in [v − e, v + e] (for a complex value, within e of v).  A certified
radius r is printed by the same rule about the same printed v (``"radius"``), so the
printed ball contains the proven one.  A dimensional quantity adds ``"unit"`` (ASCII).

How many digits: those asked for (``dps``, or two past the digits of ``rtol``), never
more than one past the first uncertain digit (:func:`~slump.eigen.enclose.meaningful_digits`).
An infinite value (t_a* of an overdamped avalanche) prints as ``"inf"`` with error
``"0"``; a NaN is never printed (it raises CheckFailed).

Every command's ``--json`` output is one :func:`envelope`: the slump version, the
command, the inputs exactly as given, the accuracy (dps or rtol, backend, certified or
not) and the command's result; it validates against ``schema.json``.
"""

import json
import math
import numbers
from importlib import metadata

from slump.eigen.enclose import enclose, enclose_complex, meaningful_digits
from slump.eigen.errors import CheckFailed

FORMAT = "slump-output"
FORMAT_VERSION = 1
#: digits printed beyond those an rtol asks for (so the rounding stays below rtol/10).
RTOL_EXTRA_DIGITS = 2


def version():
    """The installed slump version (package metadata)."""
    return metadata.version("slump")


def asked_digits(accuracy):
    """Significant digits printed for an :class:`~slump.eigen.accuracy.Accuracy`: its
    ``dps``, or for an rtol two digits past it (at most ``dps``)."""
    if accuracy.rtol is None:
        return accuracy.dps
    return min(accuracy.dps, math.ceil(-math.log10(accuracy.rtol)) + RTOL_EXTRA_DIGITS)


def _parts(value):
    """(real, imaginary or None) of a real or complex number of any numeric type."""
    if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
        return value.real, value.imag
    if hasattr(value, "imag") and not isinstance(value, numbers.Real):  # mpc and friends
        return value.real, value.imag
    return value, None


_MPF_SPECIAL = {-123: "nan", -456: "inf", -789: "-inf"}  # mpmath's (0, 0, exp, bc) codes


def _kind(x):
    """"finite", "inf", "-inf" or "nan" of a real number of any type (an mpf beyond the
    float range is finite)."""
    raw = getattr(x, "_mpf_", None)
    if raw is not None:
        _, man, exp, _ = raw
        return "finite" if man or not exp else _MPF_SPECIAL[exp]
    try:
        f = float(x)
    except OverflowError:  # an int or Fraction beyond the float range
        return "finite"
    if math.isnan(f):
        return "nan"
    return "finite" if math.isfinite(f) else ("inf" if f > 0 else "-inf")


def quantity(value, error, digits, *, radius=None, unit="", complex_=False):
    """The record of ``value`` with absolute ``error`` printed to at most ``digits``
    significant digits; ``radius`` adds a certified radius, ``unit`` a unit;
    ``complex_`` prints a real value as a complex one (im = 0)."""
    re, im = _parts(value)
    kinds = {_kind(re)} | ({_kind(im)} if im is not None else set())
    for what, x in (("error", error), ("certified radius", radius)):
        if x is not None and _kind(x) != "finite":
            raise CheckFailed(f"the {what} of {value!r} is not finite")
    if kinds == {"finite"}:
        d = max(1, min(digits, meaningful_digits(abs(value), error)))
        if complex_ or im is not None:
            parts = (re, 0 if im is None else im)
            record = enclose_complex(*parts, error, d)
            if radius is not None:
                record["radius"] = enclose_complex(*parts, radius, d)["error"]
        else:
            record = enclose(value, error, d)
            if radius is not None:
                record["radius"] = enclose(value, radius, d)["error"]
    elif im is None and not complex_ and kinds <= {"inf", "-inf"} and error == 0:
        record = {"value": kinds.pop(), "error": "0"}
    else:
        raise CheckFailed(f"a computed value is not finite: {value!r} ± {error!r}")
    if unit:
        if not unit.isascii():
            raise ValueError(f"units are ASCII, got {unit!r}")
        record["unit"] = unit
    return record


def estimate(est, digits, *, radius=None, unit=None, complex_=False):
    """The record of an :class:`~slump.eigen.estimate.Estimate` (None stays None)."""
    if est is None:
        return None
    return quantity(est.value, est.error, digits, radius=radius,
                    unit=getattr(est, "unit", "") if unit is None else unit,
                    complex_=complex_)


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


def shown(record):
    """``v ± e unit`` (or ``(re + im i) ± e``) of a record, for the text output."""
    if record is None:
        return "-"
    if "re" in record and float(record["im"]) == 0:
        text = f"{record['re']} ± {record['error']}"
    elif "re" in record:
        sign = "" if record["im"].startswith("-") else "+"
        text = f"({record['re']} {sign}{record['im']}i) ± {record['error']}"
    else:
        text = f"{record['value']} ± {record['error']}"
    if "radius" in record:
        text += f" (radius {record['radius']})"
    return f"{text} {record['unit']}" if "unit" in record else text
