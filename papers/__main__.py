"""Regenerate every table and figure: ``python -m slump.papers [--out DIR] [--quick]``.

Each module of MODULES that is present is run as ``main(["--out", DIR])``, with
``--quick`` added for the modules whose command line accepts it (a module may say so
with ``HAS_QUICK = True/False``; otherwise its command line is asked, see
:func:`accepts_quick`).  A missing module is reported and skipped; a module that fails
is reported and the others still run; the exit status is 1 if any failed.  One line is
printed per module with its status and runtime.
"""

import argparse
import contextlib
import importlib
import io
import sys
import time
import traceback

#: one module per table or figure; each has ``main(argv)``.
MODULES = ["table1", "table2", "table3", "table4", "fig3", "fig4", "fig5", "fig6", "fig9",
           "fig10", "fig11", "fig_root_loci", "fig_closure_error"]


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


def run(name, out, quick):
    """Run one module; return (status, seconds) with status "ok", "missing" or "FAILED"."""
    start = time.perf_counter()
    try:
        module = importlib.import_module(f"slump.papers.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"slump.papers.{name}":
            raise
        return "missing", 0.0
    extra = ["--quick"] if quick and accepts_quick(module) else []
    try:
        code = module.main(["--out", str(out), *extra])
    except SystemExit as exc:
        code = exc.code
    except Exception:  # report it and go on with the other modules
        traceback.print_exc()
        code = 1
    status = "ok" if code in (0, None) else "FAILED"
    if extra:
        status += " (--quick)"
    return status, time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder (default ./out)")
    parser.add_argument("--quick", action="store_true", help="fast settings where offered")
    args = parser.parse_args(argv)
    failed = []
    for name in MODULES:
        status, seconds = run(name, args.out, args.quick)
        if status.startswith("FAILED"):
            failed.append(name)
        print(f"{name:<18} {status:<14} {seconds:7.1f} s", flush=True)
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
