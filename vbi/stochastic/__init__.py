"""Random vibration: the front doors :func:`etdm`, :func:`pem`, :func:`monte_carlo` and
:func:`reduced_monte_carlo`, and the engines beneath them.

* :mod:`~vbi.stochastic.explicit` — :func:`etdm`, choosing an ETDM engine:
  :mod:`~vbi.stochastic.dense` (the explicit map, Sections 5.1–5.4),
  :mod:`~vbi.stochastic.marching` (moments marched with covariance-factor columns) or
  :mod:`~vbi.stochastic.linearized` (Gaussian equivalent linearisation);
* :mod:`~vbi.stochastic.covariance` — the irregularity's covariance factor (one choice for all);
* :mod:`~vbi.stochastic.pseudo_excitation` — :func:`pem`;
* :mod:`~vbi.stochastic.montecarlo` — :func:`monte_carlo` in seeded batches;
* :mod:`~vbi.stochastic.reduced` — :func:`reduced_monte_carlo` (the linear part marched, the
  local nonlinear forces solved per step);
* :mod:`~vbi.stochastic.stationary` — :func:`stationary_std`, the stationary reference;
* :mod:`~vbi.stochastic.hysteretic_system` — a linear system with Bouc–Wen elements under
  white noise (stationary and non-stationary linearisation, Monte Carlo);
* :mod:`~vbi.stochastic.statistics` — :class:`Statistics`, what every method returns.
"""

from .dense import ExplicitMap, explicit_map
from .explicit import ETDM_METHODS, etdm
from .hysteretic_system import (
                                HystereticSystem,
                                LinearizationError,
                                NonstationaryLinearization,
                                StationaryLinearization,
                                WhiteNoiseSimulation,
                                bouc_wen_oscillator,
                                nonstationary_linearization,
                                simulate_white_noise,
                                stationary_linearization,
)
from .linearized import LINEARIZATIONS
from .memory import etdm_memory_estimate
from .montecarlo import draw_samples, monte_carlo
from .pseudo_excitation import pem
from .reduced import ReducedCrossing, reduced_monte_carlo
from .stationary import stationary_std
from .statistics import Statistics

__all__ = ["etdm", "ETDM_METHODS", "explicit_map", "ExplicitMap", "etdm_memory_estimate", "monte_carlo",
           "draw_samples", "pem", "stationary_std", "Statistics", "reduced_monte_carlo", "ReducedCrossing",
           "LINEARIZATIONS", "HystereticSystem", "LinearizationError", "bouc_wen_oscillator",
           "stationary_linearization", "StationaryLinearization", "nonstationary_linearization",
           "NonstationaryLinearization", "simulate_white_noise", "WhiteNoiseSimulation"]
