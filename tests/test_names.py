"""One vocabulary: every output name is spelled in ``slump.series.quantities.names`` only.

The writers (the modules that name what slump outputs: Python result attributes and
columns, JSON keys, CSV headers, netCDF variables) are parsed; no string literal in their
code (docstrings aside) may be a name of the vocabulary (a quantity, its ``_error``, its
``_re``/``_im`` parts) or a name of an earlier format (``S_err``, ``gamma``, ``S_f``…).  A
writer that spells ``"S_error"`` instead of ``names.error_of(names.S)`` fails here, and so
does one that brings back an old spelling.  The paper's figure and table modules, which
write the figure CSVs and the table CSVs, are held to the same rule with the one-letter
names too (``"t"``, ``"S"``: a figure module has no other use for such strings).  The
attributes of the result types are the vocabulary's names (checked on instances).
"""

import ast
import re
from pathlib import Path

import numpy as np
import pytest
import slump
from slump.series.quantities import names

ROOT = Path(__file__).resolve().parents[1]
WRITERS = [
    "series/app/api.py", "series/app/results.py", "series/app/table.py",
    "series/app/cli/roots.py", "series/app/cli/solve.py", "series/app/cli/critical.py",
    "series/app/cli/table.py", "series/app/cli/verify.py", "series/app/cli/scene.py",
    "series/app/cli/reference.py", "series/app/cli/compare.py",
    "series/model/samples.py", "series/model/state.py", "series/model/avalanche.py",
    "series/direct/reference.py", "series/physical/reference_units.py",
    "series/physical/scenes/io.py", "series/quantities/records.py",
    "series/quantities/frames.py", "series/proof/avalanche.py",
]
#: the paper's figure and table modules: they write the figure CSVs (through figdata) and
#: the table CSVs (through compare and table3), and label the vocabulary's columns.
PAPERS_WRITERS = sorted(
    str(p.relative_to(ROOT)) for pattern in ("fig*.py", "table*.py")
    for p in (ROOT / "papers").glob(pattern)) + [
    "papers/figdata.py", "papers/plotting.py", "papers/compare.py", "papers/printed.py"]


def _vocabulary(one_letter=False):
    spelled = set()
    for name in names.QUANTITIES:
        spelled |= {name, names.error_of(name), *names.parts_of(name)}
    # in series/ one-letter names are too common as plain strings ("t" of a format, "n" of
    # a range...) to scan for; they are covered by the attribute checks below
    return {s for s in spelled | set(names.OLD_NAMES) if one_letter or len(s) > 1}


def _docstrings(tree):
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value,
                                                                     ast.Constant):
                out.add(id(body[0].value))
    return out


def _spelled(source, vocabulary):
    """(line, name) of every string literal of ``source`` (docstrings aside) that is a name
    of ``vocabulary``."""
    tree = ast.parse(source)
    skip = _docstrings(tree)
    return sorted({(node.lineno, node.value) for node in ast.walk(tree)
                   if isinstance(node, ast.Constant) and isinstance(node.value, str)
                   and id(node) not in skip and node.value in vocabulary})


@pytest.mark.parametrize("path", WRITERS)
def test_writers_spell_no_output_name(path):
    found = _spelled((ROOT / path).read_text(encoding="utf-8"), _vocabulary())
    assert not found, f"{path} spells output names outside the names module: {found}"


@pytest.mark.parametrize("path", PAPERS_WRITERS)
def test_figure_and_table_writers_spell_no_output_name(path):
    found = _spelled((ROOT / path).read_text(encoding="utf-8"), _vocabulary(one_letter=True))
    assert not found, f"{path} spells output names outside the names module: {found}"


def test_the_scan_finds_a_spelled_name():
    """The scan is not vacuous: a writer that spells "S_error" or "gamma" is caught, a
    figure module that spells "t" or "S" too; docstrings and local names are not."""
    source = ('"""Columns t, S and S_error."""\n'
              'COLUMNS = ("t", "S_error", "gamma", "valid")\n'
              'ROW = {"sf": 1.5, "S": 0.2, names.Q: 0.1}\n')
    assert _spelled(source, _vocabulary()) == [(2, "S_error"), (2, "gamma"), (3, "sf")]
    assert _spelled(source, _vocabulary(one_letter=True)) == [
        (2, "S_error"), (2, "gamma"), (2, "t"), (3, "S"), (3, "sf")]


def test_the_papers_scan_covers_the_figures_and_tables():
    """Every figure module and table module is scanned, and a figure module as it was
    written before it took its names from the vocabulary is caught."""
    scanned = set(PAPERS_WRITERS)
    for module in ("fig3", "fig5", "fig6", "fig_root_loci", "table1", "table3", "figdata"):
        assert f"papers/{module}.py" in scanned
    fig3 = (ROOT / "papers/fig3.py").read_text(encoding="utf-8")
    before = re.sub(r"\bnames\.T\b", '"t"', fig3.replace("names.SF", '"sf"'))
    assert before != fig3
    found = {name for _, name in _spelled(before, _vocabulary(one_letter=True))}
    assert {"sf", "t"} <= found


def test_result_attributes_are_the_vocabulary():
    """Samples columns, State fields and the avalanche's milestones are names of the
    vocabulary; the old spellings are gone."""
    av = slump.avalanche("3.0", dps=15)
    s = av.sample(np.array([0.1, 0.5]))
    assert set(s.columns()) == {names.T, names.STAGE, *names.STATE,
                                *(names.error_of(k) for k in names.STATE)}
    assert list(s.to_pandas().columns) == list(s.columns())
    state = av.state_at(0.5)
    for k in names.STATE:
        assert hasattr(state, k)
    for old in ("gamma", "u_surface", "S_err"):
        assert not hasattr(s, old) and not hasattr(state, old)
    assert set(av.to_pandas().index) == set(names.MILESTONES)


def test_every_name_has_units_and_a_long_name():
    for name, q in names.QUANTITIES.items():
        assert q.name == name and q.long_name and (q.units or name == names.STAGE)
        assert names.attrs(names.error_of(name)).get("units", "") == q.units


def test_json_inputs_spell_flags_as_the_names():
    """The ``inputs`` of a JSON envelope name ``--sf-from`` as ``sf_from``, the spelling of
    the results (one name per thing)."""
    from slump.series.app.cli import COMMANDS, build_parser

    parser, _ = build_parser(COMMANDS, "table")
    args = parser.parse_args(["table", "--sf-from", "2", "--sf-to", "3", "--points", "2",
                              "--out", "t.csv"])
    assert {names.SF_FROM, names.SF_TO, names.POINTS} <= set(args.inputs)
