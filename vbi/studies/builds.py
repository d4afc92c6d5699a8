"""Ready-made builds for :func:`vbi.sweep` (what the command line sweeps)."""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

__all__ = ["SPEED_UNITS", "SpeedBuild"]

#: Speed units a :class:`SpeedBuild` accepts, with their factor to m/s.
SPEED_UNITS = MappingProxyType({"m/s": 1.0, "km/h": 1 / 3.6})


@dataclass(frozen=True)
class SpeedBuild:
    """A ``build`` for speed sweeps of the paper's example: ``SpeedBuild(...)(speed)``
    returns ``(paper_problem(model, speed=speed·factor, …), spectrum)``.

    Parameters
    ----------
    model : {"simplified", "conventional"}
    unit : {"m/s", "km/h"}
        Unit of the grid's speeds (the Problem gets m/s).
    spectrum : str
        Spectrum name (:func:`vbi.spectrum_from_name`), resolved once here.
    problem_options : mapping
        Further keywords of :func:`vbi.paper_problem` (``dt``, ``damping``, ``approach``, …).
    train : str, optional
        A catalogue vehicle (:func:`vbi.vehicle_catalogue`, or an alias such as "ice3"):
        ``n_cars`` of them at their published car length replace the paper's coach
        (:func:`vbi.catalogue_train`), on the paper's bridge.
    n_cars : int
        Cars of the ``train``.

    Picklable, so it runs on Dask workers.
    """

    model: str = "simplified"
    unit: str = "m/s"
    spectrum: str = "eq56"
    problem_options: Mapping = field(default_factory=dict)
    train: str | None = None
    n_cars: int = 8

    def __post_init__(self):
        from ..track.registry import spectrum_from_name
        from ..vehicles.catalogue import catalogue_train

        if self.unit not in SPEED_UNITS:
            raise ValueError(f"unit must be one of {tuple(SPEED_UNITS)}, got {self.unit!r}")
        object.__setattr__(self, "problem_options", dict(self.problem_options))
        object.__setattr__(self, "_spectrum", spectrum_from_name(self.spectrum))
        train = None if self.train is None else catalogue_train(self.train, self.n_cars)
        object.__setattr__(self, "_train", train)
        self(1.0)  # fail now on a bad model or option, not at the first grid point

    @property
    def name(self) -> str:
        vehicle = self.model if self.train is None else f"{self.n_cars} x {self.train}"
        return f"SpeedBuild({vehicle}, {self.unit}, {self.spectrum})"

    def __call__(self, speed: float):
        from ..solvers.problem import paper_problem

        if isinstance(speed, bool) or not isinstance(speed, numbers.Real):
            raise ValueError(f"speed must be a number ({self.unit}), got {speed!r}")
        problem = paper_problem(self.model, speed=float(speed) * SPEED_UNITS[self.unit],
                                **self.problem_options)
        if self._train is not None:
            problem = problem.replace(vehicle=self._train)
        return problem, self._spectrum


