"""Generate ``arrest_gbs.json``: t_a*, S_a* by the Gragg-Bulirsch-Stoer integrator.

Runs only against the tree of commit b7c04f5 (where ``series/ode.py`` and the old
``series.detrainment.integrate(start, dps)`` exist): check that commit out in a
separate worktree, install it, and run

    python tests/data/make_arrest_gbs.py 3.0 2.2 4.6 1.6 Sc+1e-6 > out.jsonl

(about 25 s per case).  For each S_f* (``Sc+d`` means S_c + d, S_c at 60 digits) the
detrainment start of ``Avalanche(sf, dps=40)`` is rounded to 45 significant digits, and
from exactly those decimals ``integrate(start, 40)`` (GBS at tolerance 1e-45, its error
from a second run at 1e-43) gives t_a*, S_a*.  The JSON file was assembled from the
lines printed here, with the fields sf, start, ta, ta_error, Sa, Sa_error.
"""

import json
import sys

import mpmath
from slump.series.avalanche import Avalanche
from slump.series.detrainment import DetrainmentStart, integrate
from slump.series.regime import critical_point

START_DPS, GBS_DPS = 40, 40


def main(cases):
    sc = critical_point(60).sf_crit
    for sf in cases:
        with mpmath.workdps(60):
            sfv = mpmath.nstr(sc + mpmath.mpf(sf[3:]), 50) if sf.startswith("Sc+") else sf
        av = Avalanche(sfv, dps=START_DPS)
        with mpmath.workdps(60):
            vals = dict(td=av.td.value, Sd=av.Sd.value, he=av.he.value,
                        ubd=av.qd.value / av.he.value, phi=av.phi.value, psi=av.psi.value)
            text = {k: mpmath.nstr(v, 45) for k, v in vals.items()}
        with mpmath.workdps(GBS_DPS + 10):
            start = DetrainmentStart(**{k: mpmath.mpf(v) for k, v in text.items()})
            _, ta, Sa = integrate(start, GBS_DPS)
            row = dict(sf=sf, start=text, ta=mpmath.nstr(ta.value, GBS_DPS + 5),
                       ta_error=mpmath.nstr(ta.error, 3), Sa=mpmath.nstr(Sa.value, GBS_DPS + 5),
                       Sa_error=mpmath.nstr(Sa.error, 3))
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
