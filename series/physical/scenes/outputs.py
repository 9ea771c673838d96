"""The outputs of a scene, each computed lazily from the public API (:func:`slump.avalanche`)
so that a run touches only the stages its outputs need: the closed forms of §3.1 for peak
quantities, the root finder and bypass series (§3.2) for the detrainment onset, the
integrator (§3.3) for arrest."""

import math
from functools import cached_property
from types import SimpleNamespace

import numpy as np
from slump.eigen.accuracy import Accuracy
from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate
from slump.eigen.inputs import read_real
from slump.series.model.avalanche import Avalanche
from slump.series.physical import dimensional as dim
from slump.series.physical.scenes.io import SceneResult, Table
from slump.series.physical.scenes.schema import fail
from slump.symbolic import generated as gen

#: rotation (deg) recorded after the last arrest of a sawtooth.
TAIL_DEG = 1.0
#: most samples of a sawtooth history (memory: 16 bytes a sample).
HISTORY_MAX = 10_000_000

#: numpy context for the generated closed forms applied to sampled (float) histories.
NUMPY_CTX = SimpleNamespace(atan=np.arctan, tan=np.tan, cos=np.cos, sqrt=np.sqrt,
                            mpf=float, pi=np.pi)


class _Run:
    """Lazy computation state of one scene run; every attribute is built on first use."""

    def __init__(self, scene):
        self.scene = scene
        self.effects = []
        self.ctx = dim.context(scene.dps)

    def effect(self, name):
        if name not in self.effects:
            self.effects.append(name)

    def lift(self, est):
        """An Estimate of the avalanche with its numbers in this run's own context (so
        that arithmetic on it rounds at the run's working precision, whichever context
        made them)."""
        return Estimate(self.ctx.mpf(est.value), self.ctx.mpf(est.error))

    @cached_property
    def sf(self):
        """S_f* at the mean failure angle (2.37) or 1/Θ_e (§5.1)."""
        b, s = self.scene.brittleness, self.scene
        if b.kind == "S_f":
            return +self.ctx.mpf(b.value)
        if b.kind == "Theta_e":
            return 1 / self.ctx.mpf(b.value)
        return dim.brittleness(s.failure.mean, s.drum.theta_c, b.value, s.dps).value

    def Se(self, theta_f):
        """S_e for failure angle θ_f (deg), (2.37) inverted."""
        return dim.slope_scale(theta_f, self.scene.drum.theta_c, self.sf, self.scene.dps).value

    @cached_property
    def scales(self):
        self.effect("scales")
        return dim.scales(self.scene.drum, self.Se(self.scene.failure.mean), self.scene.dps)

    @cached_property
    def av(self):
        text = self.ctx.nstr(self.sf, self.scene.dps + 10)
        return Avalanche(read_real(text, "S_f*"), dps=Accuracy.of(dps=self.scene.dps).dps)

    def ran(self):
        solver = list(self.av.ran) if "av" in self.__dict__ else []
        return tuple(["scales"] * ("scales" in self.effects) + solver
                     + [e for e in self.effects if e != "scales"])


def brittleness_and_scales(scene):
    """S_f* and the :class:`~slump.series.physical.dimensional.Scales` of a loaded scene (mean θ_f),
    exactly as a scene run computes them."""
    run = _Run(scene)
    return run.sf, run.scales


def _peak_rate_star(run):
    """(dS*/dt*)_e = −8 q_e* (2.33) at the end of entrainment."""
    return -8 * run.lift(run.av.qe)


def _velocity_profile(run):
    """u(y) at peak: the Bagnold profile (3.2) at h_e*, y from the surface (mm), u (mm/s)."""
    av, sc, n = run.av, run.scales, run.scene.samples
    eta = np.linspace(0.0, 1.0, n)
    prof = av.profile(eta, av.te.value)
    he = run.lift(av.he)
    y = [sc.depth(he * float(e)) for e in eta]
    u = [sc.velocity(Estimate(float(v), float(e))) for v, e in zip(prof.u, prof.u_error)]
    return Table((("y", "mm", tuple(float(q.value) for q in y)),
                  ("u", "mm/s", tuple(float(q.value) for q in u))),
                 errors={"y": tuple(float(q.error) for q in y),
                         "u": tuple(float(q.error) for q in u)})


