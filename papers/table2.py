"""Table 2 of the paper: solution properties t_e*, q_e*, t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a*.

Command: ``python -m slump.papers.table2 [--out DIR] [--dps D]`` (default ``out/``, 15 digits);
runtime about 2 minutes.  Each row is computed in both modes: ``exact`` (first zero of
the full series, converged modes) and ``paper`` (the shortcuts of :mod:`series.paper`).
"""

from slump.series.avalanche import Avalanche

from .compare import entry, table_main
from .printed import SF, TABLE2, TABLE2_COLUMNS


def entries(dps=15, modes=("exact", "paper")):
    out = []
    for mode in modes:
        for sf in SF:
            av = Avalanche(sf, dps=dps, mode=mode)
            for quantity in TABLE2_COLUMNS:
                est = getattr(av, quantity)
                out.append(entry("2", sf, quantity, mode, None if est is None else est.value,
                                 TABLE2[sf][quantity]))
    return out


def main(argv=None):
    return table_main(argv, __doc__, "table2", "Table 2: solution properties", entries, 15)


if __name__ == "__main__":
    raise SystemExit(main())
