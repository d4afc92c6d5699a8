"""Trains: vehicles in running order, coupled only through the deck they share.

A :class:`Train` *is* a :class:`~vbi.vehicles.model.VehicleModel`: its M, C, K are the
cars' matrices block-diagonally (cars have no couplers in this planar model), its wheel
DOFs and axles are the cars' in running order, and every DOF and alias carries its car::

    train = vbi.Train([coach, coach, coach], gaps=[4.9, 4.9])
    train.dof_names[:2]       # ('car1.Zc', 'car1.beta_c')
    "car3.body_bounce_acc"    # an output name the solvers understand

Axle offsets accumulate in running order: car j + 1 starts ``gaps[j]`` metres behind the
last axle of car j. Each car keeps its own static axle loads.
"""

from __future__ import annotations

from collections.abc import Sequence
from numbers import Real

import numpy as np

from .._lazy import LazyModule
from .._validation import integer_at_least, positive
from .model import VehicleModel

sla = LazyModule("scipy.linalg")  # imported on first use: import vbi stays light

__all__ = ["Train", "stacked_arguments"]


def stacked_arguments(vehicles, label: str) -> tuple[dict, list[slice]]:
    """What :class:`VehicleModel` needs for several vehicles side by side, and their DOFs.

    The matrices block-diagonally (each vehicle's linear K), the wheels, static loads,
    names and aliases prefixed ``f"{label}{k}."`` (k = 1 …), the hysteretic elements shifted
    and renamed, the contact stiffnesses joined when every vehicle has its own.

    Parameters
    ----------
    vehicles : sequence of VehicleModel
    label : str
        The prefix's stem: ``"car"`` in a train, ``"veh"`` for traffic.

    Returns
    -------
    arguments : dict
        ``M, C, K, wheel_dofs, axle_loads, dof_names, aliases, elements,
        contact_stiffness`` for :class:`VehicleModel`.
    slices : list of slice
        The DOFs of each vehicle in the stacked DOF vector.
    """
    names, aliases, wheels, slices = [], {}, [], []
    start = 0
    for k, v in enumerate(vehicles, start=1):
        prefix = f"{label}{k}."
        names += [prefix + n for n in v.dof_names]
        aliases.update({prefix + a: prefix + t for a, t in v.aliases.items()})
        wheels += [start + w for w in v.wheel_dofs]
        slices.append(slice(start, start + v.n_dof))
        start += v.n_dof
    elements = [e.shifted(s.start, start, prefix=f"{label}{k}.")
                for k, (v, s) in enumerate(zip(vehicles, slices), start=1) for e in v.elements]
    own = [v.contact_stiffness for v in vehicles]
    arguments = dict(
        M=sla.block_diag(*(v.M for v in vehicles)), C=sla.block_diag(*(v.C for v in vehicles)),
        K=sla.block_diag(*(v.linear_K for v in vehicles)), wheel_dofs=wheels,
        axle_loads=np.concatenate([v.axle_loads for v in vehicles]), dof_names=names, aliases=aliases,
        elements=elements, contact_stiffness=None if any(k is None for k in own) else np.concatenate(own))
    return arguments, slices


