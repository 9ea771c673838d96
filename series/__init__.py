"""The avalanche from failure to arrest, and what is built on it.

Sub-packages, top to bottom (each imports only from those below it; pyproject.toml's
import-linter contracts check it, docs/layers.md maps it):

* :mod:`.app` — the Python API, the ``slump`` command, root tables, files and schema;
* :mod:`.physical` — physical units, drum scenes and inclination histories (paper §5);
* :mod:`.direct` — the full moving-boundary problem solved directly (independent check);
* :mod:`.proof` — the certified stages, in ball arithmetic;
* :mod:`.model` — the avalanche through its stages (paper §3): regime, entrainment,
  bypass, detrainment;
* :mod:`.quantities` — how every reported quantity prints.
"""
