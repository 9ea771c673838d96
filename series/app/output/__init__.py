"""What the commands write and read back: one JSON envelope, quantities by the enclosure rule,
the data files.

* :mod:`.records` turns estimates into the JSON shapes of the shipped schema
  (``schema.json`` beside this file, JSON Schema 2020-12): ``{"value", "error"}``,
  complex ``{"re", "im", "error"}``, ``"radius"`` where certified, ``"unit"`` where
  dimensional, every number a decimal string printed by the enclosure rule of
  :mod:`slump.eigen.enclose`;
* the data files: a reference set and its sidecar (:mod:`.reference`, in physical units
  :mod:`.reference_units`), a scene's files (:mod:`.scenes`), an inclination history read
  for ``slump analyse`` (:mod:`.history`);
* files are written by :mod:`slump.series.app.files`: whole or not at all (temporary file,
  fsync, rename), rows appended whole, an output locked against a second writer.
"""

from importlib import resources


def schema():
    """The JSON Schema of every command's ``--json`` output (a dict)."""
    import json

    text = resources.files(__name__).joinpath("schema.json").read_text(encoding="utf-8")
    return json.loads(text)
