"""Results as pandas DataFrames and xarray Datasets, named and labelled by :mod:`.names`.

pandas and xarray are optional (the ``pandas`` and ``xarray`` extras): without them
``to_pandas()`` and ``to_xarray()`` raise an ImportError that says what to install.  A
Dataset follows the CF conventions: every variable carries ``units`` and ``long_name``
(from :mod:`.names`), a value's ``ancillary_variables`` names the variable of its absolute
error, and the Dataset says where it came from (``source``, ``Conventions``).
"""

from importlib import metadata

from . import names

#: the CF conventions the Datasets follow.
CONVENTIONS = "CF-1.10"


def _need(module, extra):
    try:
        return __import__(module)
    except ImportError as exc:
        raise ImportError(f"this needs {module}, which is not installed: pip install "
                          f"'slump[{extra}]' (or pip install {module})") from exc


def pandas():
    """The pandas module, or an ImportError naming the extra to install."""
    return _need("pandas", "pandas")


def xarray():
    """The xarray module, or an ImportError naming the extra to install."""
    return _need("xarray", "xarray")


def data_frame(columns):
    """A DataFrame of ``columns`` ({name: 1-D array}), in the order given."""
    return pandas().DataFrame(dict(columns))


def _attrs(name):
    """The CF attributes of ``name`` (no empty ``units``: a label such as the stage has
    none); none for a name outside the vocabulary."""
    try:
        return {k: v for k, v in names.attrs(name).items() if v}
    except KeyError:
        return {}


def dataset(coords, variables, **attrs):
    """A CF-style Dataset: ``coords`` and ``variables`` are {name: (dims, values)}; each
    gets ``units`` and ``long_name`` from :mod:`.names`, a value with an ``<name>_error``
    variable beside it names it in ``ancillary_variables``; ``attrs`` are global
    attributes (with ``Conventions`` and ``source``)."""
    xr = xarray()
    data = {}
    for name, (dims, values) in variables.items():
        var_attrs = _attrs(name)
        if name + names.ERROR_SUFFIX in variables:
            var_attrs["ancillary_variables"] = name + names.ERROR_SUFFIX
        data[name] = xr.Variable(dims, values, attrs=var_attrs)
    coordinates = {name: xr.Variable(dims, values, attrs=_attrs(name))
                   for name, (dims, values) in coords.items()}
    glob = {"Conventions": CONVENTIONS, "source": f"slump {metadata.version('slump')}"}
    glob.update({k: v for k, v in attrs.items() if v is not None})
    return xr.Dataset(data, coords=coordinates, attrs=glob)


def along(dim, columns, **attrs):
    """A CF-style Dataset of ``columns`` ({name: 1-D array}) along the coordinate
    ``columns[dim]``, every other column a variable on it; ``attrs`` as in :func:`dataset`."""
    import numpy as np

    variables = {k: ((dim,), np.asarray(v)) for k, v in columns.items() if k != dim}
    return dataset({dim: ((dim,), np.asarray(columns[dim]))}, variables, **attrs)
