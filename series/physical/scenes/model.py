"""The scene model: a drum, its grains and angles, the failure angle and the outputs wanted,
read and checked completely by :func:`load` before anything is computed."""

import tomllib
from dataclasses import dataclass, field

from slump.eigen.accuracy import DEFAULT_DPS
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.eigen.validate import SF_MAX
from slump.series.physical import dimensional as dim
from slump.series.physical.scenes.schema import Reader, check_layout, fail

#: largest S_f* a scene may imply (the limit of the method, as for ``--sf``).
#: digits of the solution a scene may ask for ([solver] dps).
SCENE_DPS = (5, 50)
#: largest number of avalanches of a sawtooth and of samples of one of its curves.
AVALANCHES_MAX = 10_000
CURVE_SAMPLES = (9, 2001)
#: samples of a θ(t) history or of the peak profile.
HISTORY_SAMPLES = (3, 2001)
#: largest scene file read (bytes, counted as read: a /proc file reports size 0).
SCENE_MAX = 1 << 24


@dataclass(frozen=True)
class Failure:
    """The failure angle θ_f (deg): one value, or a normal distribution (mean, std, seed)."""

    mean: object
    std: object = None
    seed: int = 0

    def draw(self, rng, minimum):
        """One θ_f (float deg) from the distribution, in (``minimum``, 90) (rejection)."""
        if self.std is None:
            return float(self.mean)
        for _ in range(1000):
            v = rng.normal(float(self.mean), float(self.std))
            if minimum < v < 90:
                return v
        raise InputError(f"failure angles drawn from N({float(self.mean):g}, "
                         f"{float(self.std):g}) never lie between {minimum:.4g} and 90 deg")


@dataclass(frozen=True)
class Brittleness:
    """How S_f* is set: ``kind`` is "theta_e" (deg), "Theta_e" or "S_f" (dimensionless)."""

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
            fail(r.path, "drum", "L", "give either L or R and l, not both")
        return r.quantity("drum", "L", "length")
    R = r.quantity("drum", "R", "length")
    l_ = r.quantity("drum", "l", "length", lo=0)
    if not l_ < R:
        fail(r.path, "drum", "l", f"fill offset l = {float(l_):.8g} mm must satisfy "
             f"0 <= l < R = {float(R):.8g} mm")
    return dim.slope_length(R, l_).value


def _drum(r):
    L = _geometry(r)
    D = r.quantity("grains", "D", "length")
    chi = r.number("grains", "chi", default=1, lo=0, hi=1000)
    g = r.quantity("grains", "g", "acceleration") if r.has("grains", "g") else 9810
    tc = r.quantity("angles", "theta_c", "angle")
    return dim.Drum(L=L, D=D, chi=chi, g=g, theta_c=tc)


def _failure(r, theta_c):
    sec = r.section("failure")
    if "theta_f" in sec:
        extra = {"distribution", "mean", "std", "seed"} & set(sec)
        if extra:
            fail(r.path, "failure", sorted(extra)[0], "give either theta_f or a distribution")
        f = Failure(mean=r.quantity("failure", "theta_f", "angle"))
        key = "theta_f"
    else:
        if r.raw("failure", "distribution") != "normal":
            fail(r.path, "failure", "distribution", "only 'normal' is supported")
        std = r.quantity("failure", "std", "angle", lo=0)
        f = Failure(mean=r.quantity("failure", "mean", "angle"), std=std,
                    seed=r.integer("failure", "seed", 0, 0, 2**32 - 1))
        key = "mean"
    if f.mean <= theta_c:
        fail(r.path, "failure", key, f"θ_f = {float(f.mean):.8g} deg must exceed "
             f"θ_c = {float(theta_c):.8g} deg")
    return f


def _brittleness(r, drum, theta_f, dps):
    given = [k for k in ("theta_e", "Theta_e", "S_f") if r.has("angles", k)]
    if len(given) != 1:
        fail(r.path, "angles", "theta_e" if not given else given[1],
             "give exactly one of theta_e, Theta_e, S_f")
    kind = given[0]
    if kind == "theta_e":
        value = r.quantity("angles", kind, "angle")
        if not drum.theta_c < value < theta_f:
            fail(r.path, "angles", kind, f"θ_e = {float(value):.8g} deg must lie between "
                 "θ_c and θ_f (otherwise S_f* <= 1 and no avalanche starts, §3.1)")
        sf = dim.brittleness(theta_f, drum.theta_c, value, dps).value
    elif kind == "Theta_e":
        value = r.number("angles", kind, lo=0, hi=1)
        sf = 1 / value
    else:
        value = r.number("angles", kind, lo=1, hi=float("inf"))
        sf = value
    if sf > SF_MAX:
        fail(r.path, "angles", kind, f"gives S_f* = {float(sf):.6g}, above {SF_MAX:.0e}, the "
             "limit of the method")
    return Brittleness(kind, value)


