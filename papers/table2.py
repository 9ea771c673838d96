"""Table 2 of the paper: solution properties t_e*, q_e*, t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a*.

Command: ``python -m slump.papers.table2 [--out DIR] [--dps D]`` (default ``out/``, 15 digits);
runtime about 5 s.  Each row is computed in both variants of ``slump.avalanche``:
``exact`` (t_d* the first zero of the converged γ* series) and ``paper`` (the
shortcuts behind the printed table: t_d* from (3.30) and the two-term series (3.29) at
t_d*).  Writes ``table2.csv`` and ``table2.md`` (value, error, rounded, printed,
difference per cell).
"""

import slump

from .compare import entry, table_commands
from .printed import SF, TABLE2, TABLE2_COLUMNS

VARIANTS = ("exact", "paper")


def entries(dps=15, variants=VARIANTS):
    out = []
    for variant in variants:
        for sf in SF:
            av = slump.avalanche(sf, dps=dps, variant=variant)
            for quantity in TABLE2_COLUMNS:
                out.append(entry("2", sf, quantity, variant, getattr(av, quantity),
                                 TABLE2[sf][quantity]))
    return out


main, status = table_commands(__doc__, "table2", "Table 2: solution properties", entries, 15)

if __name__ == "__main__":
    raise SystemExit(main())
