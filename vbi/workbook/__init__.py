"""The workbook: plots, code-drawn schematics and the papermill runner of the notebooks.

``python -m vbi.workbook`` (``make figures``) runs every notebook; see :mod:`.runner`.
"""

from . import check_plots, drawing, plotting
from .plotting import FigureFolder
from .runner import main, notebook_parameters, run_workbook

__all__ = ["FigureFolder", "check_plots", "drawing", "plotting", "run_workbook", "notebook_parameters",
           "main"]
