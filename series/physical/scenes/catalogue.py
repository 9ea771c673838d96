"""The shipped scenes, found by name (package resources, :mod:`importlib.resources`), so
that they exist wherever slump is installed, not only in a checkout."""

from importlib import resources
from pathlib import Path

from slump.eigen.errors import InputError

PACKAGE = "slump.series.physical.scenes.examples"
SUFFIX = ".toml"


def _files():
    return resources.files(PACKAGE)


def shipped():
    """The names of the shipped scenes (``case1``, …), sorted."""
    return sorted(p.name[: -len(SUFFIX)] for p in _files().iterdir()
                  if p.name.endswith(SUFFIX))


def find(name):
    """The scene file of ``name``: a shipped scene by name (``"case1"``), or a path to a
    file of one's own (returned as given, checked when it is read)."""
    text = str(name)
    if text in shipped():
        with resources.as_file(_files().joinpath(text + SUFFIX)) as path:
            return Path(path)  # a real file of the installed package
    if isinstance(name, str) and "/" not in text and not text.endswith(SUFFIX) \
            and not Path(text).exists():
        raise InputError(f"no shipped scene named {text!r} (shipped: "
                         f"{', '.join(shipped())}) and no such file")
    return Path(name)
