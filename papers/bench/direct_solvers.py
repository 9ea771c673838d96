"""Direct-solvers study: cost against accuracy of the two solvers of the full problem (2.33)–(2.37)
at S_f* = 3, and their error bars against the truth.

The truth is a spectral run at :data:`REF_DPS` digits, :data:`REF` nodes and tolerance (its own
error ~1e-24, docs/direct.md).  Rows (column ``method``):

* ``spectral``: one spectral run (series.direct.spectral_run) at (nodes, tol) in doubles or at
  ``dps`` digits (MPFR residuals);
* ``spectral-ladder``: the three runs of a reference with their error bars
  (series.direct.spectral_ladder, the defaults of ``slump reference`` and ``--dps 25``);
* ``bdf2``: one run of the BDF2 solver from rest (series.direct.solver) at (n, Δσ);
* ``bdf2-ladder``: its Richardson ladder with error bars (the default of ``--method bdf2``).

Columns: the errors of t_a*, S_a* relative to the truth, the bars claimed (ladders), seconds
(one measurement each) and steps.  Also ``direct_solvers.png`` (seconds against error) and the
targets of :func:`targets`.  Runtime: about 4 minutes (quick: about 25 s).
"""

import time

from slump.series.direct.solver import Resolution, solve
from slump.series.direct.spectral_ladder import ladder_of, solve_ladder, spectral_milestones
from slump.series.direct.spectral_run import SpectralControls, SpectralResolution, solve_spectral
from slump.series.direct.summary import ladder, milestones

from .common import Target, read_csv, rel_error, write_csv

SF = "3.0"
REF_DPS, REF = 25, SpectralResolution(48, 1e-16)
QUICK_REF = SpectralResolution(32, 1e-12)
SPECTRAL_DOUBLES = ((12, 1e-6), (16, 1e-8), (24, 1e-10), (32, 1e-11), (48, 1e-12))
SPECTRAL_MULTI = ((24, 1e-10), (32, 1e-12), (40, 10**-14.5))
BDF2_LEVELS, BDF2_BASE = 4, Resolution(20, 0.04)
#: the accuracy and time goals of the spectral solver (one solve) and of its bars.
GOALS = {"doubles": (1e-13, 10.0), "dps25": (1e-18, 180.0)}
COLUMNS = ("method", "nodes", "tol", "dps", "ta_error", "Sa_error", "ta_bar", "Sa_bar",
           "seconds", "steps")


def _row(method, nodes, tol, dps, ta, Sa, ref, seconds, steps, bars=(None, None)):
    return {"method": method, "nodes": nodes, "tol": tol, "dps": dps,
            "ta_error": rel_error(ta, ref[0]), "Sa_error": rel_error(Sa, ref[1]),
            "ta_bar": None if bars[0] is None else float(bars[0]) / abs(float(ref[0])),
            "Sa_bar": None if bars[1] is None else float(bars[1]) / abs(float(ref[1])),
            "seconds": seconds, "steps": steps}


def _spectral(nodes, tol, dps, ref):
    run = solve_spectral(SF, SpectralResolution(nodes, tol), controls=SpectralControls(dps=dps))
    return _row("spectral", nodes, tol, dps, run.arrest.t, run.arrest.S, ref, run.seconds,
                run.steps)


def _spectral_ladder(dps, ref):
    start = time.perf_counter()
    lad = ladder_of(dps=dps)
    runs = solve_ladder(SF, lad, controls=SpectralControls(dps=dps))
    m = spectral_milestones(runs)
    return _row("spectral-ladder", lad.finest.nodes, lad.finest.tol, dps, m.ta.value,
                m.Sa.value, ref, time.perf_counter() - start, sum(r.steps for r in runs),
                (m.ta.error, m.Sa.error))


def _bdf2(res, ref):
    start = time.perf_counter()
    traj = solve(float(SF), res)
    return _row("bdf2", res.n, res.dsigma, None, traj.arrest.t, traj.arrest.S, ref,
                time.perf_counter() - start, len(traj.sigma) - 1), traj


def _bdf2_ladder(trajs, ref, seconds):
    """The Richardson ladder of the BDF2 runs already made (its cost is theirs)."""
    m = milestones(trajs, check=len(trajs) > 2)
    fine = trajs[-1].resolution
    return _row("bdf2-ladder", fine.n, fine.dsigma, None, m.ta.value, m.Sa.value, ref,
                seconds, sum(len(t.sigma) - 1 for t in trajs), (m.ta.error, m.Sa.error))


