"""The parser of every command (series/app/cli/common.py, ``Parser``): the arguments as typed
are what the JSON envelope records under ``inputs``; a flag given twice is refused; a value
may start with "-" (negative numbers in scientific notation reach their own range check).

Expected values: the argument lists themselves (the envelope must repeat them verbatim).
"""

import re

import pytest
from slump.series.app.cli import COMMANDS, build_parser


def _parse(argv):
    parser, _ = build_parser(COMMANDS, argv[0])
    args = parser.parse_args(argv)
    return args, vars(args).get("inputs", {})


@pytest.fixture
def series(tmp_path):
    path = tmp_path / "series.csv"
    path.write_text("t,S\n0,2.2\n", encoding="utf-8")
    return str(path)


def test_inputs_are_the_arguments_as_typed(series):
    """Texts stay texts (no float rounding of 1e-26's digits), flags without a value are
    true, ``--flag=value`` and ``--flag value`` give the same record, and a positional is
    recorded under its name."""
    args, given = _parse(["roots", "--sf=1.00000000000000000000000001", "--n", "03",
                          "--dps", "20", "--json"])
    assert given == {"sf": "1.00000000000000000000000001", "n": "03", "dps": "20",
                     "json": True}
    assert args.n == 3 and args.dps == 20 and args.json is True and args.quiet is False
    _, given = _parse(["compare", series, "--sf", "2.2", "--rel-tol", "1e-3"])
    assert given == {"file": series, "sf": "2.2", "rel_tol": "1e-3"}  # one spelling of names


@pytest.mark.parametrize("argv", [
    ["roots", "--sf", "3", "--sf", "3"],
    ["roots", "--sf", "3", "--sf=4"],
    ["roots", "--sf", "3", "--json", "--json"],
    ["table", "--sf-from", "1.2", "--sf-to", "2", "--points", "3", "--out", "a", "--out=b"],
])
def test_a_flag_given_twice_is_refused(argv):
    from slump.series.app.cli.common import UsageError

    with pytest.raises(UsageError, match="given twice"):
        _parse(argv)


@pytest.mark.parametrize("flag, value, message", [
    ("--rel-tol", "-1e-9", "finite number in [0, 1]"),
    ("--rel-tol", "-1E+2", "finite number in [0, 1]"),
    ("--rel-tol", "-.5", "finite number in [0, 1]"),
    ("--rel-tol", "-inf", "plain decimal"),
    ("--t-max", "-1e-300", "finite number in (0, 10000]"),
])
def test_negative_values_reach_their_range_check(flag, value, message, series):
    """``--x -1e-9`` is the value -1e-9 of --x (argparse alone would read it as an unknown
    flag and say "expected one argument")."""
    from slump.series.app.cli.common import UsageError

    with pytest.raises(UsageError, match=rf"argument {flag}: .*{re.escape(message)}"):
        _parse(["compare", series, "--sf", "2.2", flag, value])


def test_a_list_is_kept_as_typed():
    """A list of times is recorded as the one text given, and read into its values."""
    args, given = _parse(["solve", "--sf", "3", "--at", "0.5,1e-3"])
    assert given["at"] == "0.5,1e-3" and len(args.at) == 2
