"""Argument types and number formatting shared by the commands."""

import json
import math

import mpmath
from slump.eigen.errors import InputError
from slump.eigen.validate import DPS_MAX, DPS_MIN
from slump.series.text_table import table_text


def add_sf(parser):
    parser.add_argument("--sf", required=True, help="failure slope S_f* (decimal string)")


def add_dps(parser, default):
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--dps", type=int, default=None,
                       help=f"significant digits, {DPS_MIN}..{DPS_MAX} (default {default})")
    group.add_argument("--rtol", type=float, default=None,
                       help="target relative accuracy instead of --dps (path chosen for it)")
    parser.set_defaults(default_dps=default)


def digits(args, ctx_dps):
    """Digits to print: --dps, or enough for --rtol, or the path's precision."""
    if args.dps is not None:
        return args.dps
    if args.rtol is not None:
        return max(6, min(ctx_dps, math.ceil(-math.log10(args.rtol)) + 2))
    return args.default_dps


def parse_times(text):
    """``"0.3,1,2"`` -> list of decimal strings; an InputError for anything else."""
    items = [item.strip() for item in text.split(",") if item.strip()]
    for item in items:
        try:
            value = mpmath.mpf(item)
        except (ValueError, TypeError) as exc:
            raise InputError(f"--at: {item!r} is not a number") from exc
        if not mpmath.isfinite(value):
            raise InputError(f"--at: {item!r} is not finite")
    if not items:
        raise InputError("--at needs at least one time")
    return items


def num(value, dps):
    """A real number as a decimal string with ``dps`` significant digits."""
    if value is None:
        return None
    if value == mpmath.inf:
        return "inf"
    return mpmath.nstr(mpmath.re(value), dps, strip_zeros=False)


def cnum(value, dps):
    return {"re": num(mpmath.re(value), dps), "im": num(mpmath.im(value), dps)}


def err(estimate):
    return None if estimate is None else mpmath.nstr(mpmath.mpmathify(estimate.error), 3)


def emit(obj):
    print(json.dumps(obj, indent=1))


def table(rows, header):
    """Print a plain aligned text table."""
    print(table_text(rows, header))
