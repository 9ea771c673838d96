"""Modes study: error of the truncated bypass series against the number of modes N = 1..12.

For S_f* = 3 at 30 digits: S*, q* and γ* at τ = t* − t_e* ∈ :data:`TAUS`, and t_d* as the
first zero of the N-term γ* series, each compared with the converged value (the
:class:`series.model.avalanche.Avalanche` series at the same τ, whose tail is below
10^-40, and its certified t_d*).  The N-term sums keep the real part, so N = 1 keeps
half of the conjugate pair λ_1, λ_2 (the paper uses N = 2).  t_d*(N) is the first
sign change of γ* on a grid of step 10^-3 in τ, refined by bisection; where the
truncated γ* has no zero before 2τ_d the error is left empty.  Runtime: about 2 s.
"""

from slump.series.model.avalanche import Avalanche
from slump.series.model.bypass.sums import Series

from .common import rel_error, write_csv

SF = "3.0"
DPS = 30
TAUS = ("0.05", "0.2", "0.5")
N_MAX = 12
KINDS = ("S", "q", "gamma")
_STEP = "0.001"

COLUMNS = ("quantity", "tau", "N", "value", "reference", "error")


def _first_zero(series, tau_max):
    ctx = series.ctx
    step = ctx.mpf(_STEP)
    tau, prev = step, series.value("gamma", step)
    while tau < tau_max:
        nxt = tau + step
        cur = series.value("gamma", nxt)
        if ctx.sign(cur) != ctx.sign(prev):
            return ctx.findroot(lambda t: series.value("gamma", t), (tau, nxt),
                                solver="bisect")
        tau, prev = nxt, cur
    return None


def rows(quick=False):
    """One row per (quantity, τ, N); ``quick`` changes nothing (the study is cheap)."""
    av = Avalanche(SF, dps=DPS)
    ctx, out = av.ctx, []
    with ctx.workdps(DPS + 10):
        full = av.bypass.evaluators.series(ctx.mpf(min(TAUS, key=float)),
                                           ctx.mpf(10) ** -(DPS + 10))
        tau_d = av.onset.tau.value
        for n in range(1, N_MAX + 1):
            s = Series(full.modes.first(n), truncated=True)
            for tau in TAUS:
                for kind in KINDS:
                    ref = full.value(kind, ctx.mpf(tau))
                    val = s.value(kind, ctx.mpf(tau))
                    out.append({"quantity": kind, "tau": tau, "N": n, "value": float(val),
                                "reference": float(ref), "error": rel_error(val, ref)})
            zero = _first_zero(s, 2 * tau_d)
            td = None if zero is None else av.te.value + zero
            out.append({"quantity": "td", "tau": "", "N": n,
                        "value": None if td is None else float(td),
                        "reference": float(av.td.value),
                        "error": None if td is None else rel_error(td, av.td.value)})
    return out


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "modes.csv", COLUMNS, table)
    return table
