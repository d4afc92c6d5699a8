"""vbi — random vibration of vehicle–bridge coupled systems.

A research workbook reproducing *Random dynamic analysis for simplified vehicle model
based on explicit time-domain method*: a 10-DOF rail vehicle derived with SymPy
(Eqs. 1–16), a finite-element simply supported beam, Newmark-β integration, the
whole-process iteration and a direct coupled solver, the explicit time-domain method
(ETDM, Sections 5.1–5.4) and Monte Carlo simulation.

SI units throughout (m, kg, s, N, rad); displacements upward positive.
"""

from .bridge import Beam, ModalBasis, Rayleigh
from .coupled import SimulationResult, simulate
from .etdm import ExplicitMap, etdm, etdm_memory_estimate, explicit_map
from .irregularity import Irregularity, IrregularitySamples
from .montecarlo import monte_carlo
from .newmark import Newmark, NewmarkCoefficients, recursion_matrices
from .parameters import PAPER, Parameter, ParameterSet
from .problem import Problem, paper_problem
from .statistics import Statistics
from .symbolic import VEHICLE_DOFS, VehicleDerivation, derive_vehicle
from .vehicle import VehicleModel, vehicle_model

__version__ = "0.1.0"

__all__ = [
    "PAPER", "Parameter", "ParameterSet",
    "derive_vehicle", "VehicleDerivation", "VEHICLE_DOFS",
    "VehicleModel", "vehicle_model",
    "Beam", "Rayleigh", "ModalBasis",
    "Newmark", "NewmarkCoefficients", "recursion_matrices",
    "Problem", "paper_problem",
    "simulate", "SimulationResult",
    "Irregularity", "IrregularitySamples",
    "etdm", "monte_carlo", "explicit_map", "ExplicitMap", "etdm_memory_estimate", "Statistics",
]