def rows(quick=False):
    """Every row of the study (quick: a 20-digit truth, doubles only, fewer runs, a 2-level
    BDF2 ladder)."""
    dps, res = (20, QUICK_REF) if quick else (REF_DPS, REF)
    truth = solve_spectral(SF, res, controls=SpectralControls(dps=dps))
    ref = (truth.arrest.t, truth.arrest.S)
    doubles = SPECTRAL_DOUBLES[::2] if quick else SPECTRAL_DOUBLES
    multi = () if quick else SPECTRAL_MULTI
    out = [_spectral(n, tol, None, ref) for n, tol in doubles]
    out += [_spectral(n, tol, REF_DPS, ref) for n, tol in multi]
    out.append(_spectral_ladder(None, ref))
    if not quick:
        out.append(_spectral_ladder(REF_DPS, ref))
    levels = 2 if quick else BDF2_LEVELS
    resolutions = ladder(BDF2_BASE, levels)
    trajs = []
    for res in resolutions:
        row, traj = _bdf2(res, ref)
        out.append(row)
        trajs.append(traj)
    out.append(_bdf2_ladder(trajs, ref, sum(r["seconds"] for r in out[-levels:])))
    return out


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "direct_solvers.csv", COLUMNS, table)
    plot(out_dir)
    return table


def _cheapest(table, method, dps, goal):
    """Seconds of the cheapest row of ``method`` at ``dps`` whose t_a*, S_a* errors both
    meet ``goal`` (None when none does)."""
    ok = [float(r["seconds"]) for r in table if r["method"] == method and r["dps"] == dps
          and float(r["ta_error"]) <= goal and float(r["Sa_error"]) <= goal]
    return min(ok) if ok else None


def _target(name, measured, goal, note):
    """A Target with goal "<= goal" and a note that says by how much a miss is."""
    ok = measured is not None and measured <= goal
    if measured is None:
        note = f"not measured: {note}"
    elif not ok:
        note = f"missed by {measured / goal:.3g}x (above the goal); {note}"
    return Target(name, measured, f"<= {goal:g}", ok, note)


def targets(table):
    """The targets of the direct solvers (README, measured against target)."""
    out = []
    for key, dps in (("doubles", None), ("dps25", REF_DPS)):
        goal, seconds = GOALS[key]
        measured = [r for r in table if r["method"] == "spectral" and r["dps"] == dps]
        out.append(_target(f"spectral: one solve to t_a*, S_a* within {goal:g} ({key}), "
                           "seconds", _cheapest(table, "spectral", dps, goal), seconds,
                           "cheapest row of direct_solvers.csv meeting the accuracy"
                           if measured else "--quick runs none"))
        rows_ = [r for r in table if r["method"] == "spectral-ladder" and r["dps"] == dps]
        bar = honest = None
        if rows_:
            r = rows_[0]
            bar = max(float(r["ta_bar"]), float(r["Sa_bar"]))
            honest = max(float(r["ta_error"]) / float(r["ta_bar"]),
                         float(r["Sa_error"]) / float(r["Sa_bar"]))
        out.append(_target(f"spectral reference ({key}): largest relative bar of t_a*, S_a*",
                           bar, goal, "--quick runs none" if honest is None else
                           f"true error / bar at most {honest:.2g} (must be <= 1)"))
    return out


def plot(out_dir):
    """``direct_solvers.png``: seconds against the relative error of t_a*."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = read_csv(out_dir / "direct_solvers.csv")
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for method, dps, marker in (("spectral", "", "o"), ("spectral", str(REF_DPS), "s"),
                                ("bdf2", "", "^"), ("spectral-ladder", "", "D"),
                                ("spectral-ladder", str(REF_DPS), "D"), ("bdf2-ladder", "", "v")):
        part = [r for r in table if r["method"] == method and r["dps"] == dps]
        if part:
            err = [max(float(r["ta_error"]), 1e-30) for r in part]
            ax.loglog(err, [float(r["seconds"]) for r in part], marker=marker,
                      ls="-" if "ladder" not in method else "none",
                      label=f"{method}{' dps ' + dps if dps else ''}")
    ax.set_xlabel(r"relative error of $t_a^*$")
    ax.set_ylabel("seconds")
    ax.set_title(f"direct solvers of the full problem, S_f* = {SF}", fontsize=10)
    ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    fig.savefig(out_dir / "direct_solvers.png", dpi=130)
    plt.close(fig)
