"""Scenes: a drum, its grains and angles in a TOML file, and the outputs wanted.

A scene is read and checked completely by :func:`load` (bad input raises
:class:`~eigen.errors.InputError` naming the file and the key) and computed by
:func:`run`, which touches only the stages the requested outputs need: the
closed forms of §3.1 for peak quantities, the root finder and bypass series
(§3.2) for the detrainment onset, the integrator (§3.3) for arrest.  The result
lists the stages and effects that ran.

File layout (units are part of the value: ``"500 mm"``, ``"23.7 deg"``)::

    [scene]    name, description?
    [drum]     L, or R and l; W? (recorded only); rotation_rate? (Ω)
    [grains]   D; chi? (default 1, §5.1); g? (default "9.81 m/s^2")
    [angles]   theta_c; exactly one of theta_e, Theta_e (5.5), S_f
    [failure]  theta_f, or distribution = "normal" with mean, std, seed?
    [outputs]  want = [names of OUTPUTS or ALIASES]
    [theta_history]  samples?          [sawtooth]  avalanches, sample_interval,
    [solver]   dps?                                noise?, seed?, curve_samples?
    [paper]    printed values, compared by papers.table3 / papers.table4; not used here

With ``Theta_e`` or ``S_f`` the brittleness is constant, S_f* = 1/Θ_e (§5.1), and the
slope scale follows from θ_f by inverting (2.37): S_e = (tan θ_f - tan θ_c)/S_f*.
With ``theta_e`` the brittleness is (2.37) of the three angles.  Single-avalanche
outputs use the mean failure angle of a distribution (as Table 3 does).
"""

import math
import tomllib
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from types import SimpleNamespace

import mpmath
import numpy as np
from scipy.interpolate import CubicHermiteSpline
from slump.eigen.errors import CheckFailed, InputError
from slump.symbolic import generated as gen

from . import dimensional as dim
from .avalanche import Avalanche
from .detrainment import sample
from .estimate import Estimate

#: unit -> factor to the internal unit (mm, deg, deg/s, mm/s², s).
UNITS = {
    "length": ("mm", {"mm": 1, "cm": 10, "m": 1000}),
    "angle": ("deg", {"deg": 1, "rad": 180 / mpmath.pi}),
    "rate": ("deg/s", {"deg/s": 1, "rad/s": 180 / mpmath.pi, "rpm": 6}),
    "acceleration": ("mm/s^2", {"mm/s^2": 1, "m/s^2": 1000}),
    "time": ("s", {"s": 1, "ms": mpmath.mpf(1) / 1000}),
    "discharge": ("mm^2/s", {"mm^2/s": 1, "cm^2/s": 100, "m^2/s": 10**6}),
}

SECTIONS = {
    "scene": {"name", "description"},
    "drum": {"L", "R", "l", "W", "rotation_rate"},
    "grains": {"D", "chi", "g"},
    "angles": {"theta_c", "theta_e", "Theta_e", "S_f"},
    "failure": {"theta_f", "distribution", "mean", "std", "seed"},
    "outputs": {"want"},
    "theta_history": {"samples"},
    "sawtooth": {"avalanches", "sample_interval", "noise", "seed", "curve_samples"},
    "solver": {"dps"},
    "paper": None,  # printed values: "number unit" strings, checked by _paper
    "variants": None,  # named replacements of whole sections, chosen by load(variant=)
}
#: rotation (deg) recorded after the last arrest of a sawtooth.
TAIL_DEG = 1.0
REQUIRED = ("scene", "drum", "grains", "angles", "failure", "outputs")

#: numpy context for the generated closed forms applied to sampled (float) histories.
NUMPY_CTX = SimpleNamespace(atan=np.arctan, tan=np.tan, cos=np.cos, sqrt=np.sqrt,
                            mpf=float, pi=np.pi)


def _fail(path, section, key, message):
    where = f"[{section}] {key}" if key else f"[{section}]"
    raise InputError(f"{path}: {where}: {message}")


