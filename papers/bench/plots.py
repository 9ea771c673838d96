"""Plots of the benchmark CSVs (matplotlib ``Figure`` objects, drawn by the Agg canvas
without touching pyplot's global backend): plotting only reads the data.

* ``precision.png``: achieved error against seconds, and seconds against digits
  with the D² slope for comparison (``precision.csv``);
* ``modes.png``: error of the N-term series against N (``modes.csv``);
* ``integrator.png``: t_a*, S_a* error (and estimates) against the accuracy asked for,
  per integrator (``integrator.csv``);
* ``comparisons.png``: seconds of each method, side by side (``roots.csv``,
  ``avalanche.csv``).
"""

from matplotlib.figure import Figure

from .common import context, read_csv

#: errors below this (including exact zeros) are drawn at it on log axes.
FLOOR = 1e-80


def _num(text):
    return float(text) if text not in ("", "nan") else None


def _err(text):
    value = _num(text)
    return None if value is None else max(value, FLOOR)


def _log10(text):
    """log10 of an error cell (errors of 1000-digit runs underflow a float)."""
    ctx = context(15)
    value = ctx.mpf(text) if text not in ("", "nan") else None
    return None if not value else float(ctx.log10(value))


def _groups(rows, key):
    out = {}
    for r in rows:
        out.setdefault(r[key], []).append(r)
    return out


def precision(out_dir):
    rows = read_csv(out_dir / "precision.csv")
    fig = Figure(figsize=(11, 4.2))
    ax1, ax2 = fig.subplots(1, 2)
    for quantity, rs in _groups(rows, "quantity").items():
        ax1.semilogx([_num(r["seconds"]) for r in rs], [_log10(r["error"]) for r in rs], "o-",
                     label=quantity)
        ax2.loglog([_num(r["dps"]) for r in rs], [_num(r["seconds"]) for r in rs], "o-",
                   label=quantity)
    dps = sorted({_num(r["dps"]) for r in rows})
    base = min(_num(r["seconds"]) for r in rows)
    ax2.loglog(dps, [base * (d / dps[0]) ** 2 for d in dps], "k--", label="∝ D²")
    ax1.set(xlabel="seconds", ylabel="log10 achieved relative error", title="error vs cost")
    ax2.set(xlabel="digits D", ylabel="seconds", title="cost vs digits")
    ax1.legend(fontsize=8)
    ax2.legend(fontsize=8)
    return _save(fig, out_dir / "precision.png")


def modes(out_dir):
    rows = read_csv(out_dir / "modes.csv")
    fig = Figure(figsize=(6.5, 4.2))
    ax = fig.subplots()
    for (quantity, tau), rs in _groups([dict(r, key=(r["quantity"], r["tau"])) for r in rows],
                                       "key").items():
        pts = [(int(r["N"]), _err(r["error"])) for r in rs if _err(r["error"]) is not None]
        label = quantity if not tau else f"{quantity}, τ = {tau}"
        ax.semilogy(*zip(*pts), "o-", label=label)
    ax.set(xlabel="modes N", ylabel="relative error", ylim=(1e-40, 10),
           title="truncation error of the bypass series (S_f* = 3)")
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, out_dir / "modes.png")


def integrator(out_dir):
    rows = read_csv(out_dir / "integrator.csv")
    fig = Figure(figsize=(6.5, 4.2))
    ax = fig.subplots()
    for method, rs in _groups(rows, "method").items():
        tol = [_log10(r["tol"]) for r in rs]
        for column, style in (("ta_error", "o-"), ("Sa_error", "s--")):
            ax.plot(tol, [_log10(r[column]) for r in rs], style, label=f"{method} {column}")
        if rs[0]["ta_estimate"]:
            ax.plot(tol, [_log10(r["ta_estimate"]) for r in rs], ":", label=f"{method} estimate")
    lo = min(_log10(r["tol"]) for r in rows)
    ax.plot([lo, -4], [lo, -4], "k-", lw=0.5, label="error = tol")
    ax.set(xlabel="log10 accuracy asked for", ylabel="log10 relative error",
           title="t_a*, S_a* from exact inputs (S_f* = 3)")
    ax.invert_xaxis()
    ax.legend(fontsize=6)
    return _save(fig, out_dir / "integrator.png")


def comparisons(out_dir):
    roots = read_csv(out_dir / "roots.csv")
    aval = read_csv(out_dir / "avalanche.csv")
    fig = Figure(figsize=(11, 4.2))
    ax1, ax2 = fig.subplots(1, 2)
    labels = [f"{r['kind']}\n{r['method']}" for r in roots]
    ax1.bar(range(len(roots)), [_num(r["seconds"]) for r in roots])
    ax1.set_xticks(range(len(roots)), labels, fontsize=7, rotation=45, ha="right")
    ax1.set(yscale="log", ylabel="seconds", title="roots λ_1..λ_8")
    labels = [f"{r['case']}\n{r['method']}" for r in aval]
    ax2.bar(range(len(aval)), [_num(r["seconds"]) for r in aval])
    ax2.set_xticks(range(len(aval)), labels, fontsize=7, rotation=45, ha="right")
    ax2.set(yscale="log", ylabel="seconds", title="one avalanche (S_f* = 3)")
    return _save(fig, out_dir / "comparisons.png")


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def write_all(out_dir):
    """All plots; returns their paths."""
    return [precision(out_dir), modes(out_dir), integrator(out_dir), comparisons(out_dir)]
