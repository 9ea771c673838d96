"""The layers of the package (pyproject.toml, ``[tool.importlinter]``; docs/layers.md).

Imports run only down: papers > series > eigen > symbolic, and inside series
app > physical > direct | proof > model > quantities.  import-linter checks every
module, indirect imports included; these tests fail on an upward import or a circle.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LIBRARY = ("symbolic", "eigen", "series")


def test_import_contracts_are_kept():
    """`lint-imports` on the contracts of pyproject.toml: every one kept (exit status 0)."""
    cli = pytest.importorskip("importlinter.cli")
    assert cli.lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True,
                            no_logo=True) == 0


@pytest.mark.parametrize("container", ["slump", "slump.series", "slump.series.model"])
def test_contracts_cover_every_part(container):
    """The package, series and series.model each have an exhaustive layers contract naming
    every sub-package and module they hold (the entry point ``__main__`` aside), so a new
    part cannot escape the order: import-linter refuses an undeclared one."""
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    contract = next(c for c in config["contracts"] if c.get("containers") == [container])
    named = {m.strip() for layer in contract["layers"] for m in layer.split("|")}
    folder = ROOT.joinpath(*container.split(".")[1:])
    parts = {p.name for p in folder.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    parts |= {p.stem for p in folder.glob("*.py") if p.stem != "__init__"}
    assert contract.get("exhaustive") is True
    assert parts == named | set(contract.get("exhaustive_ignores", ()))


def test_library_never_imports_the_package_face():
    """symbolic/, eigen/ and series/ never import ``slump`` itself (the face imports the
    API, so importing it from below would close a circle): the version comes from the
    package metadata."""
    found = []
    for layer in LIBRARY:
        for path in (ROOT / layer).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.ImportFrom) and node.module == "slump":
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}")
                if isinstance(node, ast.Import) and any(a.name == "slump" for a in node.names):
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert found == []
