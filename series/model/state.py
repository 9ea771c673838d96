"""The state of the flowing layer at one instant."""

from dataclasses import dataclass, fields, replace

from slump.eigen.estimate import Estimate


@dataclass(frozen=True)
class State:
    """S*, h*, q*, the basal shear rate γ_b* and the surface velocity u_s* at time ``t``
    (names of :mod:`slump.series.quantities.names`).

    ``stage`` is "entrainment", "bypass", "detrainment" or "rest"; every field
    but ``t`` and ``stage`` is an :class:`~slump.eigen.estimate.Estimate`.
    """

    t: object
    stage: str
    S: object
    q: object
    h: object
    gamma_b: object
    u_s: object

    def asked(self, digits):
        """The same state, its Estimates printing ``digits`` significant digits."""
        return replace(self, **{f.name: getattr(self, f.name).asked(digits)
                                for f in fields(self)
                                if isinstance(getattr(self, f.name), Estimate)})