# --- reading -------------------------------------------------------------------------
@dataclass(frozen=True)
class _Reader:
    """Typed access to one parsed TOML file, with errors naming file and key."""

    path: str
    data: dict

    def section(self, name):
        return self.data.get(name, {})

    def has(self, section, key):
        return key in self.section(section)

    def raw(self, section, key):
        if not self.has(section, key):
            _fail(self.path, section, key, "missing key")
        return self.section(section)[key]

    def quantity(self, section, key, kind):
        """A ``"number unit"`` string in the internal unit of ``kind`` (mpmath number)."""
        internal, factors = UNITS[kind]
        value = self.raw(section, key)
        parts = value.split(None, 1) if isinstance(value, str) else []
        if len(parts) != 2:
            _fail(self.path, section, key,
                  f"expected a string 'number unit' in {kind} units ({', '.join(factors)}), "
                  f"got {value!r}")
        if parts[1].strip() not in factors:
            _fail(self.path, section, key, f"unit {parts[1].strip()!r} is not a {kind} unit "
                  f"(use {', '.join(factors)})")
        return self._mpf(section, key, parts[0]) * factors[parts[1].strip()]

    def number(self, section, key, default=None):
        """A dimensionless number (TOML int/float or numeric string without unit)."""
        if default is not None and not self.has(section, key):
            return mpmath.mpf(default)
        value = self.raw(section, key)
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            _fail(self.path, section, key, f"expected a dimensionless number, got {value!r}")
        return self._mpf(section, key, str(value))

    def integer(self, section, key, default, lo, hi):
        value = self.section(section).get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            _fail(self.path, section, key, f"expected an integer in [{lo}, {hi}], got {value!r}")
        return value

    def printed(self, section, key):
        """A ``"number unit"`` string in any known unit, or a bare number (unit "–")."""
        value = self.raw(section, key)
        parts = str(value).split(None, 1)
        if len(parts) == 1:
            return dim.Quantity(self._mpf(section, key, parts[0]), mpmath.mpf(0), "–")
        for internal, factors in UNITS.values():
            if parts[1].strip() in factors:
                v = self._mpf(section, key, parts[0]) * factors[parts[1].strip()]
                return dim.Quantity(v, mpmath.mpf(0), internal)
        _fail(self.path, section, key, f"unknown unit {parts[1].strip()!r}")

    def _mpf(self, section, key, text):
        try:
            v = mpmath.mpf(text.strip())
        except (ValueError, TypeError):
            _fail(self.path, section, key, f"{text!r} is not a number")
        if not mpmath.isfinite(v):
            _fail(self.path, section, key, f"{text!r} is not finite")
        return v


def _check_layout(reader):
    for name, value in reader.data.items():
        if name not in SECTIONS:
            _fail(reader.path, name, None, f"unknown section (known: {', '.join(SECTIONS)})")
        if not isinstance(value, dict):
            _fail(reader.path, name, None, "must be a table")
        allowed = SECTIONS[name]
        for key in value if allowed is not None else ():
            if key not in allowed:
                _fail(reader.path, name, key, f"unknown key (known: {', '.join(sorted(allowed))})")
    for name in REQUIRED:
        if name not in reader.data:
            _fail(reader.path, name, None, "missing section")


def _positive(reader, section, key, value, unit):
    if value <= 0:
        _fail(reader.path, section, key, f"must be positive, got {mpmath.nstr(value, 8)} {unit}")
    return value


# --- the scene -----------------------------------------------------------------------
@dataclass(frozen=True)
class Failure:
    """The failure angle θ_f (deg): one value, or a normal distribution (mean, std, seed)."""

    mean: object
    std: object = None
    seed: int = 0

    def draw(self, rng, minimum):
        """One θ_f (float deg) from the distribution, above ``minimum`` (rejection)."""
        if self.std is None:
            return float(self.mean)
        for _ in range(1000):
            v = rng.normal(float(self.mean), float(self.std))
            if v > minimum:
                return v
        raise InputError(f"failure angles drawn from N({self.mean}, {self.std}) never exceed "
                         f"{minimum:.4g} deg")


