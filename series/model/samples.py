"""Time series and velocity profiles of one avalanche as NumPy arrays.

Every column is named by :mod:`slump.series.quantities.names`: ``t``, ``stage`` and the
state ``S, h, q, gamma_b, u_s``, each with ``<name>_error``; a profile has ``t``, ``eta``,
``u`` and ``u_error``.  ``to_pandas()`` gives a DataFrame with the same columns,
``to_xarray()`` a CF-style Dataset (coordinate ``t``, and ``eta`` for profiles).
"""

from dataclasses import dataclass

import numpy as np
from slump.series.quantities import frames, names

#: the sampled quantities; each has an ``<name>_error`` array beside it.
FIELDS = names.STATE


@dataclass(frozen=True, repr=False)
class Samples:
    """States at the times ``t``: float64 arrays of S*, h*, q*, the basal shear rate γ_b*
    and the surface velocity u_s* with their absolute errors, the stage of each time, and
    the full-precision :class:`~slump.series.model.state.State` objects in ``states``.
    ``note`` says what the errors are (a certified avalanche's states are estimates)."""

    t: np.ndarray
    stage: np.ndarray
    S: np.ndarray
    S_error: np.ndarray
    h: np.ndarray
    h_error: np.ndarray
    q: np.ndarray
    q_error: np.ndarray
    gamma_b: np.ndarray
    gamma_b_error: np.ndarray
    u_s: np.ndarray
    u_s_error: np.ndarray
    states: tuple
    note: str = ""

    @classmethod
    def of(cls, states, note=""):
        """The arrays of a sequence of States."""
        arrays = {names.T: np.array([float(s.t) for s in states]),
                  names.STAGE: np.array([s.stage for s in states])}
        for name in FIELDS:
            arrays[name] = np.array([float(getattr(s, name).value) for s in states])
            arrays[names.error_of(name)] = np.array([float(getattr(s, name).error)
                                                     for s in states])
        return cls(states=tuple(states), note=note, **arrays)

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        stages = ", ".join(f"{k}: {int(np.sum(self.stage == k))}"
                           for k in dict.fromkeys(self.stage.tolist()))
        note = f"; {self.note}" if self.note else ""
        return (f"Samples({len(self)} times in [{self.t.min():g}, {self.t.max():g}]; "
                f"{stages}{note})")

    def columns(self):
        """{name: array} of every column: t, stage, then each field and its error."""
        out = {names.T: self.t, names.STAGE: self.stage}
        for name in FIELDS:
            out[name] = getattr(self, name)
            out[names.error_of(name)] = getattr(self, names.error_of(name))
        return out

    def to_pandas(self):
        """A pandas DataFrame with one row per time (needs pandas)."""
        return frames.data_frame(self.columns())

    def to_xarray(self):
        """A CF-style xarray Dataset along the coordinate ``t`` (needs xarray)."""
        return frames.along(names.T, self.columns(), comment=self.note or None)


@dataclass(frozen=True, repr=False)
class ProfileSample:
    """u*(η, t*) at depths ``eta`` = y*/h* with its absolute error: at one time ``t`` (a
    float; ``u`` has the shape of ``eta``) or at an array of times (``t``, ``stage``
    arrays; ``u`` has one row per time)."""

    t: object
    stage: object
    eta: np.ndarray
    u: np.ndarray
    u_error: np.ndarray
    note: str = ""

    def __repr__(self):
        times = (f"t*={self.t:g}, {self.stage}" if np.ndim(self.t) == 0
                 else f"{len(self.t)} times in [{np.min(self.t):g}, {np.max(self.t):g}]")
        return (f"ProfileSample({times}, {len(self.eta)} depths, "
                f"u* in [{self.u.min():.6g}, {self.u.max():.6g}])")

    def _grid(self):
        t = np.atleast_1d(np.asarray(self.t, dtype=float))
        return t, np.atleast_2d(self.u), np.atleast_2d(self.u_error)

    def to_pandas(self):
        """A DataFrame with one row per (t, η) (needs pandas)."""
        t, u, err = self._grid()
        stage = np.atleast_1d(np.asarray(self.stage))
        return frames.data_frame({names.T: np.repeat(t, len(self.eta)),
                                  names.STAGE: np.repeat(stage, len(self.eta)),
                                  names.ETA: np.tile(self.eta, len(t)),
                                  names.U: u.ravel(),
                                  names.error_of(names.U): err.ravel()})

    def to_xarray(self):
        """A CF-style Dataset of u and its error on the coordinates (t, eta)."""
        t, u, err = self._grid()
        dims = (names.T, names.ETA)
        return frames.dataset(
            {names.T: ((names.T,), t), names.ETA: ((names.ETA,), self.eta)},
            {names.U: (dims, u), names.error_of(names.U): (dims, err),
             names.STAGE: ((names.T,), np.atleast_1d(np.asarray(self.stage)))},
            comment=self.note or None)
