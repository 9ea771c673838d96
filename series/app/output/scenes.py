"""A scene's files: ``<stem>.json`` and one CSV per sampled table, each whole or not at all."""

from pathlib import Path

from slump.series.app.files import write_csv, write_json
from slump.series.physical.scenes.io import tables


def write(result, out_dir, envelope=None):
    """Write ``<stem>.json`` (``envelope``, or the result's JSON) and one CSV per table
    output into the existing directory ``out_dir``; returns the paths."""
    out = Path(out_dir)
    stem = Path(result.path).stem
    paths = [write_json(out / f"{stem}.json", envelope or result.as_json())]
    for suffix, table in tables(result).items():
        path = out / f"{stem}_{suffix}.csv"
        write_csv(path, table.header(), table.rows())
        paths.append(path)
    return paths
