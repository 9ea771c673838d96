"""Inclination-history processing, paper §5.1: from θ(t) to θ_c and S_f*.

Steps (figure 7): smooth θ(t) and differentiate it (Savitzky–Golay); segment the
record into avalanche events where dθ/dt falls below a noise-based threshold; per
event take failure (t_f, θ_f) and arrest (t_a, θ_a) as the maximum before and the
minimum after, and (t_e, θ_e, (dθ/dt)_e) at the extremal rate.  Then fit the
arrest correlation (5.3) with its neutral angle (5.4), set θ_c = θ_n (§5.1), fit
the erosion correlation (5.5), S_f* = 1/Θ_e, and build the master curve
(5.1)-(5.2).  Angles in deg, times in s, rates in deg/s; errors are one standard
error (least-squares formulas, first-order propagation), each parameter an
:class:`~slump.eigen.estimate.Estimate` with its unit.

The fits are linear in the angle by default, as the paper's (5.3) and (5.5) are
(``space="angle"``); ``space="tangent"`` fits tan θ instead, the variable the model's
slope S* = (tan θ − tan θ_c)/S_e is linear in (2.22), which removes the bias of the
angle-linear fit on model data (see :data:`SPACES`).
"""

import math
from dataclasses import dataclass

import numpy as np
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.series.physical.scenes import NUMPY_CTX, Table
from slump.symbolic import generated as gen

#: default Savitzky–Golay window (samples) and polynomial order.
WINDOW, ORDER = 7, 3
#: an event core is where dθ/dt < -THRESHOLD × (robust std of dθ/dt).
THRESHOLD = 10
#: the fit space of the paper's correlations (5.3), (5.5).
DEFAULT_SPACE = "angle"
#: accepted median sampling interval of a history (s): the filter's derivative divides by
#: it, so a step like 1e-320 s (subnormal) would overflow.
STEP_RANGE = (1e-9, 1e6)


@dataclass(frozen=True)
class Event:
    """One avalanche: failure, end of entrainment (extremal rate) and arrest; floats in
    s, deg and deg/s."""

    t_f: float
    theta_f: float
    t_e: float
    theta_e: float
    rate_e: float
    t_a: float
    theta_a: float


@dataclass(frozen=True)
class Analysis:
    """The §5.1 parameters of one inclination history, each an Estimate with a unit."""

    events: tuple
    theta_f_mean: Estimate
    theta_a_mean: Estimate
    Theta_a: Estimate
    theta_n: Estimate
    theta_c: Estimate
    Theta_e: Estimate
    S_f: Estimate
    Theta_e_master: Estimate
    entrainment_duration: Estimate
    avalanche_duration: Estimate
    peak_rate: Estimate
    master: Table
    space: str = DEFAULT_SPACE

    def parameters(self):
        """(name, Estimate) pairs of every fitted parameter."""
        return tuple((k, getattr(self, k)) for k in (
            "theta_f_mean", "theta_a_mean", "Theta_a", "theta_n", "theta_c", "Theta_e", "S_f",
            "Theta_e_master", "entrainment_duration", "avalanche_duration", "peak_rate"))


# --- segmentation --------------------------------------------------------------------
def check_sampling(t):
    """InputError unless the times ``t`` (s) increase and their median step lies in
    :data:`STEP_RANGE`."""
    steps = np.diff(np.asarray(t, dtype=float))
    if steps.size == 0 or not np.all(steps > 0):
        raise InputError("times must be strictly increasing")
    dt = float(np.median(steps))
    if not STEP_RANGE[0] <= dt <= STEP_RANGE[1]:
        raise InputError(f"the median sampling interval is {dt:.3g} s; a history is "
                         f"sampled every {STEP_RANGE[0]:g} to {STEP_RANGE[1]:g} s")



def smooth(t, theta, window=WINDOW):
    """Smoothed θ and dθ/dt (deg/s) by a Savitzky–Golay filter of ``window`` samples."""
    if window % 2 == 0 or window <= ORDER or window > t.size:
        raise InputError(f"smoothing window must be odd, > {ORDER} and ≤ {t.size}; got {window}")
    dt = float(np.median(np.diff(t)))
    from scipy.signal import savgol_filter  # SciPy on first use: fast start-up

    return (savgol_filter(theta, window, ORDER),
            savgol_filter(theta, window, ORDER, deriv=1, delta=dt))


def _cores(rate):
    """Index ranges [a, b) where the rate is below the noise threshold (figure 7b)."""
    med = np.median(rate)
    sigma = 1.4826 * np.median(np.abs(rate - med))
    low = rate < med - THRESHOLD * max(sigma, 1e-12)
    edges = np.flatnonzero(np.diff(low.astype(int)))
    starts = list(edges[~low[edges]] + 1) if edges.size else []
    ends = list(edges[low[edges]] + 1) if edges.size else []
    if low[0]:
        starts.insert(0, 0)
    if low[-1]:
        ends.append(low.size)
    return [(a, b) for a, b in zip(starts, ends, strict=True) if b - a >= 3]


