"""The cost report: what accuracy costs, measured (``slump bench``).

Command: ``slump bench [--quick] --out DIR``.  Runtime: about 35 min, most of it the
1000-digit avalanches of the precision study (``--quick``: about 45 s) on one core of a
loaded machine.  Timings are wall-clock and machine dependent, so every target is a
ratio of timings measured in the same run; the counters (E evaluations, right-hand-side
evaluations, float64 samples) are not machine dependent.  Every error is measured
against an independent run at higher precision (or a converged series), never taken
from the run's own estimate, which is reported next to it.  Comparisons with optional
packages (cxroots: the ``bench`` extra, ``pip install slump[bench]``) are skipped when
the package is missing, and targets.csv and stderr say so.

One module per study (each docstring says what it measures and how long it takes);
:mod:`papers.bench.baseline` is the straightforward solver of the speed comparison.

Files written to DIR (columns in order; every writer asserts its header):

``precision.csv`` (:mod:`~papers.bench.precision`) — error against cost, 15 → 1000 digits:
    quantity (lambda, C, Sc, td, ta, Sa), dps, reference_dps, error (achieved, largest
    relative over the roots/coefficients), estimate (the run's own relative estimate),
    seconds, evaluations (mpmath E calls; for Sc the critical point's derivative
    evaluations), derivative_evaluations (mpmath dE/dλ calls), float_samples (float64 E
    values), seconds_per_E (one mpmath E at dps), cost_in_E (seconds / seconds_per_E).
``modes.csv`` (:mod:`~papers.bench.modes`) — truncation error against N = 1..12:
    quantity (S, q, gamma, td), tau (τ = t* − t_e*; empty for td), N, value, reference,
    error (relative; empty where the N-term γ* has no zero).
``integrator.csv`` (:mod:`~papers.bench.integrator`) — the arrest stage alone from exact
    inputs, against the accuracy asked for: method (dop853, taylor-float64,
    taylor-recurrences, taylor-newton), tol (rtol, or 10^-dps), ta_error, Sa_error,
    ta_estimate, Sa_estimate (the run's own relative estimates; empty for DOP853),
    seconds, rhs_evaluations, steps, order (the Taylor order; empty for DOP853).
``roots.csv`` (:mod:`~papers.bench.roots_compare`) — root finders side by side:
    kind (single, sweep), method, dps, points (S_f* values), error (largest relative
    over λ_1..λ_8 and the points), found (roots matched, smallest over the points),
    seconds, evaluations, derivative_evaluations, float_samples.
``avalanche.csv`` (:mod:`~papers.bench.avalanche_cost`) — one avalanche, side by side:
    case (baseline, paths, unit, critical), method, path, dps, rtol, reference_dps, error (largest
    relative over t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a*), worst (which one), estimate, seconds,
    evaluations, derivative_evaluations, float_samples, seconds_per_E, cost_in_E.
``honesty.csv`` (:mod:`~papers.bench.honesty`) — claimed against true errors:
    case, backend, dps, rtol, method (avalanche, arrest), quantity, true (relative, against
    a run 20 digits higher), claimed (the run's relative estimate), ratio (true/claimed),
    target (the accuracy asked for), honest (ratio ≤ 1), tight (False when the claim
    exceeds the target while the truth is 100 times below it).
``startup.csv`` (:mod:`~papers.bench.startup`) — process start to exit of ``slump solve``,
    ``slump --help`` and ``import slump`` against a bare import:
    command, seconds (smallest of the runs), runs, ratio (to the bare import).
``imports.csv`` (:mod:`~papers.bench.startup`) — what ``slump solve`` imports:
    module, cumulative_us, in_bare.
``direct_solvers.csv`` (:mod:`~papers.bench.direct_solvers`) — the two solvers of the full
    problem, cost against accuracy at S_f* = 3: method (spectral, spectral-ladder, bdf2,
    bdf2-ladder), nodes (spectral: Chebyshev intervals; bdf2: n), tol (spectral: time
    tolerance; bdf2: Δσ), dps (empty: doubles), ta_error, Sa_error (relative, against a
    25-digit spectral run), ta_bar, Sa_bar (ladders: the relative error bars claimed),
    seconds, steps.
``targets.csv`` (:mod:`~papers.bench.targets`) — the targets, measured:
    target, measured, goal, met (True/False), note (by how much a miss is, and why, or
    that it was not measured).

Plots (:mod:`~papers.bench.plots`): ``precision.png``, ``modes.png``, ``integrator.png``,
``comparisons.png``; ``direct_solvers.png`` (:mod:`~papers.bench.direct_solvers`).
"""

#: CSV files and their columns, as documented above (checked by tests/test_bench.py).
FILES = {
    "precision.csv": "slump.papers.bench.precision",
    "modes.csv": "slump.papers.bench.modes",
    "integrator.csv": "slump.papers.bench.integrator",
    "roots.csv": "slump.papers.bench.roots_compare",
    "avalanche.csv": "slump.papers.bench.avalanche_cost",
    "honesty.csv": "slump.papers.bench.honesty",
    "startup.csv": "slump.papers.bench.startup",
    "direct_solvers.csv": "slump.papers.bench.direct_solvers",
    "targets.csv": "slump.papers.bench.targets",
}
PLOTS = ("precision.png", "modes.png", "integrator.png", "comparisons.png", "direct_solvers.png")
