"""Paper Table 4: peak discharge q_e of test cases 3a, 3b, 3c (Kasper et al. 2021 DEM).

Reproduces q_e (mm²/s) from the printed θ_f, θ_c, S_f* = 2.70 and χ = 0.95 by (3.9)
scaled with U·H (2.29), (2.31); the paper matched θ_f to the simulated q_e, so agreement
tests the scales and the inversion of (2.37) (papers.table5 inverts it).

Source: ``slump.scene(CASE)`` (the shipped scenes) (case 3a: its variant "table4"); the
printed values are papers.printed.TABLE4.

Command: ``python -m slump.papers.table4 --out DIR`` (writes table4.csv and table4.md).
Runtime: under a second (closed forms only: no root finding, no integration).
"""


import slump
from slump.series.quantities import names

from .printed import TABLE4
from .table3 import ratio_summary, rows_for, table_main

VARIANTS = {"case3a": "table4"}


def compute():
    rows = []
    for case, row in TABLE4.items():
        result = slump.scene(case, VARIANTS.get(case))
        rows += rows_for(case, result, {"peak_discharge": row[names.QE]})
    return rows


def main(argv=None):
    return table_main(__doc__, compute, "table4",
                      "Table 4: model q_e (ours) vs printed q_e (paper)", argv)


def status(out):
    """The one-line summary of the main job."""
    return ratio_summary(out, "table4", "peak_discharge")


if __name__ == "__main__":
    raise SystemExit(main())
