"""What a scene run returns and writes: sampled tables, the result, its JSON and files.

Scalars are :class:`~slump.eigen.estimate.Estimate` with a unit and print by the
enclosure rule (:mod:`slump.series.quantities.records`); a :class:`Table` holds sampled
float columns (doubles, written by their shortest round-trip decimal) with optional
error columns.  The files are written by :mod:`slump.series.app.output.scenes`.
"""

from dataclasses import dataclass, field

import numpy as np
from slump.eigen.estimate import Estimate
from slump.series.quantities import frames, names, records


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
        """CSV header cells ``name (unit)`` (``name`` alone when dimensionless), each error
        column ``name_error``."""
        cells = []
        for name, unit, _ in self.columns:
            cells.append(f"{name} ({unit})" if unit else name)
            if name in self.errors:
                error = name + names.ERROR_SUFFIX
                cells.append(f"{error} ({unit})" if unit else error)
        return cells

    def arrays(self, prefix=""):
        """{name: float array} of every column and error column (names ``prefix + name``,
        ``prefix + name_error``), and {name: unit}."""
        data, units = {}, {}
        for name, unit, values in self.columns:
            data[prefix + name], units[prefix + name] = np.asarray(values, dtype=float), unit
            if name in self.errors:
                error = prefix + name + names.ERROR_SUFFIX
                data[error], units[error] = np.asarray(self.errors[name], dtype=float), unit
        return data, units

    def to_pandas(self):
        """The columns as a DataFrame (units in ``frame.attrs["units"]``; needs pandas)."""
        data, units = self.arrays()
        frame = frames.data_frame(data)
        frame.attrs["units"] = units
        return frame

    def variables(self, prefix=""):
        """(coords, variables) of a Dataset: the first column is the coordinate."""
        data, units = self.arrays(prefix)
        first = prefix + self.columns[0][0]
        coords = {first: ((first,), data.pop(first))}
        variables = {k: ((first,), v) for k, v in data.items()}
        return coords, variables, units

    def to_xarray(self):
        """A Dataset along the first column, each variable with its ``units`` (needs
        xarray)."""
        coords, variables, units = self.variables()
        return _with_units(frames.dataset(coords, variables), units)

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


    def _scalars(self):
        """(name, Estimate) of every scalar output (a dict output's as ``name_key``)."""
        out = []
        for name, value in self.outputs:
            if isinstance(value, Estimate):
                out.append((name, value))
            elif isinstance(value, dict):
                out += [(f"{name}_{k}", v) for k, v in value.items() if isinstance(v, Estimate)]
        return out

    def to_pandas(self):
        """The scalar outputs as a DataFrame indexed by name: value, error (floats) and
        unit; the sampled outputs are ``Table`` objects with their own ``to_pandas()``
        (``result["history"].to_pandas()``; needs pandas)."""
        rows = self._scalars()
        frame = frames.data_frame({names.NAME: [k for k, _ in rows],
                                   "value": [float(e.value) for _, e in rows],
                                   "error": [float(e.error) for _, e in rows],
                                   "unit": [e.unit for _, e in rows]})
        return frame.set_index(names.NAME)

    def to_xarray(self):
        """Every output in one CF-style Dataset: scalars as scalar variables (with
        ``<name>_error``), each table along its own first column (variables
        ``<output>_<column>``); every variable with its ``units`` (needs xarray)."""
        coords, variables, units = {}, {}, {}
        for name, est in self._scalars():
            variables[name], units[name] = ((), float(est.value)), est.unit
            error = name + names.ERROR_SUFFIX
            variables[error], units[error] = ((), float(est.error)), est.unit
        for suffix, table in tables(self).items():
            c, v, u = table.variables(prefix=f"{suffix}_")
            coords.update(c)
            variables.update(v)
            units.update(u)
        ds = frames.dataset(coords, variables, title=f"slump scene {self.scene}",
                            variant=self.variant)
        return _with_units(ds, units)


def _with_units(ds, units):
    """``ds`` with the physical ``units`` attributes (dimensionless: "1", CF)."""
    for name, unit in units.items():
        ds[name].attrs["units"] = unit or names.DIMENSIONLESS
    return ds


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
