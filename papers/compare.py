"""Rounding a computed value the way the paper printed it, and writing the tables."""

import argparse
import csv
from dataclasses import asdict, dataclass
from pathlib import Path

import mpmath


@dataclass(frozen=True)
class Entry:
    """One table cell: our value rounded as printed, the printed value and the difference."""

    table: str
    sf: str
    quantity: str
    mode: str
    ours: str
    ours_rounded: str
    printed: str
    difference: str
    agrees: bool


def decimals(printed):
    return len(printed.split(".")[1]) if "." in printed else 0


def rounded(value, printed):
    """``value`` rounded to the number of decimals of ``printed`` ("-0.0000" style kept)."""
    if printed == "inf":
        return "inf" if value == mpmath.inf else mpmath.nstr(value, 8)
    places = decimals(printed)
    text = f"{float(mpmath.nint(value * 10**places)) / 10**places:.{places}f}"
    if printed.startswith("-") and text.lstrip("-") == printed.lstrip("-"):
        return printed
    return text


def entry(table, sf, quantity, mode, value, printed):
    if value is None or printed is None:
        shown = "—" if value is None else mpmath.nstr(value, 10)
        return Entry(table, sf, quantity, mode, shown, shown, printed or "—", "",
                     value is None and printed is None)
    r = rounded(value, printed)
    diff = "" if printed == "inf" else mpmath.nstr(value - mpmath.mpf(printed), 3)
    return Entry(table, sf, quantity, mode, mpmath.nstr(value, 10), r, printed, diff,
                 r == printed)


def write(entries, out_dir, stem, title):
    """CSV and Markdown versions of ``entries`` in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = [asdict(e) for e in entries]
    with open(out / f"{stem}.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    head = "| S_f* | quantity | mode | ours | ours (rounded) | printed | difference | agrees |"
    lines = [f"# {title}", "", head, "|" + "---|" * 8]
    lines += [f"| {e.sf} | {e.quantity} | {e.mode} | {e.ours} | {e.ours_rounded} | {e.printed} "
              f"| {e.difference} | {'yes' if e.agrees else '**no**'} |" for e in entries]
    (out / f"{stem}.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out / f"{stem}.csv"


def table_main(argv, doc, stem, title, entries, default_dps):
    """Command line of a table module: ``--out DIR --dps D``; writes and summarises."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--dps", type=int, default=default_dps)
    args = parser.parse_args(argv)
    rows = entries(args.dps)
    path = write(rows, args.out, stem, title)
    for mode in sorted({e.mode for e in rows}):
        sub = [e for e in rows if e.mode == mode]
        print(f"{stem} ({mode}): {sum(e.agrees for e in sub)}/{len(sub)} entries agree "
              "to the printed digits")
    print(f"wrote {path}")
    return 0
