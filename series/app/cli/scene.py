"""``slump scene (NAME | FILE) [--scene-variant NAME] [--json] [--out DIR]``, ``slump scene
--list``: compute a scene's outputs.

NAME is a scene shipped with slump (``--list`` lists them: the paper's test cases), FILE a
scene file of one's own.  Only the stages the requested outputs need are run (see
:mod:`slump.series.physical.scenes`).  ``--json`` prints the result (schema ``scene``);
``--out DIR`` writes ``<stem>.json`` and one CSV per sampled output into DIR (created if
missing; nothing is written on error).
"""

from slump.series.app.cli import common
from slump.series.app.files import mark
from slump.series.quantities import records

NAME = "scene"
HELP = "compute the outputs of a TOML scene (drum, grains, angles) in physical units"


def scene_file(text):
    """A shipped scene's file by its name, or a scene file checked by
    :func:`~slump.series.app.cli.common.input_file` (None when none is given: --list)."""
    from slump.series.physical.scenes import SCENE_MAX, find, shipped

    if text is None:
        return None
    return find(text) if text in shipped() else common.input_file("scene FILE",
                                                                   SCENE_MAX)(text)


def add_arguments(parser):
    parser.add_argument("file", type=scene_file, metavar="NAME|FILE", nargs="?",
                        help="a shipped scene by name (see --list) or a scene file (TOML, "
                             "UTF-8)")
    parser.add_argument("--list", action="store_true", help="list the shipped scenes")
    parser.add_argument("--scene-variant", metavar="NAME",
                        help="use [variants.NAME] of the scene")
    common.add_out_dir(parser, NAME, "<stem>.json and the CSV tables")


def _text(result, record):
    from slump.series.physical import scenes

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
    from slump.series.app.output.scenes import write as write_scene
    from slump.series.physical import scenes

    if args.list:
        for name in scenes.shipped():
            print(name)
        return 0
    if args.file is None:
        raise common.UsageError("give a scene NAME or FILE (or --list for the shipped ones)")
    scene = scenes.load(args.file, args.scene_variant)
    out = common.check_out_dir(args.out, NAME) if args.out else None
    with common.progress(args, total=len(scene.outputs), desc="slump scene",
                         unit="output") as bar:
        result = scenes.run(scene, args.scene_variant)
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
