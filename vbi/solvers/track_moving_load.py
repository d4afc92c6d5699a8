"""A constant axle load moving along a track on the embankment, in the time domain.

The track's own finite-element model (:func:`vbi.track.assembly.assemble_track`) is
integrated with vbi's generalised-α / Newmark scheme (:class:`vbi.Newmark`'s, in its
sparse form :class:`vbi.solvers.sparse_newmark.SparseNewmark`) under a
downward load P whose position ``x_P = v t`` moves along the rail; the load enters the
rail's DOFs through the Hermite shape functions at ``x_P``. The run starts from the
static equilibrium under the load at ``x_P = 0`` with zero velocity, so only the
difference between the static and the steady moving deflection rings at the start; the
track's damping removes it within a few tenths of a second.

The rail spans ``[−end, travel + end]``: ``end`` (default
:func:`vbi.track.assembly.end_length`, 20 decay lengths) keeps the free rail ends so far
from the load that their condition does not matter (tested by doubling it).

This is the time-domain check of Frýba's steady state
(:meth:`vbi.track.winkler.WinklerBeam.moving_load_deflection`): at speeds well below the
critical speed the deflection under the load matches it within what the discrete
supports explain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._lazy import LazyModule
from .._validation import finite_array, nonnegative, positive
from ..track.assembly import TrackModel, assemble_track, end_length
from ..track.structure import Track

spla = LazyModule("scipy.sparse.linalg")  # imported on first use: import vbi stays light

__all__ = ["MovingLoadResponse", "moving_load_response"]


@dataclass(frozen=True, eq=False)
class MovingLoadResponse:
    """Result of :func:`moving_load_response`.

    Attributes
    ----------
    t : (n + 1,) ndarray, s
    load_position : (n + 1,) ndarray, m
        ``x_P(t) = v t``.
    under_load : (n + 1,) ndarray, m
        Rail deflection under the load, upward positive.
    final : (n_dof,) ndarray
        Displacements of every DOF at the last step (:attr:`model` numbering).
    model : TrackModel
    """

    t: np.ndarray
    load_position: np.ndarray
    under_load: np.ndarray
    final: np.ndarray
    model: TrackModel

    def final_rail_deflection(self, x) -> np.ndarray:
        """Rail deflection (m) at points ``x`` (m, 1-D) at the last step."""
        return self.model.rail_shape_matrix(x) @ self.final


def moving_load_response(track: Track, load: float, speed: float, dt: float, travel: float,
                         end: float | None = None, rho_inf: float = 1.0) -> MovingLoadResponse:
    """Integrate a long embankment track under one constant moving load.

    Parameters
    ----------
    track : Track
    load : float
        P, N, positive downward.
    speed : float
        v, m/s, > 0.
    dt : float
        Time step, s.
    travel : float
        Distance the load travels, m (from x = 0 to ``travel``).
    end : float, optional
        Rail beyond the load's path on each side, m, rounded up to whole bays; default
        :func:`vbi.track.assembly.end_length`.
    rho_inf : float
        Generalised-α spectral radius at infinite frequency (1: average-acceleration Newmark).

    Returns
    -------
    MovingLoadResponse
    """
    from .sparse_newmark import SparseNewmark

    if not isinstance(track, Track):
        raise TypeError(f"track must be a vbi.Track, got {type(track).__name__}")
    P = float(finite_array("load", load, shape=()))
    v = positive("speed", speed, "m/s")
    dt = positive("dt", dt, "s")
    travel = positive("travel", travel, "m")
    l = track.sleeper_spacing
    end = end_length(track) if end is None else nonnegative("end", end, "m")
    n_end = math.ceil(end / l - 1e-9)
    n_bays = 2 * n_end + math.ceil(travel / l - 1e-9)
    model = assemble_track(track, n_bays, x_start=-n_end * l, on="ground")
    integrator = SparseNewmark.generalized_alpha(model.M, model.C, model.K, dt, rho_inf=rho_inf)
    n = max(1, int(round(travel / (v * dt))))
    t = dt * np.arange(n + 1)
    x = v * t
    dofs, N = model.rail_interpolation(x)

    def force(j):
        f = np.zeros(model.n_dof)
        f[dofs[j]] = -P * N[j]
        return f

    f_prev = force(0)
    y = spla.spsolve(model.K.tocsc(), f_prev)  # static equilibrium at t = 0 …
    vel = np.zeros_like(y)  # … at rest
    acc = np.zeros_like(y)
    under = np.empty(n + 1)
    under[0] = N[0] @ y[dofs[0]]
    for j in range(1, n + 1):
        f = force(j)
        y, vel, acc = integrator.step(y, vel, acc, f, f_prev)
        f_prev = f
        under[j] = N[j] @ y[dofs[j]]
    for a in (t, x, under, y):
        a.setflags(write=False)
    return MovingLoadResponse(t=t, load_position=x, under_load=under, final=y, model=model)