class Train(VehicleModel):
    """Vehicles in running order, the first one leading.

    Parameters
    ----------
    vehicles : sequence of VehicleModel, length n_cars >= 1
        The cars, leading car first.
    gaps : sequence of float, length n_cars − 1, m
        ``gaps[j]`` is the distance from the last axle of car j + 1 to the first axle of
        car j + 2 (cars numbered from 1), >= 0. Empty (or omitted) for one car.
    name : str, optional
        Default ``"train of N cars"``.

    Attributes
    ----------
    cars : tuple of VehicleModel
        The vehicles, as given (not copied: they are immutable).
    gaps : (n_cars − 1,) ndarray, m
    car_of_axle : tuple of int, length n_axles
        Index into :attr:`cars` (0-based) of the car each axle belongs to.
    car_dofs : tuple of slice
        The DOFs of each car in the train's DOF vector.
    car_offsets : (n_cars,) ndarray, m
        Offset added to each car's own axle offsets.

    The train's ``contact_stiffness`` (N/m per axle) is its cars' own, in order, when
    every car has one (road vehicles' tyres), else None.

    DOF names are ``"car{j}.{name}"`` and aliases ``"car{j}.{alias}"`` with j = 1 … n_cars.
    The attributes above come besides those of :class:`VehicleModel`.

    Raises
    ------
    ValueError
        For an empty train, a car that is not a :class:`VehicleModel` (moving loads
        cannot be coupled), or gaps of the wrong length or negative.

    Examples
    --------
    >>> coach = vbi.vehicle_model("simplified")
    >>> train = vbi.Train.repeat(coach, 3, car_length=30.0)
    >>> train.n_cars, train.n_axles, train.dof_names[10]
    (3, 12, 'car2.Zc')
    """

    def __init__(self, vehicles: Sequence[VehicleModel], gaps: Sequence[float] = (),
                 name: str | None = None):
        if isinstance(vehicles, VehicleModel) or not isinstance(vehicles, Sequence):
            raise ValueError("vehicles must be a sequence of vbi.VehicleModel (a list of cars), "
                             f"got {type(vehicles).__name__}")
        cars = tuple(vehicles)
        if not cars:
            raise ValueError("vehicles must contain at least one vbi.VehicleModel (the train is empty)")
        for j, car in enumerate(cars):
            if not isinstance(car, VehicleModel):
                raise ValueError(f"vehicles[{j}] must be a vbi.VehicleModel, got {type(car).__name__}")
        if isinstance(gaps, Real) or isinstance(gaps, (str, bytes)):
            raise ValueError(f"gaps must be a sequence of {len(cars) - 1} distances (m), got {gaps!r}")
        try:
            gap_values = [g for g in gaps]
        except TypeError:
            raise ValueError(f"gaps must be a sequence of {len(cars) - 1} distances (m), "
                             f"got {type(gaps).__name__}") from None
        if len(gap_values) != len(cars) - 1:
            raise ValueError(f"gaps must have n_cars - 1 = {len(cars) - 1} entries (one between each "
                             f"pair of consecutive cars), got {len(gap_values)}")
        for j, g in enumerate(gap_values):
            if isinstance(g, bool) or not isinstance(g, Real) or not np.isfinite(g) or g < 0:
                raise ValueError(f"gaps[{j}] must be a finite distance >= 0 m (last axle of car {j + 1} "
                                 f"to first axle of car {j + 2}), got {g!r}")
        gap_arr = np.array(gap_values, dtype=float)

        offsets = np.zeros(len(cars))
        for j in range(1, len(cars)):
            prev, car = cars[j - 1], cars[j]
            rear = offsets[j - 1] + prev.axle_offsets.max()
            offsets[j] = rear + gap_arr[j - 1] - car.axle_offsets.min()

        arguments, slices = stacked_arguments(cars, "car")
        car_of_axle = [j for j, car in enumerate(cars) for _ in range(car.n_axles)]
        super().__init__(
            **arguments,
            axle_offsets=np.concatenate([o + c.axle_offsets for o, c in zip(offsets, cars)]),
            name=f"train of {len(cars)} cars" if name is None else str(name),
        )
        gap_arr.setflags(write=False)
        offsets.setflags(write=False)
        # VehicleModel instances are immutable: these are set once, here, at construction.
        self.cars = cars
        self.gaps = gap_arr
        self.car_offsets = offsets
        self.car_of_axle = tuple(car_of_axle)
        self.car_dofs = tuple(slices)

    @property
    def linear_vehicle(self) -> Train:
        """The train of the cars' linear vehicles (every hysteretic element a linear spring)."""
        if not self.elements:
            return self
        return Train([car.linear_vehicle for car in self.cars], self.gaps, name=self.name)

    def with_elements(self, elements):
        """Not for a train: give its cars their elements (``car.with_elements``) instead.

        Parameters
        ----------
        elements : sequence of HystereticElement
            Refused.

        Raises
        ------
        ValueError
            Always: a train takes its hysteretic elements from its cars.
        """
        raise ValueError("a Train takes its hysteretic elements from its cars: build the cars with "
                         "car.with_elements(...) (or vbi.vehicle_model(..., secondary=...))")

    @property
    def n_cars(self) -> int:
        """Number of cars."""
        return len(self.cars)

    @classmethod
    def repeat(cls, vehicle: VehicleModel, n_cars: int, car_length: float,
               name: str | None = None) -> Train:
        """A uniform train of ``n_cars`` copies of ``vehicle``.

        Parameters
        ----------
        vehicle : VehicleModel
            The car, repeated (not copied: it is immutable).
        n_cars : int
            Number of cars, >= 1.
        car_length : float
            Distance between the first axles of consecutive cars, m (for coaches: the
            length over couplers). Must exceed the vehicle's own axle spread (first to
            last axle).
        name : str, optional
            Default ``"train of N cars"``.

        Returns
        -------
        Train

        Raises
        ------
        ValueError
            If ``vehicle`` is not a VehicleModel, ``n_cars`` < 1, or ``car_length`` does
            not exceed the axle spread.
        """

        if not isinstance(vehicle, VehicleModel):
            raise ValueError(f"vehicle must be a vbi.VehicleModel, got {type(vehicle).__name__}")
        n_cars = integer_at_least("n_cars", n_cars, 1)
        car_length = positive("car_length", car_length, "m")
        spread = float(vehicle.axle_offsets.max() - vehicle.axle_offsets.min())
        if car_length <= spread:
            raise ValueError(f"car_length must exceed the vehicle's axle spread {spread:g} m "
                             f"(first to last axle), got {car_length:g} m")
        return cls([vehicle] * n_cars, [car_length - spread] * (n_cars - 1), name=name)

    def __repr__(self) -> str:
        return (f"Train(name={self.name!r}, n_cars={self.n_cars}, n_dof={self.n_dof}, "
                f"n_axles={self.n_axles}, length={self.length:g} m)")
