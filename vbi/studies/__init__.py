"""Studies built on the solvers: the paper's studies (what the workbook's notebooks call),
parameter sweeps (serial or on Dask, results as xarray), resonance tools and the explorer."""

from .._parallel import local_cluster
from .deck_end import DeckEndStudy, deck_end_study
from .drive_by import DRIVE_BY_OUTPUT, DriveByStudy, drive_by_study
from .explorer import ExplorerView, draw_explorer, explorer_update
from .fidelity import resolving_dt, time_step_study, unloading_study
from .nonlinear import (
    COMPARISON_OUTPUTS,
    METHOD_LABELS,
    ContactLossStudy,
    compare_methods,
    contact_loss_study,
    format_std_errors,
    nonlinear_pair,
    std_errors,
)
from .paper import compare_models, mc_convergence, speed_sweep, table1_rows
from .resonance import EN1990_DECK_ACCELERATION_LIMITS, first_frequency, resonance_speeds
from .spectra import SPECTRUM_OUTPUTS, spectrum_comparison
from .sweep_plot import plot_sweep_point
from .sweeps import load_sweep, point_key, save_sweep, sweep
from .track import (
    DeckEndComparison,
    ReceptanceStudy,
    TrackComparison,
    deck_end_comparison,
    receptance_study,
    track_comparison,
)

__all__ = ["compare_models", "speed_sweep", "mc_convergence", "table1_rows",
           "time_step_study", "unloading_study", "resolving_dt", "spectrum_comparison", "SPECTRUM_OUTPUTS",
           "sweep", "save_sweep", "load_sweep", "point_key", "plot_sweep_point", "local_cluster",
           "resonance_speeds", "first_frequency", "EN1990_DECK_ACCELERATION_LIMITS",
           "explorer_update", "draw_explorer", "ExplorerView",
           "nonlinear_pair", "compare_methods", "std_errors", "format_std_errors", "contact_loss_study",
           "ContactLossStudy", "COMPARISON_OUTPUTS", "METHOD_LABELS",
           "drive_by_study", "DriveByStudy", "DRIVE_BY_OUTPUT", "deck_end_study", "DeckEndStudy",
           "receptance_study", "ReceptanceStudy", "track_comparison", "TrackComparison",
           "deck_end_comparison", "DeckEndComparison"]
