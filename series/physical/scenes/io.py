"""What a scene run returns and writes: sampled tables, the result, its JSON and files.

Scalars are :class:`~slump.eigen.estimate.Estimate` with a unit and print by the
enclosure rule (:mod:`slump.series.quantities.records`); a :class:`Table` holds sampled
float columns (doubles, written by their shortest round-trip decimal) with optional
error columns.  The files are written by :mod:`slump.series.app.output.scenes`.
"""

from dataclasses import dataclass, field

import numpy as np
from slump.eigen.estimate import Estimate
from slump.series.quantities import records


@dataclass(frozen=True)
class Table:
    """Columns of sampled values: ``columns`` is a tuple of (name, unit, values);
    ``errors`` maps a column name to its absolute errors (where known)."""

    columns: tuple
    errors: dict = field(default_factory=dict)

    def column(self, name):
        for n, _, values in self.columns:
            if n == name:
                return np.asarray(values, dtype=float)
        raise KeyError(name)

    def __len__(self):
        return len(self.columns[0][2]) if self.columns else 0

    def as_dict(self):
        """{name: {"unit", "values", "errors"?}} with decimal strings (the schema's columns)."""
        out = {}
        for name, unit, values in self.columns:
            col = {"unit": unit} if unit else {}
            col["values"] = [records.number(v) for v in values]
            if name in self.errors:
                col["errors"] = [records.number(e) for e in self.errors[name]]
            out[name] = col
        return out

    def header(self):
        """CSV header cells ``name (unit)`` (``name`` alone when dimensionless)."""
        cells = []
        for name, unit, _ in self.columns:
            cells.append(f"{name} ({unit})" if unit else name)
            if name in self.errors:
                cells.append(f"{name}_err ({unit})" if unit else f"{name}_err")
        return cells

    def rows(self):
        """The CSV rows (lists of strings), one per sample."""
        cols = []
        for name, _, values in self.columns:
            cols.append(values)
            if name in self.errors:
                cols.append(self.errors[name])
        for row in zip(*cols, strict=True):
            yield [records.number(x) for x in row]


@dataclass(frozen=True)
class SceneResult:
    """Outputs of one scene run: ``outputs`` is a tuple of (name, Estimate | Table | dict)
    pairs; ``ran`` the stages and effects that ran, in order; ``dps`` the digits."""

    scene: str
    path: str
    ran: tuple
    outputs: tuple
    dps: int = 15
    variant: str | None = None

    def __getitem__(self, name):
        return dict(self.outputs)[name]

    def as_json(self):
        """The ``result`` member of the JSON envelope (schema ``scene``)."""
        return {"scene": self.scene, "file": str(self.path), "variant": self.variant,
                "ran": list(self.ran),
                "outputs": {n: _jsonable(v, self.dps) for n, v in self.outputs}}


def _jsonable(v, digits):
    if isinstance(v, Estimate):
        return records.estimate(v, digits)
    if isinstance(v, Table):
        return v.as_dict()
    return {k: _jsonable(x, digits) for k, x in v.items()}


def tables(result):
    """{file suffix: Table} of every sampled output of ``result``."""
    out = {}
    for name, value in result.outputs:
        if isinstance(value, Table):
            out[name] = value
        elif isinstance(value, dict):
            out.update({f"{name}_{k}": v for k, v in value.items() if isinstance(v, Table)})
    return out
