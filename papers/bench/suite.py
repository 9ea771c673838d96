"""Run every study, write its CSV, the plots and ``targets.csv`` (see :mod:`papers.bench`)."""

import time
from pathlib import Path

from . import (
    avalanche_cost,
    direct_solvers,
    honesty,
    integrator,
    modes,
    plots,
    precision,
    roots_compare,
    startup,
    targets,
)

#: study name -> module with ``write(out_dir, quick) -> rows``, in running order.
STUDIES = {"startup": startup, "precision": precision, "modes": modes,
           "integrator": integrator, "roots": roots_compare, "avalanche": avalanche_cost,
           "honesty": honesty, "direct_solvers": direct_solvers}


def run(out, quick=False, log=print):
    """Run the suite into directory ``out``; return the list of :class:`Target`."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    missing = roots_compare.cxroots_missing()
    if missing:
        log(missing)
    before, results = targets.previous_units(), {}
    for name, module in STUDIES.items():
        t0 = time.perf_counter()
        results[name] = module.write(out, quick)
        log(f"{name}: {time.perf_counter() - t0:.1f} s")
    plots.write_all(out)
    found = targets.evaluate(results, quick, before)
    targets.write(out, found)
    return found
