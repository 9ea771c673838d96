"""The plot of a convergence study (``slump compare FILE FILE ... --plot PNG``): per variable,
the error norms against the resolution on log-log axes, the slope of the last observed order,
and the reference's own error bar as a horizontal line (errors near it measure the reference).
"""

import math


def plot_study(study, path):
    """Write the study's figure to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    count = len(study.variables)
    cols = min(count, 3)
    rows = math.ceil(count / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
    h = [f.resolution for f in study.files]
    for ax, var in zip(axes.ravel(), study.variables, strict=False):
        for norm, marker in (("Linf", "o"), ("L2", "s"), ("L1", "^")):
            ax.loglog(h, [n[norm] for n in var.norms], marker=marker, label=norm)
        ax.axhline(var.reference_bar, color="k", ls="--", lw=1, label="reference error bar")
        p = var.orders[-1]["L2"] if var.orders else None
        if p is not None:
            e1 = var.norms[-1]["L2"]
            guide = [e1 * (x / h[-1]) ** p for x in h]
            ax.loglog(h, guide, color="0.6", lw=1, label=f"slope {p:.2f}")
        ax.set_title(f"{var.name}: {'asymptotic' if var.asymptotic else 'not asymptotic'}",
                     fontsize=10)
        ax.set_xlabel("resolution (spacing)")
        ax.set_ylabel("|file - reference|")
        ax.legend(fontsize=7)
    for ax in axes.ravel()[count:]:
        ax.set_visible(False)
    fig.suptitle(f"convergence against the reference, S_f* = {study.sf:g}", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
