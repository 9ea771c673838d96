"""``slump scene FILE [--json] [--out DIR] [--variant NAME]``: compute a scene's outputs.

Only the stages the requested outputs need are run (see :mod:`series.scenes`).  With
``--json`` the result is printed as ``{"scene", "ran", "outputs"}``; with ``--out`` a
JSON file and one CSV per sampled output are written (nothing is written on error).
"""

import json

from slump.series import scenes

NAME = "scene"
HELP = "compute the outputs of a TOML scene (drum, grains, angles) in physical units"


def add_arguments(parser):
    parser.add_argument("file", help="scene file (TOML)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--out", metavar="DIR", help="write JSON and CSV files into DIR")
    parser.add_argument("--variant", metavar="NAME", help="use [variants.NAME] of the file")


def _text(result):
    lines = [f"scene {result.scene} ({result.path})", f"ran: {', '.join(result.ran)}"]
    for name, value in result.outputs:
        if isinstance(value, scenes.Table):
            cols = ", ".join(f"{n} ({u})" for n, u, _ in value.columns)
            lines.append(f"{name}: {len(value.columns[0][2])} samples of {cols}")
        elif isinstance(value, dict):
            lines.append(f"{name}: " + "; ".join(
                f"{k} = {v}" if not isinstance(v, scenes.Table) else
                f"{k}: {len(v.columns[0][2])} rows" for k, v in value.items()))
        else:
            lines.append(f"{name} = {value}")
    return "\n".join(lines)


def run(args):
    result = scenes.run(scenes.load(args.file, args.variant))
    if args.out:
        scenes.write(result, args.out)
    print(json.dumps(result.as_json()) if args.json else _text(result))
    return 0