def segment(t, theta, window=WINDOW, space=DEFAULT_SPACE):
    """The avalanche :class:`Event` list of a history (events cut by the record's ends
    are dropped).  Events are detected on a 3× wider smoothing than ``window``; the
    failure and arrest are read on ``window``, the extremal rate from a local cubic."""
    th, rate = smooth(t, theta, window)
    _, wide = smooth(t, theta, min(3 * window, t.size - (t.size + 1) % 2))
    cores = _cores(wide)
    events = []
    for k, (a, b) in enumerate(cores):
        lo = cores[k - 1][1] if k else 0
        hi = cores[k + 1][0] if k + 1 < len(cores) else t.size
        if a == 0 or b == t.size:
            continue
        f = lo + int(np.argmax(th[lo:a + 1]))
        z = b + int(np.argmin(th[b:hi]))
        if f == lo or z == hi - 1:
            continue  # failure or arrest not inside the record
        te, theta_e, rate_e = _inflection(t, theta, a + int(np.argmin(wide[a:b])),
                                          max(ORDER + 1, (b - a) // 4), space)
        events.append(Event(float(t[f]), float(th[f]), te, theta_e, rate_e,
                            float(t[z]), float(th[z])))
    if len(events) < 3:
        raise InputError(f"found {len(events)} complete avalanche events; need at least 3")
    return tuple(events)


def _inflection(t, theta, k, half, space):
    """(t_e, θ_e, (dθ/dt)_e): the inflection of a cubic least-squares fit on samples
    k ± half (the extremal rate is an inflection, figure 7b).  In the "tangent" space the
    fit is to tan θ, whose rate is S_e dS*/dt*/T and so extremal exactly at the peak
    discharge (3.9); dθ/dt itself = cos²θ d(tan θ)/dt peaks a few ms later."""
    fwd, inv, dfwd = _space(space)
    sl = slice(max(k - half, 0), min(k + half + 1, t.size))
    tau = t[sl] - t[k]
    p = np.polyfit(tau, fwd(np.radians(theta[sl])), 3)
    ti = float(np.clip(-p[1] / (3 * p[0]), tau[0], tau[-1])) if p[0] else 0.0
    the = inv(np.polyval(p, ti))
    rate = np.polyval(np.polyder(p), ti) / dfwd(the)
    return float(t[k] + ti), math.degrees(float(the)), math.degrees(float(rate))


# --- fits ----------------------------------------------------------------------------
def _ols(x, y):
    """Least-squares line y = α + βx: (β, SE β, residual std)."""
    xm = x - x.mean()
    beta = float(np.dot(xm, y - y.mean()) / np.dot(xm, xm))
    res = y - y.mean() - beta * xm
    s = math.sqrt(float(np.dot(res, res)) / (x.size - 2))
    return beta, s / math.sqrt(float(np.dot(xm, xm))), s


#: the variable the correlations (5.3), (5.5) are linear in: "tangent" (tan θ, exact for
#: the model, whose slope variable is S = tan θ - tan θ_c (2.22)) or "angle" (as printed).
SPACES = {"tangent": (np.tan, np.arctan, lambda v: 1 + np.tan(v) ** 2),
          "angle": (lambda v: v, lambda v: v, lambda v: 1.0)}


def _space(name):
    if name not in SPACES:
        raise InputError(f"fit space must be one of {', '.join(SPACES)}, got {name!r}")
    return SPACES[name]


def arrest_fit(events, space=DEFAULT_SPACE):
    """(5.3)-(5.4): slope Θ_a of θ_a on θ_f and the neutral angle θ_n, as Quantities."""
    fwd, inv, dfwd = _space(space)
    f = fwd(np.radians([e.theta_f for e in events]))
    a = fwd(np.radians([e.theta_a for e in events]))
    if np.ptp(f) == 0:
        raise InputError(f"the {len(events)} events fail at the same angle theta_f (a "
                         "perfectly periodic record): the arrest correlation (5.3) needs "
                         "failure angles that differ")
    beta, se, s = _ols(f, a)
    if not abs(1 - beta) > 1e-12:
        raise InputError("the arrest correlation (5.3) has slope Theta_a = 1: theta_a - "
                         "theta_f is constant, so there is no neutral angle (5.4)")
    tn = float(gen.neutral_angle(NUMPY_CTX, a.mean(), f.mean(), beta))
    dtn = (a.mean() - f.mean()) / (1 - beta) ** 2
    tn_err = math.hypot(dtn * se, s / math.sqrt(f.size) / (1 - beta)) / dfwd(inv(tn))
    return Estimate(beta, se), Estimate(math.degrees(inv(tn)), math.degrees(tn_err), "deg")


def erosion_fit(events, theta_c, space=DEFAULT_SPACE):
    """(5.5): θ_e - θ_c = Θ_e(θ_f - θ_c) through the origin, θ_c an Estimate (deg)."""
    fwd, _, dfwd = _space(space)
    c = math.radians(theta_c.value)
    x = fwd(np.radians([e.theta_f for e in events])) - fwd(c)
    y = fwd(np.radians([e.theta_e for e in events])) - fwd(c)
    if not float(x.mean()) != 0:
        raise InputError("the failure angles theta_f average to theta_c: the erosion "
                         "correlation (5.5) through theta_c cannot be fitted")
    beta = float(np.dot(x, y) / np.dot(x, x))
    res = y - beta * x
    se = math.sqrt(float(np.dot(res, res)) / (x.size - 1) / float(np.dot(x, x)))
    from_c = abs(1 - beta) / float(x.mean()) * dfwd(c) * math.radians(theta_c.error)
    return Estimate(beta, math.hypot(se, from_c))


def _mean(values, unit):
    v = np.asarray(values, dtype=float)
    return Estimate(float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size)), unit)