def curve(av, n, t_end=None):
    """The dimensionless history (t*, S*, q*) of one avalanche, ``n`` samples per stage.

    Entrainment and bypass are sampled at uniform times up to t_d* (or to ``t_end``,
    default 4 t_e*, when the avalanche never detrains), detrainment at uniform times in
    (t_d*, t_a*), closed by the rest state (t_a*, S_a*, 0).
    """
    td = av.td
    if td is None:
        t_end = 4 * float(av.te.value) if t_end is None else t_end
        return _sampled(av, np.linspace(0.0, t_end, n))
    t, S, q = _sampled(av, np.linspace(0.0, float(td.value), n))
    ta = float(av.ta.value)
    td_, Sd_, qd_ = _sampled(av, np.linspace(float(td.value), ta, n + 1)[1:-1])
    return (np.concatenate([t, td_, [ta]]), np.concatenate([S, Sd_, [float(av.Sa.value)]]),
            np.concatenate([q, qd_, [0.0]]))


def _sampled(av, times):
    s = av.sample(times)
    return np.asarray(s.t, float), np.asarray(s.S, float), np.asarray(s.q, float)


def _theta_history(run):
    t, S, q = curve(run.av, run.scene.samples)
    sc = run.scales
    return Table((("t", "s", tuple(t * float(sc.T.value))),
                  ("theta", "deg", tuple(sc.angles(S))),
                  ("q", "mm^2/s", tuple(q * float(sc.Q.value)))))


def _events(run, rng):
    """Failure angles, slope scales and start times of the sawtooth's avalanches."""
    s, sc, cfg = run.scene, run.scales, run.scene.sawtooth
    tc, T = float(s.drum.theta_c), float(sc.T.value)
    ta_s = float(run.av.ta.value) * T
    Sa = float(run.av.Sa.value)
    omega = float(s.rotation_rate)
    theta_a = float(sc.angle(run.av.Sa).value)
    t, events = 0.0, []
    for _ in range(cfg["avalanches"]):
        tf_deg = s.failure.draw(rng, tc)
        t += float(gen.rest_duration(NUMPY_CTX, tf_deg, theta_a, omega))
        Se = float(run.Se(tf_deg))
        events.append((t, tf_deg, Se))
        theta_a = float(gen.theta_of_S(NUMPY_CTX, Sa, np.radians(tc), Se)) * 180 / math.pi
        t += ta_s
    return events, t + float(gen.rest_duration(NUMPY_CTX, TAIL_DEG, 0.0, omega))


def _sawtooth(run):
    """θ(t) of many avalanches under rotation Ω: rest at rate Ω (2.18), avalanche by the
    model with Ω neglected (Ω ≪ −dθ/dt, §2.2); failure angles drawn from the scene's
    distribution; Gaussian noise of the stated std added to every sample."""
    s, cfg = run.scene, run.scene.sawtooth
    if run.av.ta.value == float("inf"):
        fail(s.path, "outputs", "want", "the sawtooth needs avalanches that arrest in finite "
             f"time (S_f* = {float(run.sf):.6g} is overdamped, §3.3)")
    run.effect("rotation")
    if s.failure.std is not None:
        run.effect("failure_distribution")
    dt = float(cfg["sample_interval"])
    # the history lasts at least the avalanches themselves: refuse before drawing events
    _check_samples(s, cfg["avalanches"] * float(run.av.ta.value) * float(run.scales.T.value), dt)
    rng = np.random.default_rng(cfg["seed"])
    events, t_end = _events(run, rng)
    _check_samples(s, t_end, dt)
    t_star, S_star, q_star = curve(run.av, cfg["curve_samples"])
    T = float(run.scales.T.value)
    # Hermite interpolation with the model's own slope dS*/dt* = −8 q* (2.33)
    from scipy.interpolate import CubicHermiteSpline  # SciPy on first use

    S_of_t = CubicHermiteSpline(t_star * T, S_star, -8 * q_star / T)
    t = np.arange(0.0, t_end, dt)
    theta = _assemble(t, events, S_of_t, t_star[-1] * T, S_star[-1], s)
    if cfg["noise"] > 0:
        run.effect("noise")
        theta = theta + rng.normal(0.0, float(cfg["noise"]), t.size)
    tf = np.array([e[0] for e in events])
    return {"history": Table((("t", "s", tuple(t)), ("theta", "deg", tuple(theta)))),
            "events": Table((("t_f", "s", tuple(tf)),
                             ("theta_f", "deg", tuple(e[1] for e in events))))}


