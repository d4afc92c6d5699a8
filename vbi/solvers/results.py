"""What a deterministic crossing returns: histories of the requested responses."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .._display import html_table, name_list, value_range
from .labelled import labelled_dataset
from .outputs import output_attributes
from .plot import plot_history
from .problem import Problem

__all__ = ["SimulationResult", "NonlinearSimulationResult", "with_element_histories"]

#: Outputs with one column per axle.
PER_AXLE_OUTPUTS = ("contact_force", "wheel_unloading")


@dataclass(frozen=True)
class SimulationResult:
    """Histories of one crossing (or of a batch of crossings).

    ``result[name]`` is one history; :meth:`to_dataset` gives them all as an xarray
    Dataset, :meth:`plot` draws one; the ``repr`` names the solver, the steps and the
    outputs (Jupyter shows a table of outputs, units and ranges).

    Parameters
    ----------
    t : (n + 1,) ndarray
        Time, s.
    histories : mapping name → ndarray
        ``(n + 1,)`` per response (``(n + 1, n_axles)`` for ``"contact_force"``); with a
        batch of ``S`` samples a leading axis of length S.
    solver : str
        The engine that ran (a key of :data:`vbi.solvers.SOLVERS`).
    sweeps : int
        Whole-process iterations used (1 for the direct solver).
    residual : float
        Final relative change of the contact-point deflections (0 for direct).
    problem : Problem, optional
        The problem solved (needed by :meth:`bridge_displacement`).

    Raises
    ------
    KeyError
        ``result[name]`` for a response that was not requested (the available ones are
        listed).
    """

    t: np.ndarray
    histories: Mapping[str, np.ndarray]
    solver: str
    sweeps: int = 1
    residual: float = 0.0
    problem: Problem | None = field(default=None, repr=False)
    _modal: np.ndarray | None = field(default=None, repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.histories[name]
        except KeyError:
            raise KeyError(f"no history {name!r}; available: {sorted(self.histories)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.histories

    @property
    def names(self) -> tuple[str, ...]:
        """The response names, in the order requested."""
        return tuple(self.histories)

    def bridge_displacement(self, x) -> np.ndarray:
        """Bridge deflection at deck positions over time.

        Available for single (unbatched) runs, which keep the modal coordinates.

        Parameters
        ----------
        x : float or array_like
            Positions along the deck, m, any shape, in ``[0, L]``.

        Returns
        -------
        ndarray of shape ``(n + 1, *x.shape)``
            Deflection, m, upward positive.

        Raises
        ------
        ValueError
            For a batched run (request ``"bridge@X"`` outputs instead) or a point off the deck.
        """

        if self._modal is None:
            raise ValueError("bridge_displacement needs the modal history, which batched "
                             "runs do not keep; request 'bridge@X' outputs instead")
        x = np.asarray(x, dtype=float)
        if np.any((x < 0) | (x > self.problem.bridge.length)):
            raise ValueError(f"x must lie on the span [0, {self.problem.bridge.length:g}] m")
        phi = self.problem.bridge_modal_values(x)  # (*x.shape, n_modes)
        return np.tensordot(self._modal, phi, axes=([1], [-1]))

    # ------------------------------------------------------------ display and conversion
    def _batched(self) -> bool:
        """Whether the histories have a leading sample axis (a batch of crossings)."""
        return any(v.ndim == (2 if name in PER_AXLE_OUTPUTS else 1) + 1 for name, v in self.histories.items())

    def __repr__(self) -> str:
        batch = self._batched()
        first = next(iter(self.histories.values()), np.empty(0))
        size = f", samples={first.shape[0]}" if batch else ""
        end = float(self.t[-1]) if self.t.size else 0.0
        return (f"SimulationResult(solver={self.solver!r}, sweeps={self.sweeps}, "
                f"time=0–{end:.4g} s in {self.t.size - 1} steps{size}, "
                f"{len(self.histories)} outputs: {name_list(self.names)})")

    def _repr_html_(self) -> str:
        rows = [(name, output_attributes(name)["units"], "×".join(map(str, v.shape)), value_range(v))
                for name, v in self.histories.items()]
        title = (f"SimulationResult — solver {self.solver!r}, {self.sweeps} sweep(s), "
                 f"{self.t.size - 1} steps of {self.t[1] - self.t[0] if self.t.size > 1 else 0:.4g} s")
        return html_table(title, rows, header=("output", "units", "shape", "range (SI)"))

    def to_dataset(self):
        """The histories as an ``xarray.Dataset`` (dims ``time``, ``axle``, ``sample``).

        One variable per output, named as the output, with CF ``units`` and
        ``long_name`` (:func:`vbi.solvers.outputs.output_attributes`) and, for deck
        outputs, the ``deck_position`` (m); coordinates ``time`` (s), ``axle`` (1 leads)
        and, for a train, ``car``; provenance (vbi version, solver, sweeps, Δt, speed,
        the problem) in ``ds.attrs``. A batch of crossings has a leading ``sample`` dim.

        Returns
        -------
        xarray.Dataset

        Raises
        ------
        ImportError
            Without xarray (the optional extra ``vbi[studies]``).
        """
        batch = self._batched()
        variables = {name: (name, "", v) for name, v in self.histories.items()}
        attrs = {"title": "vbi crossing", "analysis": "simulate", "solver": self.solver,
                 "sweeps": int(self.sweeps), "residual": float(self.residual)}
        return labelled_dataset(self.t, variables, self.problem, attrs, sample_axis=batch)

    def plot(self, name: str, *, axle: int | None = None, sample: int | None = None, ax=None, **style):
        """Plot the history of output ``name`` in the paper's style (display units: mm, kN, …).

        Parameters
        ----------
        name : str
            An output of this result (:attr:`names`).
        axle : int, optional
            0-based axle of a per-axle output (default 0, the leading axle).
        sample : int, optional
            The crossing of a batch to draw (default 0).
        ax : matplotlib Axes, optional
            Draw here; default a new figure.
        **style
            Passed to ``Axes.plot``.

        Returns
        -------
        matplotlib Axes
        """
        values = self[name]
        if self._batched():
            values = values[0 if sample is None else sample]
        elif sample is not None:
            raise ValueError("sample= applies to a batch of crossings; this result has one")
        return plot_history(self.t, values, name, ax=ax, axle=axle, **style)


def with_element_histories(ds, result):
    """``ds`` with the hysteretic elements' histories and the Newton record of ``result``.

    Parameters
    ----------
    ds : xarray.Dataset
        :meth:`SimulationResult.to_dataset` of ``result``.
    result : SimulationResult
        A result with ``element_names``, ``element_deflection``, ``element_z``,
        ``element_force`` (``([S,] n + 1, E)`` or None) and ``newton_iterations``
        (``(n + 1,)`` or None).

    Returns
    -------
    xarray.Dataset
        With ``element_deflection`` (m), ``element_z`` (m) and ``element_force`` (N) over
        ``([sample,] time, element)``, the coordinate ``element`` (the element names), and
        ``newton_iterations`` over ``time``, those that ``result`` holds.
    """
    lead = ("sample",) if "sample" in ds.dims else ()
    meaning = {"element_deflection": ("m", "deflection of the hysteretic element"),
               "element_z": ("m", "hysteretic variable z of the element"),
               "element_force": ("N", "spring force of the hysteretic element")}
    if result.element_names:
        ds = ds.assign_coords(element=("element", list(result.element_names),
                                       {"long_name": "hysteretic element"}))
        for name, (units, long_name) in meaning.items():
            values = getattr(result, name)
            if values is not None:
                ds[name] = (lead + ("time", "element"), np.asarray(values),
                            {"units": units, "long_name": long_name})
    if result.newton_iterations is not None:
        ds["newton_iterations"] = ("time", np.asarray(result.newton_iterations),
                                   {"units": "1", "long_name": "Newton updates in the step"})
    return ds


@dataclass(frozen=True, repr=False)  # the short repr of SimulationResult
class NonlinearSimulationResult(SimulationResult):
    """A :class:`vbi.SimulationResult` of a nonlinear crossing, with the Newton record and the
    hysteretic elements' histories.

    Made by :func:`vbi.simulate` for a nonlinear problem; its fields are its constructor's
    parameters, those of :class:`vbi.SimulationResult` first.

    Parameters
    ----------
    t, histories, solver, sweeps, residual, problem
        As for :class:`vbi.SimulationResult`.
    newton_tol : float

        Scaled residual tolerance of (NC2).
    newton_iterations : (n + 1,) int ndarray
        Newton updates used at each step (the most any sample of the batch needed).
    newton_residual : float
        Largest scaled residual accepted over the run.
    element_names : tuple of str
        Names of the hysteretic elements.
    element_deflection, element_z, element_force : ndarray, ``([S,] n + 1, E)``
        Δ_e (m), z_e (m) and the spring force α·k·Δ + (1 − α)·k·z (N) of each element.
    """

    newton_tol: float = 0.0
    newton_iterations: np.ndarray = field(default=None, repr=False)
    newton_residual: float = 0.0
    element_names: tuple = ()
    element_deflection: np.ndarray = field(default=None, repr=False)
    element_z: np.ndarray = field(default=None, repr=False)
    element_force: np.ndarray = field(default=None, repr=False)

    def to_dataset(self):
        """:meth:`SimulationResult.to_dataset` with the hysteretic elements and the Newton record.

        Adds ``element_deflection`` (m), ``element_z`` (m) and ``element_force`` (N) over
        ``([sample,] time, element)``, the coordinate ``element`` (the element names), and
        ``newton_iterations`` over ``time``; ``newton_tol`` and ``newton_residual`` in
        ``ds.attrs``.

        Returns
        -------
        xarray.Dataset

        Raises
        ------
        ImportError
            Without xarray (the optional extra ``vbi[studies]``).
        """
        ds = with_element_histories(super().to_dataset(), self)
        ds.attrs.update(newton_tol=float(self.newton_tol), newton_residual=float(self.newton_residual))
        return ds