@dataclass(frozen=True)
class Brittleness:
    """How S_f* is set: ``kind`` is "theta_e" (deg), "Theta_e" or "S_f" (–)."""

    kind: str
    value: object

    @property
    def constant(self):
        """True when S_f* does not depend on θ_f (Θ_e or S_f given, §5.1)."""
        return self.kind != "theta_e"


@dataclass(frozen=True)
class Scene:
    """A checked scene: geometry, grains, angles, failure, requested outputs, settings."""

    name: str
    path: str
    drum: dim.Drum
    width: object
    rotation_rate: object
    brittleness: Brittleness
    failure: Failure
    outputs: tuple
    samples: int
    sawtooth: dict
    dps: int
    description: str = ""
    paper: dict = field(default_factory=dict)
    paper_table: str = ""


def _geometry(r):
    if r.has("drum", "L"):
        if r.has("drum", "R") or r.has("drum", "l"):
            _fail(r.path, "drum", "L", "give either L or R and l, not both")
        return _positive(r, "drum", "L", r.quantity("drum", "L", "length"), "mm")
    R = _positive(r, "drum", "R", r.quantity("drum", "R", "length"), "mm")
    l_ = r.quantity("drum", "l", "length")
    if not 0 <= l_ < R:
        _fail(r.path, "drum", "l", f"fill offset l = {mpmath.nstr(l_, 8)} mm must satisfy "
              f"0 ≤ l < R = {mpmath.nstr(R, 8)} mm")
    return dim.slope_length(R, l_).value


def _drum(r):
    L = _geometry(r)
    D = _positive(r, "grains", "D", r.quantity("grains", "D", "length"), "mm")
    chi = _positive(r, "grains", "chi", r.number("grains", "chi", default=1), "")
    g = (r.quantity("grains", "g", "acceleration") if r.has("grains", "g")
         else mpmath.mpf("9810"))
    _positive(r, "grains", "g", g, "mm/s^2")
    tc = r.quantity("angles", "theta_c", "angle")
    if not 0 < tc < 90:
        _fail(r.path, "angles", "theta_c", f"must lie in (0, 90) deg, got {mpmath.nstr(tc, 8)}")
    return dim.Drum(L=L, D=D, chi=chi, g=g, theta_c=tc)


def _failure(r, theta_c):
    sec = r.section("failure")
    if "theta_f" in sec:
        extra = {"distribution", "mean", "std", "seed"} & set(sec)
        if extra:
            _fail(r.path, "failure", sorted(extra)[0], "give either theta_f or a distribution")
        f = Failure(mean=r.quantity("failure", "theta_f", "angle"))
        key = "theta_f"
    else:
        if r.raw("failure", "distribution") != "normal":
            _fail(r.path, "failure", "distribution", "only 'normal' is supported")
        std = r.quantity("failure", "std", "angle")
        if std < 0:
            _fail(r.path, "failure", "std", "must be ≥ 0")
        f = Failure(mean=r.quantity("failure", "mean", "angle"), std=std,
                    seed=r.integer("failure", "seed", 0, 0, 2**32 - 1))
        key = "mean"
    if f.mean <= theta_c:
        _fail(r.path, "failure", key, f"θ_f = {mpmath.nstr(f.mean, 8)} deg must exceed "
              f"θ_c = {mpmath.nstr(theta_c, 8)} deg")
    return f


