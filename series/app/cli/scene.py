"""``slump scene FILE [--variant NAME] [--json] [--out DIR]``: compute a scene's outputs.

Only the stages the requested outputs need are run (see :mod:`slump.series.physical.scenes`).
``--json`` prints the result (schema ``scene``); ``--out DIR`` writes ``<stem>.json`` and
one CSV per sampled output into DIR (created if missing; nothing is written on error).
"""

from slump.series.app.cli import common
from slump.series.app.files import mark
from slump.series.app.output.scenes import write as write_scene
from slump.series.physical import scenes
from slump.series.quantities import records

NAME = "scene"
HELP = "compute the outputs of a TOML scene (drum, grains, angles) in physical units"


def add_arguments(parser):
    parser.add_argument("file", type=common.input_file("scene FILE", scenes.SCENE_MAX),
                        metavar="FILE",
                        help="scene file (TOML, UTF-8)")
    parser.add_argument("--variant", metavar="NAME", help="use [variants.NAME] of the file")
    parser.add_argument("--out", metavar="DIR",
                        help="output DIRECTORY for <stem>.json and the CSV tables (created; "
                             "an existing one must be empty or written by slump scene)")
    common.add_json(parser)
    common.add_quiet(parser)


def _text(result, record):
    lines = [f"scene {result.scene} ({result.path})", f"ran: {', '.join(result.ran)}"]
    for name, value in result.outputs:
        shown = record["outputs"][name]
        if isinstance(value, scenes.Table):
            cols = ", ".join(f"{n} ({u})" if u else n for n, u, _ in value.columns)
            lines.append(f"{name}: {len(value)} samples of {cols}")
        elif isinstance(value, dict):
            lines.append(f"{name}: " + "; ".join(
                f"{k}: {len(v)} rows" if isinstance(v, scenes.Table) else
                f"{k} = {records.shown(shown[k])}" for k, v in value.items()))
        else:
            lines.append(f"{name} = {records.shown(shown)}")
    return "\n".join(lines)


def run(args):
    scene = scenes.load(args.file, args.variant)
    out = common.check_out_dir(args.out, NAME) if args.out else None
    with common.progress(args, total=len(scene.outputs), desc="slump scene",
                         unit="output") as bar:
        result = scenes.run(scene, args.variant)
        bar.update(len(scene.outputs))
    record = result.as_json()
    block = records.accuracy_block(common.Accuracy.of(dps=scene.dps))
    env = records.envelope(NAME, args.inputs, block, record)
    if out is not None:
        out.mkdir(exist_ok=True)
        mark(out, NAME)
        record["written"] = [str(p) for p in write_scene(result, out, env)]
    if args.json:
        common.emit(args, NAME, block, record)
    else:
        print(_text(result, record))
    return 0
