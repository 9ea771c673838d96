"""Time series and velocity profiles of one avalanche as NumPy arrays."""

from dataclasses import dataclass

import numpy as np

#: the sampled quantities; each has an ``*_error`` array beside it.
FIELDS = ("S", "q", "h", "gamma", "u_surface")


@dataclass(frozen=True, repr=False)
class Samples:
    """States at the times ``t``: float64 arrays of S*, q*, h*, γ* and the surface
    velocity with their absolute errors, the stage of each time, and the
    full-precision :class:`~slump.series.model.state.State` objects in ``states``."""

    t: np.ndarray
    stage: np.ndarray
    S: np.ndarray
    S_error: np.ndarray
    q: np.ndarray
    q_error: np.ndarray
    h: np.ndarray
    h_error: np.ndarray
    gamma: np.ndarray
    gamma_error: np.ndarray
    u_surface: np.ndarray
    u_surface_error: np.ndarray
    states: tuple

    @classmethod
    def of(cls, states):
        """The arrays of a sequence of States."""
        arrays = {"t": np.array([float(s.t) for s in states]),
                  "stage": np.array([s.stage for s in states])}
        for name in FIELDS:
            arrays[name] = np.array([float(getattr(s, name).value) for s in states])
            arrays[f"{name}_error"] = np.array([float(getattr(s, name).error) for s in states])
        return cls(states=tuple(states), **arrays)

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        stages = ", ".join(f"{k}: {int(np.sum(self.stage == k))}"
                           for k in dict.fromkeys(self.stage.tolist()))
        return f"Samples({len(self)} times in [{self.t.min():g}, {self.t.max():g}]; {stages})"

    def to_pandas(self):
        """A pandas DataFrame with one row per time (needs pandas)."""
        import pandas as pd

        columns = ["t", "stage"] + [c for f in FIELDS for c in (f, f"{f}_error")]
        return pd.DataFrame({c: getattr(self, c) for c in columns})


@dataclass(frozen=True, repr=False)
class ProfileSample:
    """u*(η, t*) at depths ``eta`` = y*/h* with its absolute error, at one time."""

    t: float
    stage: str
    eta: np.ndarray
    u: np.ndarray
    u_error: np.ndarray

    def __repr__(self):
        return (f"ProfileSample(t*={self.t:g}, {self.stage}, {len(self.eta)} depths, "
                f"u* in [{self.u.min():.6g}, {self.u.max():.6g}])")