def _brittleness(r, drum, theta_f):
    given = [k for k in ("theta_e", "Theta_e", "S_f") if r.has("angles", k)]
    if len(given) != 1:
        _fail(r.path, "angles", "theta_e" if not given else given[1],
              "give exactly one of theta_e, Theta_e, S_f")
    kind = given[0]
    if kind == "theta_e":
        value = r.quantity("angles", kind, "angle")
        if not drum.theta_c < value < theta_f:
            _fail(r.path, "angles", kind, f"θ_e = {mpmath.nstr(value, 8)} deg must lie between "
                  f"θ_c and θ_f (otherwise S_f* ≤ 1 and no avalanche starts, §3.1)")
    else:
        value = r.number("angles", kind)
        ok = 0 < value < 1 if kind == "Theta_e" else value > 1
        if not ok:
            _fail(r.path, "angles", kind, f"{mpmath.nstr(value, 8)} must lie in "
                  + ("(0, 1) (5.5)" if kind == "Theta_e" else "(1, ∞): S_f* ≤ 1 never avalanches"))
    return Brittleness(kind, value)


def _outputs(r):
    want = r.raw("outputs", "want")
    if not isinstance(want, list) or not want or not all(isinstance(w, str) for w in want):
        _fail(r.path, "outputs", "want", "expected a non-empty list of output names")
    names = []
    for w in want:
        if w not in OUTPUTS and w not in ALIASES:
            _fail(r.path, "outputs", "want", f"unknown output {w!r} (known: "
                  f"{', '.join(list(OUTPUTS) + list(ALIASES))})")
        names += [n for n in ALIASES.get(w, (w,)) if n not in names]
    return tuple(names)


def _sawtooth_settings(r, outputs, brittleness, failure):
    if "sawtooth" not in outputs:
        return {}
    if not r.has("drum", "rotation_rate"):
        _fail(r.path, "drum", "rotation_rate", "missing key (the sawtooth output needs Ω)")
    if not brittleness.constant and failure.std is not None:
        _fail(r.path, "angles", "theta_e", "a sawtooth with a failure distribution needs a "
              "constant brittleness: give Theta_e or S_f (§5.1)")
    dt = _positive(r, "sawtooth", "sample_interval",
                   r.quantity("sawtooth", "sample_interval", "time"), "s")
    noise = (r.quantity("sawtooth", "noise", "angle") if r.has("sawtooth", "noise")
             else mpmath.mpf(0))
    if noise < 0:
        _fail(r.path, "sawtooth", "noise", "must be ≥ 0")
    return {"avalanches": r.integer("sawtooth", "avalanches", None, 1, 10000),
            "sample_interval": dt, "noise": noise,
            "seed": r.integer("sawtooth", "seed", 0, 0, 2**32 - 1),
            "curve_samples": r.integer("sawtooth", "curve_samples", 61, 9, 2001)}


def _paper(r):
    """The printed values of [paper] as Quantities (key "table" names the paper table)."""
    return {k: r.printed("paper", k) for k in r.section("paper") if k != "table"}


def _select(path, data, variant):
    """``data`` with the sections of ``[variants.<variant>]`` replacing the base ones."""
    variants = data.pop("variants", {})
    if not isinstance(variants, dict) or not all(isinstance(v, dict) for v in variants.values()):
        _fail(path, "variants", None, "must hold tables [variants.NAME.SECTION]")
    if variant is None:
        return data
    if variant not in variants:
        _fail(path, "variants", variant, f"unknown variant (known: {', '.join(variants) or '-'})")
    return {**data, **variants[variant]}


