"""Regenerate every table and figure: ``python -m papers [--out DIR] [--quick]``."""

import argparse
import importlib

#: one module per table or figure; each has ``main(argv)``.
MODULES = ["table1", "table2"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="fast settings where offered")
    args = parser.parse_args(argv)
    for name in MODULES:
        module = importlib.import_module(f"papers.{name}")
        extra = ["--quick"] if args.quick and getattr(module, "HAS_QUICK", False) else []
        module.main(["--out", args.out, *extra])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
