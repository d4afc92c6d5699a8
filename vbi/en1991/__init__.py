"""The EN 1991-2 dynamic check of railway bridges (6.4.4–6.4.6, Annex E) with EN 1990 A2 limits.

* :func:`damping` (Table 6.6), :func:`added_damping` (eq. (6.13), Figure 6.15);
* :func:`phi_2`, :func:`phi_3`, :func:`phi` (6.4.5.2), :func:`determinant_length`
  (Table 6.2, case 5);
* :data:`EN1990_DECK_ACCELERATION_LIMITS`, :func:`deck_acceleration_limit`,
  :func:`frequency_cutoff` (EN 1990 A2.4.4.2.1);
* :func:`natural_frequency_limits` (Figure 6.10) and :func:`dynamic_analysis_required`
  (Figure 6.9);
* :class:`SimpleSpan`, :func:`moving_force_response`, :func:`moving_force_peaks`: moving
  forces on a simply supported span, the exact modal solution step by step;
* :func:`check_speeds` (6.4.6.2): the speeds of a check;
* :func:`train_signature`, :func:`lir_acceleration`, :func:`der_acceleration`: the
  ERRI D214 dynamic signature of a train and two estimates of the resonant acceleration;
* :func:`lm71_midspan_effects`, :func:`static_midspan_effects`, :func:`phi_irregularity`
  (Annex C's φ″): the comparison of 6.4.6.5(3) with Φ × α × LM71;
* :func:`dynamic_check`: the whole check as an ``xarray.Dataset``, :func:`check_summary`.
"""

from .check import check_summary, dynamic_check, hslm_trains
from .design_effect import (
    CLASSIFICATION_FACTORS,
    MidspanEffects,
    lm71_midspan_effects,
    phi_irregularity,
    static_midspan_effects,
)
from .dynamic_factor import (
    DETERMINANT_LENGTH_CASES,
    TRACK_MAINTENANCE,
    determinant_length,
    phi,
    phi_2,
    phi_3,
)
from .flowchart import FlowchartDecision, dynamic_analysis_required
from .frequency_limits import natural_frequency_limits
from .limits import DECK_TYPES, EN1990_DECK_ACCELERATION_LIMITS, deck_acceleration_limit, frequency_cutoff
from .moving_forces import (
    MovingForcePeaks,
    MovingForceResponse,
    SimpleSpan,
    moving_force_peaks,
    moving_force_response,
)
from .signature import der_acceleration, lir_acceleration, span_factor, train_signature
from .speeds import check_speeds
from .structural_damping import ADDED_DAMPING_MAX_SPAN, MATERIALS, added_damping, damping

__all__ = [
    "damping",
    "added_damping",
    "MATERIALS",
    "ADDED_DAMPING_MAX_SPAN",
    "phi_2",
    "phi_3",
    "phi",
    "determinant_length",
    "DETERMINANT_LENGTH_CASES",
    "TRACK_MAINTENANCE",
    "EN1990_DECK_ACCELERATION_LIMITS",
    "DECK_TYPES",
    "deck_acceleration_limit",
    "frequency_cutoff",
    "natural_frequency_limits",
    "dynamic_analysis_required",
    "FlowchartDecision",
    "SimpleSpan",
    "MovingForceResponse",
    "MovingForcePeaks",
    "moving_force_response",
    "moving_force_peaks",
    "check_speeds",
    "train_signature",
    "span_factor",
    "lir_acceleration",
    "der_acceleration",
    "lm71_midspan_effects",
    "static_midspan_effects",
    "phi_irregularity",
    "MidspanEffects",
    "CLASSIFICATION_FACTORS",
    "dynamic_check",
    "check_summary",
    "hslm_trains",
]