def master_curve(t, theta, events, window=WINDOW):
    """(5.1)-(5.2): Φ(τ) averaged over events, τ = t - t_m from the midpoint crossing;
    a Table of τ (s), mean Φ, its std, and the master curve θ̄ (deg)."""
    th, _ = smooth(t, theta, window)
    dt = float(np.median(np.diff(t)))
    mids = [_midpoint_time(t, th, e) for e in events]
    lo = max(m - e.t_f for m, e in zip(mids, events, strict=True)) * 1.5
    hi = max(e.t_a - m for m, e in zip(mids, events, strict=True)) * 1.5
    tau = np.arange(-lo, hi + dt / 2, dt)
    phi = np.array([(np.interp(m + tau, t, th) - e.theta_a) / (e.theta_f - e.theta_a)
                    for m, e in zip(mids, events, strict=True)])
    fa = np.mean([e.theta_a for e in events]), np.mean([e.theta_f for e in events])
    mean = phi.mean(axis=0)
    return Table((("tau", "s", tuple(tau)), ("Phi", "", tuple(mean)),
                  ("Phi_std", "", tuple(phi.std(axis=0, ddof=1))),
                  ("theta_bar", "deg", tuple(fa[0] + mean * (fa[1] - fa[0])))))


def _midpoint_time(t, th, e):
    """t_m: where θ crosses (θ_f + θ_a)/2 between t_f and t_a (linear interpolation)."""
    sel = (t >= e.t_f) & (t <= e.t_a)
    ts, ys = t[sel], th[sel]
    mid = (e.theta_f + e.theta_a) / 2
    k = int(np.flatnonzero(ys <= mid)[0])
    return float(np.interp(mid, [ys[k], ys[k - 1]], [ts[k], ts[k - 1]]))


def _master_Theta_e(master, theta_c, events):
    """(5.6) from the master curve: θ̄_e at its extremal rate."""
    tau, tb = master.column("tau"), master.column("theta_bar")
    k = int(np.argmin(np.gradient(tb, tau)))
    tf_bar = float(np.mean([e.theta_f for e in events]))
    if tf_bar == theta_c.value:
        raise InputError("the mean failure angle equals theta_c: (5.6) has no value")
    v = float(gen.Theta_e_of_master(NUMPY_CTX, tb[k], tf_bar, theta_c.value))
    return Estimate(v, abs(v) * theta_c.error / (tf_bar - theta_c.value))


def analyse(t, theta, window=WINDOW, space=DEFAULT_SPACE):
    """The full §5.1 processing of one history; returns an :class:`Analysis`.
    ``space`` chooses the variable of the linear fits (see :data:`SPACES`).  InputError
    for a sampling interval outside :data:`STEP_RANGE` and for records whose events
    cannot be fitted (fewer than 3, or all alike)."""
    check_sampling(t)
    events = segment(t, theta, window, space)
    Theta_a, theta_n = arrest_fit(events, space)
    Theta_e = erosion_fit(events, theta_n, space)
    master = master_curve(t, theta, events, window)
    return Analysis(
        events=events,
        theta_f_mean=_mean([e.theta_f for e in events], "deg"),
        theta_a_mean=_mean([e.theta_a for e in events], "deg"),
        Theta_a=Theta_a, theta_n=theta_n, theta_c=theta_n, Theta_e=Theta_e,
        S_f=Estimate(1 / Theta_e.value, Theta_e.error / Theta_e.value ** 2),
        Theta_e_master=_master_Theta_e(master, theta_n, events),
        entrainment_duration=_mean([e.t_e - e.t_f for e in events], "s"),
        avalanche_duration=_mean([e.t_a - e.t_f for e in events], "s"),
        peak_rate=_mean([e.rate_e for e in events], "deg/s"),
        master=master, space=space)


def events_table(events):
    """The events as a :class:`Table` (for CSV output)."""
    names = (("t_f", "s"), ("theta_f", "deg"), ("t_e", "s"), ("theta_e", "deg"),
             ("rate_e", "deg/s"), ("t_a", "s"), ("theta_a", "deg"))
    return Table(tuple((n, u, tuple(getattr(e, n) for e in events)) for n, u in names))
