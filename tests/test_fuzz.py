"""Property-based fuzzing (hypothesis) of the number parser, the command-line argument
types and the scene reader: whatever they are given, they return a value or refuse it with
the one exception the command line turns into exit status 2 — never anything else.

Expected values: a valid decimal string parses to exactly the value ``decimal.Decimal``
gives it (an independent exact parser); a refused one raises InputError (or argparse's
ArgumentTypeError for the argument types) with a message of one line.
"""

import argparse
import json
import string
from decimal import Decimal
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from slump.eigen.errors import InputError
from slump.eigen.inputs import parse_decimal
from slump.series.app.cli import common
from slump.series.physical import scenes

FUZZ = settings(max_examples=300, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
DECIMAL = r"[+-]?([0-9]{1,30}(\.[0-9]{0,30})?|\.[0-9]{1,30})([eE][+-]?[0-9]{1,4})?"


def _exact(x):
    return Fraction(x.numerator, x.denominator) * Fraction(10) ** x.exponent


@FUZZ
@given(st.from_regex(DECIMAL, fullmatch=True))
def test_valid_decimals_parse_exactly(text):
    """Every plain decimal string parses to the exact value Decimal reads from it."""
    assert _exact(parse_decimal(text, "x")) == Fraction(Decimal(text))


@FUZZ
@given(st.text(max_size=60) | st.text(alphabet=string.printable, max_size=20)
       | st.from_regex(DECIMAL, fullmatch=True).map(lambda s: s + " "))
def test_any_text_parses_or_is_refused_with_one_line(text):
    """Any string: an ExactReal, or InputError with a one-line message naming the value."""
    try:
        value = parse_decimal(text, "S_f*")
    except InputError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("S_f*")
        return
    assert _exact(value) == Fraction(Decimal(text))


ARGUMENT_TYPES = {
    "slope": common.slope(above_one=True),
    "count": common.count("--n", 1, 400),
    "real": common.real("--dsigma", 0, 1, lo_open=True),
    "times": common.times(),
}


@FUZZ
@given(st.sampled_from(sorted(ARGUMENT_TYPES)),
       st.text(max_size=40) | st.from_regex(DECIMAL, fullmatch=True)
       | st.lists(st.from_regex(DECIMAL, fullmatch=True), max_size=4).map(",".join))
def test_argument_types_accept_or_refuse_cleanly(kind, text):
    """The command line's argument types return a value or raise ArgumentTypeError with a
    short one-line message (argparse prints it as 'argument --x: ...', exit 2)."""
    try:
        ARGUMENT_TYPES[kind](text)
    except argparse.ArgumentTypeError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 400


# --- scenes ------------------------------------------------------------------------------
NUMBERS = st.one_of(st.from_regex(DECIMAL, fullmatch=True),
                    st.sampled_from(["nan", "inf", "-0", "1e400", "1e-400", "３", "1_0", ""]))
UNITS = st.sampled_from(["mm", "cm", "m", "deg", "rad", "deg/s", "rpm", "m/s^2", "mm/s^2",
                         "s", "ms", "kg", "", "mm mm"])
QUANTITIES = st.builds(lambda n, u, sep: f"{n}{sep}{u}", NUMBERS, UNITS,
                       st.sampled_from([" ", "", "  ", "\t"]))
VALUES = st.one_of(QUANTITIES, NUMBERS, st.integers(-10**12, 10**12),
                   st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
                   st.lists(st.sampled_from(list(scenes.OUTPUTS) + ["durations", "nope", ""]),
                            max_size=4),
                   st.text(max_size=12))
KEYS = {sec: sorted(keys) if keys else ["table", "x"] for sec, keys in scenes.SECTIONS.items()}
GOOD = {"scene": {"name": "fuzz"}, "drum": {"L": "500 mm"}, "grains": {"D": "1 mm"},
        "angles": {"theta_c": "23.7 deg", "Theta_e": 0.45}, "failure": {"theta_f": "25.1 deg"},
        "outputs": {"want": ["peak_discharge"]}}


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return {"nan": "nan", "inf": "inf", "-inf": "-inf"}.get(repr(v), repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return json.dumps(v)  # a TOML basic string (JSON escapes are TOML escapes)


def _toml(data):
    return "".join(f"[{sec}]\n" + "".join(f"{k} = {_toml_value(v)}\n" for k, v in kv.items())
                   for sec, kv in data.items())


@st.composite
def scene_files(draw):
    """A valid scene with a few keys changed, removed or added (values of any type)."""
    data = {sec: dict(kv) for sec, kv in GOOD.items()}
    for _ in range(draw(st.integers(1, 4))):
        sec = draw(st.sampled_from(sorted(KEYS) + ["bogus"]))
        key = draw(st.sampled_from(KEYS.get(sec, ["x"]) + ["extra"]))
        if draw(st.booleans()) and key in data.get(sec, {}):
            del data[sec][key]
        else:
            data.setdefault(sec, {})[key] = draw(VALUES)
    return _toml(data)


@FUZZ
@given(scene_files())
def test_scene_files_load_or_are_refused(tmp_path_factory, text):
    """A scene file either loads (then its numbers are finite and its angles physical) or
    raises InputError naming the file — never another exception."""
    path = tmp_path_factory.mktemp("fuzz") / "s.toml"
    path.write_text(text, encoding="utf-8")
    try:
        scene = scenes.load(path)
    except InputError as exc:
        assert str(exc).startswith(str(path)) and "\n" not in str(exc)
        return
    assert 0 < scene.drum.theta_c < scene.failure.mean < 90
    assert 0 < scene.drum.L <= 10**9 and 0 < scene.drum.D <= 10**9


@FUZZ
@given(st.binary(max_size=300))
def test_scene_bytes_are_refused_cleanly(tmp_path_factory, data):
    """Arbitrary bytes: InputError (not TOML, not UTF-8, or not a scene), nothing else."""
    path = tmp_path_factory.mktemp("bytes") / "s.toml"
    path.write_bytes(data)
    with pytest.raises(InputError):
        scenes.load(path)
