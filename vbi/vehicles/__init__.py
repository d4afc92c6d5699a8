"""Vehicles: SymPy derivation of M, C, K (Eqs. 1–16), the symbolic builder for vehicles of
your own, road vehicles, trains, the catalogue of published coaches and moving-load trains.

* :mod:`~vbi.vehicles.symbolic` — :func:`derive_vehicle`, the paper's 10-DOF coach;
* :mod:`~vbi.vehicles.model` — :class:`VehicleModel`, :func:`vehicle_model`;
* :mod:`~vbi.vehicles.hysteretic` — :class:`HystereticElement`: Bouc–Wen elements in a vehicle;
* :mod:`~vbi.vehicles.builder` — :class:`VehicleBuilder` → :class:`VehicleEquations`;
* :mod:`~vbi.vehicles.road` — quarter car, half car, two- and three-axle trucks;
* :mod:`~vbi.vehicles.train` — :class:`Train` (a train is a :class:`VehicleModel`);
* :mod:`~vbi.vehicles.catalogue` — :func:`vehicle_catalogue`, :func:`catalogue_vehicle`, …;
* :mod:`~vbi.vehicles.moving_loads` — :class:`MovingLoads`, :func:`hslm` (EN 1991-2 Annex E).
"""

from .builder import (
                        KINEMATICS,
                        VehicleBuilder,
                        VehicleEquations,
                        rail_vehicle_builder,
                        rail_vehicle_equations,
)
from .catalogue import (
                        CatalogueEntry,
                        CatalogueParameter,
                        catalogue_entry,
                        catalogue_train,
                        catalogue_vehicle,
                        vehicle_catalogue,
)
from .hysteretic import HystereticElement, NonlinearVehicle, hysteretic_elements, rail_vehicle_elements
from .model import RAIL_VEHICLE_ALIASES, VehicleModel, vehicle_model
from .moving_loads import HSLM_TRAINS, MovingLoads, hslm
from .road import (
                        ROAD_VEHICLE_DEFAULTS,
                        ROAD_VEHICLES,
                        half_car,
                        quarter_car,
                        road_vehicle_equations,
                        three_axle_truck,
                        two_axle_truck,
                        tyre_stiffness,
)
from .symbolic import MODELS, VEHICLE_DOFS, VehicleDerivation, derive_vehicle, energy_matrices
from .train import Train

__all__ = ["VehicleModel", "vehicle_model", "RAIL_VEHICLE_ALIASES",
           "derive_vehicle", "VehicleDerivation", "VEHICLE_DOFS", "MODELS", "energy_matrices",
           "VehicleBuilder", "VehicleEquations", "KINEMATICS", "rail_vehicle_builder",
           "rail_vehicle_equations",
           "quarter_car", "half_car", "two_axle_truck", "three_axle_truck", "road_vehicle_equations",
           "tyre_stiffness", "ROAD_VEHICLES", "ROAD_VEHICLE_DEFAULTS",
           "Train",
           "HystereticElement", "NonlinearVehicle", "hysteretic_elements", "rail_vehicle_elements",
           "vehicle_catalogue", "catalogue_entry", "catalogue_vehicle", "catalogue_train",
           "CatalogueEntry", "CatalogueParameter",
           "MovingLoads", "hslm", "HSLM_TRAINS"]
