"""vbi — random vibration of vehicle–bridge coupled systems.

A research workbook reproducing *Random dynamic analysis for simplified vehicle model
based on explicit time-domain method*: a 10-DOF rail vehicle derived with SymPy
(Eqs. 1–16), a finite-element simply supported beam, Newmark-β integration, the
whole-process iteration and a direct coupled solver, the explicit time-domain method
(ETDM, Sections 5.1–5.4) and Monte Carlo simulation.

The package is a house with rooms; the flat names below are its public API:

* :mod:`vbi.elements` — element laws: the Bouc–Wen spring, its linearisation, wheel–rail contact;
* :mod:`vbi.vehicles` — SymPy derivation, the vehicle builder, road vehicles, trains,
  vehicles with hysteretic elements, the catalogue of published coaches, moving-load trains (HSLM);
* :mod:`vbi.bridges` — the bridge contract; single- and multi-span beams, modal bridges, damping;
* :mod:`vbi.track` — irregularity spectra, correlations and samples; the track structure;
* :mod:`vbi.solvers` — time integrators, the crossing :class:`Problem`, the linear and Newton
  engines and their front door :func:`simulate`;
* :mod:`vbi.stochastic` — ETDM (dense, marching, linearised), PEM, Monte Carlo, reduced Monte Carlo;
* :mod:`vbi.studies` — studies the notebooks call;
* :mod:`vbi.en1991` — the EN 1991-2 dynamic check of railway bridges (HSLM, real trains, interaction);
* :mod:`vbi.workbook` — plots and schematics.

Each layer imports only from the layers listed before it (``tests/test_layout.py`` checks it).

SI units throughout (m, kg, s, N, rad); displacements upward positive.
"""

from . import en1991 as en1991  # the EN 1991-2 dynamic check: vbi.en1991.dynamic_check
from ._validation import PlausibilityWarning
from ._version import __version__ as __version__
from .bridges import (
                      Beam,
                      Bridge,
                      ModalBasis,
                      ModalBridge,
                      ModalDamping,
                      MultiSpanBeam,
                      Rayleigh,
                      StiffnessLoss,
                      Support,
)
from .elements import BoucWen, gaussian_linearization
from .parameters import PAPER, Parameter, ParameterSet
from .solvers import (
                      Moving,
                      Newmark,
                      NewmarkCoefficients,
                      NewtonConvergenceError,
                      Problem,
                      ResolutionWarning,
                      SimulationResult,
                      amplification_matrices,
                      generalized_alpha,
                      paper_problem,
                      recursion_matrices,
                      simulate,
)
from .stochastic import (
                      ExplicitMap,
                      HystereticSystem,
                      LinearizationError,
                      Statistics,
                      bouc_wen_oscillator,
                      draw_samples,
                      etdm,
                      etdm_memory_estimate,
                      explicit_map,
                      monte_carlo,
                      nonstationary_linearization,
                      pem,
                      reduced_monte_carlo,
                      simulate_white_noise,
                      stationary_linearization,
                      stationary_std,
)
from .studies import (
                      EN1990_DECK_ACCELERATION_LIMITS,
                      first_frequency,
                      load_sweep,
                      resonance_speeds,
                      save_sweep,
                      sweep,
)
from .track import (
                      FRA,
                      ISO8608,
                      SPECTRUM_NAMES,
                      ChineseHSR,
                      German,
                      Irregularity,
                      IrregularitySamples,
                      Spectrum,
                      TabulatedSpectrum,
                      Track,
                      spectrum_from_name,
)
from .units import kmh
from .vehicles import (
                      VEHICLE_DOFS,
                      MovingLoads,
                      NonlinearVehicle,
                      Train,
                      VehicleBuilder,
                      VehicleDerivation,
                      VehicleEquations,
                      VehicleModel,
                      catalogue_entry,
                      catalogue_train,
                      catalogue_vehicle,
                      derive_vehicle,
                      half_car,
                      hslm,
                      quarter_car,
                      three_axle_truck,
                      two_axle_truck,
                      vehicle_catalogue,
                      vehicle_model,
)

__all__ = [
    "Track",
    "PAPER", "Parameter", "ParameterSet", "kmh", "PlausibilityWarning",
    "derive_vehicle", "VehicleDerivation", "VEHICLE_DOFS",
    "VehicleModel", "vehicle_model",
    "VehicleBuilder", "VehicleEquations",
    "quarter_car", "half_car", "two_axle_truck", "three_axle_truck",
    "Train", "vehicle_catalogue", "catalogue_entry", "catalogue_vehicle", "catalogue_train",
    "MovingLoads", "hslm",
    "Bridge", "Beam", "MultiSpanBeam", "ModalBridge", "Rayleigh", "ModalDamping", "ModalBasis",
    "Support", "StiffnessLoss",
    "Newmark", "NewmarkCoefficients", "recursion_matrices", "amplification_matrices", "generalized_alpha",
    "Problem", "Moving", "paper_problem", "ResolutionWarning",
    "simulate", "SimulationResult",
    "Irregularity", "IrregularitySamples",
    "Spectrum", "German", "FRA", "ChineseHSR", "ISO8608", "TabulatedSpectrum",
    "spectrum_from_name", "SPECTRUM_NAMES",
    "Track",
    "etdm", "monte_carlo", "draw_samples", "pem", "stationary_std", "explicit_map", "ExplicitMap",
    "etdm_memory_estimate",
    "Statistics",
    "BoucWen", "gaussian_linearization", "HystereticSystem", "bouc_wen_oscillator",
    "stationary_linearization", "nonstationary_linearization", "simulate_white_noise",
    "LinearizationError",
    "NonlinearVehicle", "NewtonConvergenceError", "reduced_monte_carlo",
    "sweep", "save_sweep", "load_sweep",
    "resonance_speeds", "first_frequency", "EN1990_DECK_ACCELERATION_LIMITS",
]
