"""Table 1 of the paper: the first roots λ_n and coefficients C_n of the bypass series.

Command: ``python -m slump.papers.table1 [--out DIR] [--dps D]`` (default ``out/``, 20 digits);
runtime about 5 s.  Writes ``table1.csv`` and ``table1.md`` with our value, our value
rounded as printed, the printed value and the difference.  Roots and coefficients have
no shortcut to reproduce, so there is a single (exact) mode.
"""

import mpmath
from slump.eigen import find_roots
from slump.series.projection import project

from .compare import entry, table_main
from .printed import SF, TABLE1


def computed(sf, dps):
    """λ_1..λ_3 and C_1..C_3 for one S_f* (λ_1 = α + iβ first when complex)."""
    modes = project(find_roots(sf, 3, dps=dps))
    values = {}
    for i in range(3):
        values[f"lambda{i + 1}"] = modes.lam[i]
        values[f"C{i + 1}"] = modes.C[i]
    return values


def entries(dps=20):
    out = []
    for sf in SF:
        values = computed(sf, dps)
        for quantity, printed in TABLE1[sf].items():
            z = values[quantity]
            if isinstance(printed, tuple):
                out.append(entry("1", sf, f"Re {quantity}", "exact", mpmath.re(z), printed[0]))
                out.append(entry("1", sf, f"|Im {quantity}|", "exact", abs(mpmath.im(z)),
                                 printed[1]))
            else:
                out.append(entry("1", sf, quantity, "exact", mpmath.re(z), printed))
    return out


def main(argv=None):
    return table_main(argv, __doc__, "table1", "Table 1: roots and coefficients", entries, 20)


if __name__ == "__main__":
    raise SystemExit(main())