def load(path, variant=None):
    """Read and check the scene file ``path`` (optionally one of its ``[variants]``);
    raises InputError naming the file and the key."""
    path = str(path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise InputError(f"{path}: cannot read scene file ({exc.strerror})") from exc
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML ({exc})") from exc
    r = _Reader(path, _select(path, data, variant))
    _check_layout(r)
    drum = _drum(r)
    failure = _failure(r, drum.theta_c)
    brittleness = _brittleness(r, drum, failure.mean)
    outputs = _outputs(r)
    omega = r.quantity("drum", "rotation_rate", "rate") if r.has("drum", "rotation_rate") else None
    if omega is not None:
        _positive(r, "drum", "rotation_rate", omega, "deg/s")
    name = r.raw("scene", "name")
    if not isinstance(name, str) or not name:
        _fail(path, "scene", "name", "expected a non-empty string")
    return Scene(
        name=name, path=path, drum=drum,
        width=r.quantity("drum", "W", "length") if r.has("drum", "W") else None,
        rotation_rate=omega, brittleness=brittleness, failure=failure, outputs=outputs,
        samples=r.integer("theta_history", "samples", 41, 3, 2001),
        sawtooth=_sawtooth_settings(r, outputs, brittleness, failure),
        dps=r.integer("solver", "dps", 15, 5, 50),
        description=str(r.section("scene").get("description", "")),
        paper=_paper(r), paper_table=str(r.section("paper").get("table", "")))


# --- computing -----------------------------------------------------------------------
@dataclass(frozen=True)
class Table:
    """Columns of sampled values: ``columns`` is a tuple of (name, unit, values)."""

    columns: tuple

    def as_dict(self):
        return {name: {"unit": unit, "values": [float(v) for v in values]}
                for name, unit, values in self.columns}

    def column(self, name):
        for n, _, values in self.columns:
            if n == name:
                return np.asarray(values, dtype=float)
        raise KeyError(name)

    def csv(self):
        head = ",".join(f"{n} ({u})" for n, u, _ in self.columns)
        rows = zip(*(v for _, _, v in self.columns), strict=True)
        return head + "\n" + "\n".join(",".join(f"{float(x):.10g}" for x in row)
                                       for row in rows) + "\n"


@dataclass(frozen=True)
class SceneResult:
    """Outputs of one scene run: ``outputs`` is a tuple of (name, Quantity | Table | dict)
    pairs; ``ran`` the stages and effects that ran, in order."""

    scene: str
    path: str
    ran: tuple
    outputs: tuple

    def __getitem__(self, name):
        return dict(self.outputs)[name]

    def as_json(self):
        return {"scene": self.scene, "ran": list(self.ran),
                "outputs": {n: _jsonable(v) for n, v in self.outputs}}


def _jsonable(v):
    if isinstance(v, (dim.Quantity, Table)):
        return v.as_dict()
    return {k: _jsonable(x) for k, x in v.items()}


def brittleness_and_scales(scene):
    """S_f* and the :class:`~series.dimensional.Scales` of a loaded scene (mean θ_f),
    exactly as a scene run computes them."""
    run = _Run(scene)
    return run.sf, run.scales


class _Run:
    """Lazy computation state of one scene run; every attribute is built on first use."""

    def __init__(self, scene):
        self.scene = scene
        self.effects = []

    def effect(self, name):
        if name not in self.effects:
            self.effects.append(name)

    @cached_property
    def sf(self):
        """S_f* at the mean failure angle (2.37) or 1/Θ_e (§5.1)."""
        b, s = self.scene.brittleness, self.scene
        with mpmath.workdps(s.dps + dim.GUARD):
            if b.kind == "S_f":
                return +b.value
            if b.kind == "Theta_e":
                return 1 / b.value
            return dim.brittleness(s.failure.mean, s.drum.theta_c, b.value, s.dps).value

    def Se(self, theta_f):
        """S_e (–) for failure angle θ_f (deg), (2.37) inverted."""
        return dim.slope_scale(theta_f, self.scene.drum.theta_c, self.sf, self.scene.dps).value

    @cached_property
    def scales(self):
        self.effect("scales")
        return dim.scales(self.scene.drum, self.Se(self.scene.failure.mean), self.scene.dps)

    @cached_property
    def av(self):
        return Avalanche(mpmath.nstr(self.sf, self.scene.dps + dim.GUARD), dps=self.scene.dps)

    def ran(self):
        return tuple(["scales"] * ("scales" in self.effects) + list(self.av.ran if "av" in
                     self.__dict__ else []) + [e for e in self.effects if e != "scales"])


def _ratio(a, b):
    with mpmath.workdps(30):
        v = a.value / b.value
        return Estimate(v, abs(a.error / b.value) + abs(v * b.error / b.value))


def _peak_rate_star(run):
    """(dS*/dt*)_e = -8 q_e* (2.33) at the end of entrainment."""
    qe = run.av.qe
    return Estimate(-8 * qe.value, 8 * qe.error)


def _velocity_profile(run):
    """u(y) at peak: the Bagnold profile (3.2) at h_e*, y from surface (mm), u (mm/s)."""
    n, sc, he = run.scene.samples, run.scales, run.av.he
    with mpmath.workdps(run.scene.dps + dim.GUARD):
        etas = [mpmath.mpf(k) / (n - 1) for k in range(n)]
        y = [sc.depth(Estimate(e * he.value, e * he.error)).value for e in etas]
        u = [sc.velocity(Estimate(gen.bagnold_u(mpmath.mp, e, he.value), 0)).value for e in etas]
    return Table((("y", "mm", tuple(y)), ("u", "mm/s", tuple(u))))


def curve(av, n, t_end=None):
    """The dimensionless history (t*, S*, q*) of one avalanche, ``n`` samples per stage.

    Entrainment and bypass are sampled at uniform times up to t_d* (or to ``t_end``,
    default 4 t_e*, when the avalanche never detrains); detrainment is sampled on the
    integrator's own variable s = ln(ū_d*/ū*) (no time inversion near the arrest, where
    t*(s) flattens) and closed by the rest state (t_a*, S_a*, 0).
    """
    td = av.td
    if td is None:
        t_end = 4 * av.te.value if t_end is None else t_end
        return _uniform(av, n, t_end, closed=True)
    t, S, q = _uniform(av, n, td.value, closed=False)
    td_, Sd_, qd_ = _detrainment_samples(av, n)
    return (np.concatenate([t, td_, [float(av.ta.value)]]),
            np.concatenate([S, Sd_, [float(av.Sa.value)]]),
            np.concatenate([q, qd_, [0.0]]))


def _real(v):
    """A float from an mpmath value whose imaginary part is rounding at a stage boundary
    (e.g. q* = (…)^{5/8} of a base -1e-30 at t* = 0)."""
    if abs(mpmath.im(v)) > 1e-10 * (1 + abs(mpmath.re(v))):
        raise CheckFailed(f"complex state value {v}")
    return float(mpmath.re(v))


def _uniform(av, n, t_end, closed):
    stop = n if closed else n - 1
    ts = [t_end * k / (n - 1) for k in range(stop)]
    states = [av.state_at(t) for t in ts]
    return (np.array([float(t) for t in ts]), np.array([_real(s.S.value) for s in states]),
            np.array([_real(s.q.value) for s in states]))


def _detrainment_samples(av, n):
    """(t*, S*, q*) on the detrainment trajectory at uniform s ∈ [0, L) (§3.3)."""
    traj = av.detrainment[0]
    length = float(traj.length)
    rows = []
    for k in range(n):
        t, S, h, ub = (float(v) for v in sample(traj, length * k / n))
        rows.append((t, S, h * ub))
    rows = [r for i, r in enumerate(rows) if i == 0 or r[0] > rows[i - 1][0] + 1e-12]
    t, S, q = (np.array(c) for c in zip(*rows, strict=True))
    keep = t < float(av.ta.value) - 1e-9
    return t[keep], S[keep], q[keep]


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
    model with Ω neglected (Ω ≪ -dθ/dt, §2.2); failure angles drawn from the scene's
    distribution; Gaussian noise of the stated std added to every sample."""
    s, cfg = run.scene, run.scene.sawtooth
    run.effect("rotation")
    if s.failure.std is not None:
        run.effect("failure_distribution")
    if run.av.ta.value == mpmath.inf:
        _fail(s.path, "outputs", "want", "the sawtooth needs avalanches that arrest in finite "
              f"time (S_f* = {mpmath.nstr(run.sf, 6)} is overdamped, §3.3)")
    t_star, S_star, q_star = curve(run.av, cfg["curve_samples"])
    T = float(run.scales.T.value)
    # Hermite interpolation with the model's own slope dS*/dt* = -8 q* (2.33)
    S_of_t = CubicHermiteSpline(t_star * T, S_star, -8 * q_star / T)
    rng = np.random.default_rng(cfg["seed"])
    events, t_end = _events(run, rng)
    t = np.arange(0.0, t_end, float(cfg["sample_interval"]))
    theta = _assemble(t, events, S_of_t, t_star[-1] * T, S_star[-1], s)
    if cfg["noise"] > 0:
        run.effect("noise")
        theta = theta + rng.normal(0.0, float(cfg["noise"]), t.size)
    tf = np.array([e[0] for e in events])
    return {"history": Table((("t", "s", tuple(t)), ("theta", "deg", tuple(theta)))),
            "events": Table((("t_f", "s", tuple(tf)),
                             ("theta_f", "deg", tuple(e[1] for e in events))))}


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
    return theta


def _detr_onset(run):
    td = run.av.td
    return run.scales.time(td) if td is not None else dim.Quantity(mpmath.inf, 0, "s")


#: output name -> function of the lazy run; each touches only what it needs.
OUTPUTS = {
    "slope_brittleness": lambda r: dim.Quantity(r.sf, abs(r.sf) * mpmath.mpf(10) ** -r.scene.dps,
                                                "–"),
    "erosion_angle": lambda r: dim.erosion_angle(r.scene.drum.theta_c,
                                                 r.Se(r.scene.failure.mean), r.scene.dps),
    "scales": lambda r: {"H": r.scales.H, "T": r.scales.T, "U": r.scales.U},
    "peak_discharge": lambda r: r.scales.discharge(r.av.qe),
    "peak_thickness": lambda r: r.scales.depth(r.av.he),
    "peak_surface_velocity": lambda r: r.scales.velocity(r.av.entrainment.ue),
    "peak_rate": lambda r: r.scales.rate(_peak_rate_star(r)),
    "entrainment_duration": lambda r: r.scales.time(r.av.te),
    "velocity_profile_at_peak": _velocity_profile,
    "detrainment_onset": _detr_onset,
    "arrest_angle": lambda r: r.scales.angle(r.av.Sa),
    "arrest_correlation": lambda r: _quantity(_ratio(r.av.Sa, Estimate(r.sf, 0)), "–"),
    "avalanche_duration": lambda r: r.scales.time(r.av.ta),
    "theta_history": _theta_history,
    "sawtooth": _sawtooth,
}
ALIASES = {"durations": ("entrainment_duration", "detrainment_onset", "avalanche_duration")}


def _quantity(est, unit):
    return dim.Quantity(est.value, est.error, unit)


def run(scene):
    """Compute the scene's requested outputs (only the stages they need)."""
    r = _Run(scene)
    outputs = tuple((name, OUTPUTS[name](r)) for name in scene.outputs)
    return SceneResult(scene=scene.name, path=scene.path, ran=r.ran(), outputs=outputs)


def run_file(path, variant=None):
    """:func:`load` then :func:`run`."""
    return run(load(path, variant))


def write(result, out_dir):
    """Write ``result.json`` and one CSV per table output into ``out_dir``; returns paths."""
    import json

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = Path(result.path).stem
    paths = [out / f"{stem}.json"]
    paths[0].write_text(json.dumps(result.as_json(), indent=1) + "\n", encoding="utf-8")
    for name, value in result.outputs:
        tables = {name: value} if isinstance(value, Table) else (
            {f"{name}_{k}": v for k, v in value.items() if isinstance(v, Table)}
            if isinstance(value, dict) else {})
        for tname, table in tables.items():
            p = out / f"{stem}_{tname}.csv"
            p.write_text(table.csv(), encoding="utf-8")
            paths.append(p)
    return paths
