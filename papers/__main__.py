"""Regenerate every table and figure and the reproduction account: ``python -m slump.papers
[--out DIR] [--quick]``.

Each module of MODULES is run as ``main(["--out", DIR])``, with ``--quick`` added for the
modules whose command line accepts it (a module may say so with ``HAS_QUICK = True/False``;
otherwise its command line is asked, see :func:`accepts_quick`).  Whatever a module prints
goes to ``DIR/logs/NAME.log``; the main job prints exactly one line per module::

    NAME               STATUS       SUMMARY  (SECONDS s)

STATUS is ``ok`` (``ok (--quick)``), ``missing`` (the module is absent; skipped) or
``FAILED`` (the others still run; the traceback is in the log); SUMMARY is the module's
``status(DIR)`` (e.g. how many cells agree with the printed table).  After a failure one
more line on stderr names the failed modules, and the exit status is 1.  When the account
ran, the README's reproduction section is written to
``DIR/readme_reproduction_section.md`` with these lines (run times left out) in it.
"""

import argparse
import contextlib
import importlib
import io
import json
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

#: one module per table, figure or account; each has ``main(argv)`` and ``status(out)``.
MODULES = ["table1", "table2", "table3", "table4", "table5", "account", "fig3", "fig4", "fig5",
           "fig6", "fig9", "fig10", "fig11", "fig_root_loci", "fig_closure_error"]


def accepts_quick(module):
    """Whether ``module.main`` takes ``--quick``: HAS_QUICK if the module sets it, else
    whether ``main(["--help"])`` lists the option (argparse prints and exits, running
    nothing)."""
    declared = getattr(module, "HAS_QUICK", None)
    if declared is not None:
        return bool(declared)
    text = io.StringIO()
    try:
        with contextlib.redirect_stdout(text), contextlib.redirect_stderr(io.StringIO()):
            module.main(["--help"])
    except SystemExit:
        pass
    except Exception:  # a main without argparse: run it plainly
        return False
    return "--quick" in text.getvalue()


@dataclass(frozen=True)
class Outcome:
    """What running one module gave: its status, summary and run time."""

    name: str
    status: str
    summary: str
    seconds: float

    @property
    def failed(self):
        return self.status.startswith("FAILED")

    def line(self, times=True):
        """The printed line (without the run time when ``times`` is False)."""
        text = f"{self.name:<18} {self.status:<13} {self.summary}".rstrip()
        return f"{text}  ({self.seconds:.1f} s)" if times else text


def run(name, out, quick):
    """Run one module with its output in ``out/logs/NAME.log``; return its Outcome."""
    start = time.perf_counter()
    try:
        module = importlib.import_module(f"slump.papers.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"slump.papers.{name}":
            raise
        return Outcome(name, "missing", "", 0.0)
    extra = ["--quick"] if quick and accepts_quick(module) else []
    logs = Path(out) / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    log_path = logs / f"{name}.log"
    with open(log_path, "w", encoding="utf-8") as log:
        with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            try:
                code = module.main(["--out", str(out), *extra])
            except SystemExit as exc:
                code = exc.code
            except Exception:  # report it and go on with the other modules
                traceback.print_exc()
                code = 1
            summary = ""
            if code in (0, None) and hasattr(module, "status"):
                try:
                    summary = module.status(out)
                except Exception:
                    traceback.print_exc()
                    code = 1
    if code in (0, None):
        status = "ok (--quick)" if extra else "ok"
    else:
        status, summary = "FAILED", f"see {log_path}"
    return Outcome(name, status, summary, time.perf_counter() - start)


def write_readme_section(out, outcomes):
    """``out/readme_reproduction_section.md`` from the account's numbers and the status
    lines (without run times); nothing when the account has not run."""
    from .account_text import readme_section

    path = Path(out) / "account.json"
    if not any(o.name == "account" and o.status.startswith("ok") for o in outcomes):
        return None
    results = json.loads(path.read_text(encoding="utf-8"))
    text = readme_section(results, [o.line(times=False) for o in outcomes])
    target = Path(out) / "readme_reproduction_section.md"
    target.write_text(text, encoding="utf-8")
    return target


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder (default ./out)")
    parser.add_argument("--quick", action="store_true", help="fast settings where offered")
    parser.add_argument("--only", nargs="+", choices=MODULES, metavar="NAME",
                        help="run only these modules (default all)")
    args = parser.parse_args(argv)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    outcomes = []
    for name in args.only or MODULES:
        outcome = run(name, args.out, args.quick)
        outcomes.append(outcome)
        print(outcome.line(), flush=True)
    if not args.only:
        write_readme_section(args.out, outcomes)
    failed = [o.name for o in outcomes if o.failed]
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
