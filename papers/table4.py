"""Paper Table 4: peak discharge q_e of test cases 3a, 3b, 3c (Kasper et al. 2021 DEM).

Reproduces q_e (mm²/s) from the printed θ_f, θ_c, S_f* = 2.70 and χ = 0.95 by (3.9)
scaled with U·H (2.29), (2.31); the paper matched θ_f to the simulated q_e, so agreement
tests the scales and the inversion of (2.37).  Also lists the peak thickness h_e (mm) and
surface velocity (mm/s) of Fig. 11 (no printed values).

Command: ``python -m slump.papers.table4 --out DIR`` (writes table4.csv and table4.md).
Runtime: under a second (closed forms only: no root finding, no integration).
"""

from pathlib import Path

from slump.series import scenes

from .table3 import rows_for, table_main

SCENES = Path(__file__).with_name("scenes")
CASES = (("case3a", "table4"), ("case3b", None), ("case3c", None))


def compute():
    rows = []
    for case, variant in CASES:
        scene = scenes.load(SCENES / f"{case}.toml", variant)
        rows += rows_for(scenes.run(scene), scene, ("peak_discharge",))
    return rows


def main(argv=None):
    return table_main(__doc__, compute, "table4",
                      "Table 4: model q_e (ours) vs printed q_e (paper)", argv)


if __name__ == "__main__":
    raise SystemExit(main())
