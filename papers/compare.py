"""A computed value against the value the paper printed, one table cell at a time.

Each cell (:class:`Entry`) holds our value with its error estimate, our value rounded
the way the paper printed it, the printed value, the difference and whether they agree
to the printed digits.  Rounding is exact (half-even on the binary value) and must be
decided by the error: a value whose error interval straddles a rounding boundary raises
:class:`~slump.eigen.errors.CheckFailed` instead of claiming an agreement.
"""

import argparse
import csv
from dataclasses import asdict, dataclass
from fractions import Fraction
from pathlib import Path

from slump.eigen.enclose import enclose, format_error, to_fraction
from slump.eigen.errors import CheckFailed
from slump.series.quantities import names

#: significant digits of the "ours" column.
DIGITS = 10


@dataclass(frozen=True)
class Entry:
    """One table cell: ours (with its error), ours rounded as printed, printed, difference."""

    table: str
    case: str
    quantity: str
    variant: str
    unit: str
    ours: str
    error: str
    ours_rounded: str
    printed: str
    difference: str
    agrees: bool


def decimals(printed):
    """Decimal places of a printed number ("-0.0000" -> 4, "2670" -> 0)."""
    return len(printed.split(".")[1]) if "." in printed else 0


def _is_inf(value):
    try:
        return value == float("inf")
    except TypeError:
        return False


def round_as(value, places):
    """The exact binary ``value`` rounded half-even to ``places`` decimals, as text."""
    q = round(to_fraction(value) * 10**places)
    sign = "-" if q < 0 else ""
    digits = str(abs(q)).rjust(places + 1, "0")
    return sign + (digits[:-places] + "." + digits[-places:] if places else digits)


def rounded(value, printed, error=0):
    """``value`` rounded to the decimals of ``printed`` ("-0.0000" style kept).

    Raises CheckFailed when ``value - error`` and ``value + error`` round differently
    (the agreement would not be decided by the computation)."""
    if printed == "inf":
        return "inf" if _is_inf(value) else enclose(value, 0, DIGITS)["value"]
    places = decimals(printed)
    text = round_as(value, places)
    if error:
        x, e = to_fraction(value), to_fraction(error)
        if {round_as(x - e, places), round_as(x + e, places)} != {text}:
            raise CheckFailed(f"{text} (value {enclose(value, error, DIGITS)}) is not decided "
                              f"to {places} decimals by its error")
    if printed.startswith("-") and text.lstrip("-") == printed.lstrip("-"):
        return printed
    return text


def entry(table, case, quantity, variant, estimate, printed, unit=""):
    """The cell for ``estimate`` (an Estimate, a bare number or None) against ``printed``."""
    value = getattr(estimate, "value", estimate)
    error = getattr(estimate, "error", 0)
    if value is None or printed is None:
        shown = "—" if value is None else enclose(value, 0, DIGITS)["value"]
        return Entry(table, case, quantity, variant, unit, shown, "", shown, printed or "—", "",
                     value is None and printed is None)
    r = rounded(value, printed, error)
    if _is_inf(value):
        return Entry(table, case, quantity, variant, unit, "inf", "0", r, printed, "",
                     r == printed)
    diff = float(to_fraction(value) - Fraction(printed))
    return Entry(table, case, quantity, variant, unit, enclose(value, 0, DIGITS)["value"],
                 format_error(error), r, printed, f"{diff:.3g}", r == printed)


def write(entries, out_dir, stem, title, case_label="S_f*"):
    """CSV and Markdown versions of ``entries`` in ``out_dir``; returns both paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = [asdict(e) for e in entries]
    with open(out / f"{stem}.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    head = (f"| {case_label} | quantity | variant | unit | ours | error | ours (rounded) "
            "| printed | difference | agrees |")
    lines = [f"# {title}", "", head, "|" + "---|" * 10]
    lines += [f"| {e.case} | {e.quantity} | {e.variant} | {e.unit} | {e.ours} | {e.error} "
              f"| {e.ours_rounded} | {e.printed} | {e.difference} "
              f"| {'yes' if e.agrees else '**no**'} |" for e in entries]
    (out / f"{stem}.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out / f"{stem}.csv", out / f"{stem}.md"


def agreement(rows):
    """"a/b" agreeing cells per variant of CSV rows (dicts of strings), in first-seen order."""
    counts = {}
    for r in rows:
        good, total = counts.get(r[names.VARIANT], (0, 0))
        counts[r[names.VARIANT]] = (good + (r["agrees"] == "True"), total + 1)
    return {v: f"{g}/{t}" for v, (g, t) in counts.items()}


def summary(out_dir, stem):
    """One line: the agreeing cells of ``stem``.csv per variant."""
    with open(Path(out_dir) / f"{stem}.csv", newline="", encoding="utf-8") as fh:
        counts = agreement(list(csv.DictReader(fh)))
    return ", ".join(f"{v} {c}" for v, c in counts.items()) + " cells agree to the printed digits"


def table_main(argv, doc, stem, title, entries, default_dps=None, case_label="S_f*"):
    """Command line of a table module: ``--out DIR [--dps D]``; writes and summarises."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder (default ./out)")
    if default_dps is not None:
        parser.add_argument("--dps", type=int, default=default_dps,
                            help=f"digits (default {default_dps})")
    args = parser.parse_args(argv)
    rows = entries(args.dps) if default_dps is not None else entries()
    for path in write(rows, args.out, stem, title, case_label):
        print(path)
    print(f"{stem}: {summary(args.out, stem)}")
    return 0


def table_commands(doc, stem, title, entries, default_dps=None, case_label="S_f*"):
    """``main(argv)`` and ``status(out)`` of a table module: its command line
    (:func:`table_main`) and the main job's summary (:func:`summary` of ``stem``)."""
    def main(argv=None):
        return table_main(argv, doc, stem, title, entries, default_dps, case_label)

    def status(out):
        """The one-line summary of the main job."""
        return summary(out, stem)

    main.__doc__ = f"``python -m slump.papers.{stem} [--out DIR]``: {title}."
    return main, status