def _check_samples(scene, duration, dt):
    if duration / dt > HISTORY_MAX:
        fail(scene.path, "sawtooth", "sample_interval", f"{dt:g} s over {duration:.4g} s of "
             f"history gives {duration / dt:.3g} samples; at most {HISTORY_MAX:.0e} are made "
             "(raise sample_interval or lower avalanches)")


def _assemble(t, events, S_of_t, duration, Sa, scene):
    """Piecewise θ(t): rotation at Ω between avalanches, the model curve during them."""
    tc, omega = np.radians(float(scene.drum.theta_c)), float(scene.rotation_rate)
    theta = np.empty_like(t)
    start, theta0 = 0.0, events[0][1] - omega * events[0][0]
    for tf, _, Se in events:
        rest = (t >= start) & (t < tf)
        theta[rest] = theta0 + omega * (t[rest] - start)
        moving = (t >= tf) & (t < tf + duration)
        theta[moving] = np.degrees(gen.theta_of_S(NUMPY_CTX, S_of_t(t[moving] - tf), tc, Se))
        start = tf + duration
        theta0 = np.degrees(float(gen.theta_of_S(NUMPY_CTX, Sa, tc, Se)))
    tail = t >= start
    theta[tail] = theta0 + omega * (t[tail] - start)
    if not np.all(np.isfinite(theta)):
        raise CheckFailed("the sawtooth history is not finite")
    return theta


def _detr_onset(run):
    td = run.av.td
    return run.scales.time(td) if td is not None else Estimate(float("inf"), 0, "s")


def _brittleness_output(run):
    return Estimate(run.sf, abs(run.sf) * run.ctx.eps)


def _surface_velocity(run):
    return run.scales.velocity(run.av.state_at(run.av.te.value).u_s)


#: output name -> function of the lazy run; each touches only what it needs.
OUTPUTS = {
    "slope_brittleness": _brittleness_output,
    "erosion_angle": lambda r: dim.erosion_angle(r.scene.drum.theta_c,
                                                 r.Se(r.scene.failure.mean), r.scene.dps),
    "scales": lambda r: {"H": r.scales.H, "T": r.scales.T, "U": r.scales.U},
    "peak_discharge": lambda r: r.scales.discharge(r.av.qe),
    "peak_thickness": lambda r: r.scales.depth(r.av.he),
    "peak_surface_velocity": _surface_velocity,
    "peak_rate": lambda r: r.scales.rate(_peak_rate_star(r)),
    "entrainment_duration": lambda r: r.scales.time(r.av.te),
    "velocity_profile_at_peak": _velocity_profile,
    "detrainment_onset": _detr_onset,
    "arrest_angle": lambda r: r.scales.angle(r.av.Sa),
    "arrest_correlation": lambda r: r.lift(r.av.Sa) / _brittleness_output(r),
    "avalanche_duration": lambda r: r.scales.time(r.av.ta),
    "theta_history": _theta_history,
    "sawtooth": _sawtooth,
}
ALIASES = {"durations": ("entrainment_duration", "detrainment_onset", "avalanche_duration")}


def run(scene, variant=None):
    """Compute the scene's requested outputs (only the stages they need)."""
    r = _Run(scene)
    outputs = tuple((name, OUTPUTS[name](r)) for name in scene.outputs)
    return SceneResult(scene=scene.name, path=scene.path, ran=r.ran(), outputs=outputs,
                       dps=scene.dps, variant=variant)


def run_file(path, variant=None):
    """:func:`~slump.series.physical.scenes.model.load` then :func:`run`."""
    from slump.series.physical.scenes.model import load

    return run(load(path, variant), variant)
