"""Table 1 of the paper: the first roots λ_n and coefficients C_n of the bypass series.

Command: ``python -m slump.papers.table1 [--out DIR] [--dps D]`` (default ``out/``, 20 digits);
runtime about 1 s.  Writes ``table1.csv`` and ``table1.md``: per printed cell our value
(``slump.roots``: the roots of (3.25) and the biorthogonal coefficients C_n) with its
error estimate, our value rounded as printed, the printed value and the difference.
Roots and coefficients have no shortcut to reproduce, so there is a single (exact)
variant.
"""

import slump
from slump.eigen.estimate import Estimate
from slump.series.quantities import names

from .compare import entry, table_commands
from .printed import SF, TABLE1


def computed(sf, dps):
    """λ_1..λ_3 and C_1..C_3 (Estimates) for one S_f* (λ_1 = α + iβ first when complex)."""
    values = {}
    for mode in slump.roots(sf, 3, dps=dps).modes:
        values[f"{names.LAMBDA}{mode.n}"] = mode.lam
        values[f"{names.C}{mode.n}"] = mode.C
    return values


def _re(est):
    return Estimate(est.value.real, est.error)


def _im(est):
    return Estimate(abs(est.value.imag), est.error)


def entries(dps=20):
    out = []
    for sf in SF:
        values = computed(sf, dps)
        for quantity, printed in TABLE1[sf].items():
            est = values[quantity]
            if isinstance(printed, tuple):
                out.append(entry("1", sf, f"Re {quantity}", "exact", _re(est),
                                 printed[0]))
                out.append(entry("1", sf, f"abs Im {quantity}", "exact", _im(est), printed[1]))
            else:
                out.append(entry("1", sf, quantity, "exact", _re(est), printed))
    return out


main, status = table_commands(__doc__, "table1", "Table 1: roots and coefficients", entries, 20)

if __name__ == "__main__":
    raise SystemExit(main())