def _outputs(r, known, aliases):
    want = r.raw("outputs", "want")
    if not isinstance(want, list) or not want or not all(isinstance(w, str) for w in want):
        fail(r.path, "outputs", "want", "expected a non-empty list of output names")
    names = []
    for w in want:
        if w not in known and w not in aliases:
            fail(r.path, "outputs", "want", f"unknown output {w!r} (known: "
                 f"{', '.join(list(known) + list(aliases))})")
        names += [n for n in aliases.get(w, (w,)) if n not in names]
    return tuple(names)


def _sawtooth_settings(r, outputs, brittleness, failure):
    if "sawtooth" not in outputs:
        return {}
    if not r.has("drum", "rotation_rate"):
        fail(r.path, "drum", "rotation_rate", "missing key (the sawtooth output needs Ω)")
    if not brittleness.constant and failure.std is not None:
        fail(r.path, "angles", "theta_e", "a sawtooth with a failure distribution needs a "
             "constant brittleness: give Theta_e or S_f (§5.1)")
    noise = (r.quantity("sawtooth", "noise", "angle", lo=0) if r.has("sawtooth", "noise")
             else 0)
    return {"avalanches": r.integer("sawtooth", "avalanches", None, 1, AVALANCHES_MAX),
            "sample_interval": r.quantity("sawtooth", "sample_interval", "time"),
            "noise": noise, "seed": r.integer("sawtooth", "seed", 0, 0, 2**32 - 1),
            "curve_samples": r.integer("sawtooth", "curve_samples", 61, *CURVE_SAMPLES)}


def _paper(r):
    """The printed values of [paper] as Estimates (key "table" names the paper table)."""
    out = {}
    for k in r.section("paper"):
        if k != "table":
            value, unit = r.printed("paper", k)
            out[k] = Estimate(value, 0, unit)
    return out


def _select(path, data, variant):
    """``data`` with the sections of ``[variants.<variant>]`` replacing the base ones."""
    variants = data.pop("variants", {})
    if not isinstance(variants, dict) or not all(isinstance(v, dict) for v in variants.values()):
        fail(path, "variants", None, "must hold tables [variants.NAME.SECTION]")
    if variant is None:
        return data
    if variant not in variants:
        fail(path, "variants", variant, f"unknown variant (known: {', '.join(variants) or '-'})")
    return {**data, **variants[variant]}


def _parse(path):
    try:
        with open(path, "rb") as fh:
            raw = fh.read(SCENE_MAX + 1)
    except OSError as exc:
        raise InputError(f"{path}: cannot read scene file ({exc.strerror})") from exc
    if len(raw) > SCENE_MAX:
        raise InputError(f"{path}: a scene file has at most {SCENE_MAX} bytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start} is invalid)") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML ({' '.join(str(exc).split())})") from None
    except RecursionError:
        raise InputError(f"{path}: not valid TOML (nested too deeply)") from None


def load(path, variant=None):
    """Read and check the scene file ``path`` (optionally one of its ``[variants]``);
    raises InputError naming the file and the key."""
    from slump.series.physical.scenes.outputs import ALIASES, OUTPUTS

    path = str(path)
    r = Reader(path, _select(path, _parse(path), variant))
    check_layout(r)
    dps = r.integer("solver", "dps", DEFAULT_DPS, *SCENE_DPS)
    drum = _drum(r)
    failure = _failure(r, drum.theta_c)
    brittleness = _brittleness(r, drum, failure.mean, dps)
    outputs = _outputs(r, OUTPUTS, ALIASES)
    omega = r.quantity("drum", "rotation_rate", "rate") if r.has("drum", "rotation_rate") else None
    name = r.raw("scene", "name")
    if not isinstance(name, str) or not name or not name.isprintable():
        fail(path, "scene", "name", "expected a non-empty printable string")
    return Scene(
        name=name, path=path, drum=drum,
        width=r.quantity("drum", "W", "length") if r.has("drum", "W") else None,
        rotation_rate=omega, brittleness=brittleness, failure=failure, outputs=outputs,
        samples=r.integer("theta_history", "samples", 41, *HISTORY_SAMPLES),
        sawtooth=_sawtooth_settings(r, outputs, brittleness, failure), dps=dps,
        description=str(r.section("scene").get("description", "")),
        paper=_paper(r), paper_table=str(r.section("paper").get("table", "")))
