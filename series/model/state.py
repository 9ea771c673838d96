"""The state of the flowing layer at one instant."""

from dataclasses import dataclass


@dataclass(frozen=True)
class State:
    """S*, q*, h*, basal shear rate γ* and surface velocity at time ``t``.

    ``stage`` is "entrainment", "bypass", "detrainment" or "rest"; every field
    but ``t`` and ``stage`` is an :class:`~slump.eigen.estimate.Estimate`.
    """

    t: object
    stage: str
    S: object
    q: object
    h: object
    gamma: object
    u_surface: object
