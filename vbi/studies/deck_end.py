"""The deck end: the wheel steps from the deflected deck onto rigid ground.

Off the deck the wheel rides on rigid ground (model specification, "Bridge"), so at the
end of a span the rail the wheel follows has a kink: it rises with the deck's end slope
θ (rad, the deflected deck climbs back to the support) and continues flat. The contact
point's vertical velocity drops by ``Δv = v θ`` in an instant, and the wheel, of mass
``m_w`` on the contact spring ``k``, answers like a single-degree-of-freedom oscillator
given a velocity step: the contact force falls by up to

    ΔF ≈ Δv √(k m_w),   a quarter period ``π/(2 ω_c)`` after the kink, ω_c = √(k/m_w),

i.e. ``v π/(2 ω_c)`` metres past the end (the suspension above the wheel is far softer
than the contact spring). This unloading is in the mean, the smooth-deck response, and
the same at every support of a chain of simple spans; a rail continuous over the
abutment rounds the kink off, which this model (rigid ground, no track) does not:
``vbi.studies.track.deck_end_comparison`` runs the same crossing with a track.

:func:`deck_end_study` runs the smooth-deck crossing and returns the mean unloading of
each axle against its position relative to the bridge end, with the estimate above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..solvers.coupled import simulate
from ..solvers.problem import Problem

__all__ = ["DeckEndStudy", "deck_end_study"]


@dataclass(frozen=True)
class DeckEndStudy:
    """The mean wheel unloading around the bridge end (see the module docstring).

    Parameters
    ----------
    distance : (n + 1, n_axles) ndarray, m
        Position of each axle relative to the bridge end, ``x_i − L`` (positive: past it).
    unloading : (n + 1, n_axles) ndarray
        Mean (smooth-deck) wheel unloading ratio −F_i/G_i of each axle.
    end_slope : (n_axles,) ndarray, rad
        The deck's slope at its end when each axle leaves (upward positive).
    estimate : (n_axles,) ndarray
        ``v θ √(k m_w) / G_i``, the single-oscillator estimate of the unloading peak.
    estimate_distance : (n_axles,) ndarray, m
        ``v π / (2 ω_c)``: where that peak falls past the end.
    speed : float
        m/s.
    bridge_length : float
        L, m.
    """

    distance: np.ndarray
    unloading: np.ndarray
    end_slope: np.ndarray
    estimate: np.ndarray
    estimate_distance: np.ndarray
    speed: float
    bridge_length: float

    def peak_after_end(self, axle: int = 0, within: float = 2.0) -> tuple[float, float]:
        """``(unloading, distance past the end in m)`` of the largest mean unloading of
        ``axle`` (0 leads) within ``within`` metres past the bridge end.

        Parameters
        ----------
        axle : int
            Axle index, 0 leads.
        within : float
            m past the end searched.

        Returns
        -------
        (float, float)
            The unloading and its distance past the end, m.
        """
        d, u = self.distance[:, axle], self.unloading[:, axle]
        near = (d >= 0) & (d <= within)
        if not near.any():
            raise ValueError(f"axle {axle} is never within {within:g} m past the end: extend the run")
        i = int(np.argmax(np.where(near, u, -np.inf)))
        return float(u[i]), float(d[i])

    def peak_on_deck(self, axle: int = 0, margin: float = 2.0) -> float:
        """Largest mean unloading of ``axle`` while it is on the deck, ``margin`` m clear of
        the bridge's ends.

        Parameters
        ----------
        axle : int
            Axle index, 0 leads.
        margin : float
            m kept clear of each end.

        Returns
        -------
        float
        """
        d, u = self.distance[:, axle], self.unloading[:, axle]
        on = (d < -margin) & (d > -self.bridge_length + margin)
        return float(u[on].max())


def deck_end_study(problem: Problem, slope_step: float = 0.01,
                   extra_time: float | None = None) -> DeckEndStudy:
    """Smooth-deck crossing of ``problem``, run on until every axle is past the end.

    Parameters
    ----------
    problem : Problem
        A vehicle with wheels (not moving loads); its duration is extended by
        ``extra_time`` so that the last axle too is seen past the end.
    slope_step : float
        m; the end slope is ``−w(L − slope_step)/slope_step`` (w(L) = 0).
    extra_time : float, optional
        s added to the run; default the time to travel 3 m.

    Returns
    -------
    DeckEndStudy
    """
    if problem.moving_loads:
        raise ValueError("problem: moving loads have no wheels to unload")
    L = problem.bridge.length
    extra = 3.0 / problem.speed if extra_time is None else float(extra_time)
    run = problem.replace(duration=problem.duration + extra)
    x_slope = L - float(slope_step)
    res = simulate(run, None, solver="direct", outputs=["wheel_unloading", f"bridge@{x_slope:.6f}"])
    distance = run.axle_positions - L
    w = res[f"bridge@{x_slope:.6f}"]
    leave = [int(np.searchsorted(distance[:, a], 0.0)) - 1 for a in range(run.vehicle.n_axles)]
    slope = np.array([-w[j] / slope_step for j in leave])
    wheel_mass = np.array([run.vehicle.M[i, i] for i in run.vehicle.wheel_dofs])
    k = run.axle_stiffness
    estimate = run.speed * slope * np.sqrt(k * wheel_mass) / run.vehicle.axle_loads
    where = run.speed * np.pi / (2 * np.sqrt(k / wheel_mass))
    return DeckEndStudy(distance, np.asarray(res["wheel_unloading"]), slope, estimate, where, run.speed,
                        float(L))
