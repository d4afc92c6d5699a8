"""The track comparison: the same crossing with and without the track between wheel and deck.

Without a track (the paper's model) the wheel's contact spring acts on the deck itself,
and off the deck on rigid ground. With a :class:`vbi.Track` the wheel rolls on a rail,
continuous from the embankment over the deck, on pads, sleepers and ballast; on a
ballasted deck the ballast moves with the deck. Three things change, and this study puts
a number on each:

* **the track adds mass to the deck** (rail, sleepers and, on a ballasted deck, the
  ballast; ``m_t = m_r + (m_S + m_BA)/l`` per metre): below the track's own resonances
  (above 100 Hz) the track moves with the deck, so the first bridge frequency drops to
  about ``f₁ √(μ/(μ + m_t))`` (:attr:`TrackComparison.first_frequency`, from the coupled
  structure's eigenvalue, against :attr:`TrackComparison.mass_estimate`);
* **the track spreads the load** over several sleepers and puts its own flexibility
  (rail bending, pads, ballast) in series with the contact spring: the wheel–rail
  contact force answers the irregularity differently, and the discrete sleepers excite
  the wheel at ``v/l`` even on a smooth rail (a parametric excitation the paper's model
  does not have);
* **the rail bridges the abutment step**: without a track the wheel follows the deck's
  end slope and then flat ground, a kink that unloads the wheel past the end
  (:func:`vbi.studies.deck_end_study`); the continuous rail rounds the kink off over a
  few sleeper bays (:func:`deck_end_comparison`).

:func:`track_comparison` runs marching ETDM (``vbi.etdm(..., variant="marching")``) for
the mean and the standard deviation of the deck acceleration, the contact force and the
wheel unloading, with the static start (the coupled static equilibrium: no start-up
transient, so a short approach suffices). :func:`receptance_study` gathers the point
receptance of tracks (on the embankment and on a rigid deck, above a sleeper and at
mid-bay) with their pinned–pinned and cut-on frequencies.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .._lazy import LazyModule
from .._validation import finite_array, nonnegative, positive
from ..solvers.outputs import parse_outputs
from ..solvers.problem import Problem
from ..stochastic.explicit import etdm
from ..track.registry import as_spectrum
from ..track.structure import Track
from .deck_end import DeckEndStudy, deck_end_study

spla = LazyModule("scipy.sparse.linalg")  # imported on first use: import vbi stays light

__all__ = ["CASES", "ReceptanceStudy", "receptance_study", "TrackComparison", "track_comparison",
           "DeckEndComparison", "deck_end_comparison", "track_mass_per_length",
           "first_structure_frequency"]

#: the two cases of every comparison, in this order
CASES = ("without track", "with track")


def track_mass_per_length(track: Track) -> float:
    """Mass of the track that rides on a deck, kg/m: ``m_r + (m_S + m_d)/l``.

    ``m_r`` the rail's mass per metre, ``m_S`` a sleeper's, ``m_d`` the mass that rides
    with the deck per sleeper (the ballast on a ballasted deck, none on a ballastless
    one), ``l`` the sleeper spacing.

    Parameters
    ----------
    track : vbi.Track

    Returns
    -------
    float
        kg/m.

    Raises
    ------
    TypeError
        When ``track`` is not a :class:`vbi.Track`.
    """
    _check_track(track)
    return float(track.rail_mass_per_length
                 + (track.sleeper_mass + track.deck_mass_per_sleeper) / track.sleeper_spacing)


def _check_track(track) -> Track:
    if not isinstance(track, Track):
        raise TypeError(f"track must be a vbi.Track (e.g. vbi.Track.ballasted()), got {type(track).__name__}")
    return track


# ---------------------------------------------------------------------------- receptance
@dataclass(frozen=True)
class ReceptanceStudy:
    """Point receptances of tracks (see :func:`receptance_study`).

    Parameters
    ----------
    frequency : (m,) ndarray, Hz
    receptance : dict (label, on, at) → (m,) complex ndarray, m/N
        ``on`` in ("ground", "deck"), ``at`` in ("sleeper", "midspan").
    pinned_pinned_frequency : dict label → float, Hz
        The exact ``(π/2l²) √(EI/m)`` of each track.
    bay_frequencies : dict (label, on) → ndarray, Hz
        The cut-on frequencies of one bay's lumped chain.
    static_stiffness : dict (label, on) → float, N/m
        ``1 / abs(receptance)`` at the lowest frequency, above a sleeper.
    """

    frequency: np.ndarray
    receptance: dict
    pinned_pinned_frequency: dict
    bay_frequencies: dict
    static_stiffness: dict


def receptance_study(tracks: Mapping[str, Track], frequencies) -> ReceptanceStudy:
    """Receptance of each track on the embankment and on a rigid deck, above a sleeper and
    at mid-bay (:meth:`vbi.Track.receptance`), with the frequencies that explain its peaks.

    Parameters
    ----------
    tracks : mapping label → vbi.Track
        At least one.
    frequencies : (m,) array_like
        Hz, finite, > 0 and increasing.

    Returns
    -------
    ReceptanceStudy

    Raises
    ------
    TypeError
        When a value of ``tracks`` is not a :class:`vbi.Track`.
    ValueError
        When ``tracks`` is empty or ``frequencies`` is not positive and increasing.
    """
    tracks = dict(tracks)
    if not tracks:
        raise ValueError("tracks must name at least one vbi.Track")
    for track in tracks.values():
        _check_track(track)
    f = finite_array("frequencies", frequencies, ndim=1)
    if f.size < 2 or f[0] <= 0 or np.any(np.diff(f) <= 0):
        raise ValueError("frequencies must be at least two values in Hz, > 0 and increasing")
    out, pp, bays, static = {}, {}, {}, {}
    for label, track in tracks.items():
        pp[label] = track.pinned_pinned_frequency
        for on in ("ground", "deck"):
            bays[label, on] = track.bay_frequencies(on)
            for at in ("sleeper", "midspan"):
                out[label, on, at] = track.receptance(f, at=at, on=on)
            static[label, on] = float(1.0 / np.abs(track.receptance([f[0]], at="sleeper", on=on)[0]))
    return ReceptanceStudy(f.copy(), out, pp, bays, static)


# ---------------------------------------------------------------------------- random crossings
@dataclass(frozen=True)
class TrackComparison:
    """A crossing with and without a track, by marching ETDM (see :func:`track_comparison`).

    Parameters
    ----------
    problems : dict case → Problem
        The two problems, keys :data:`CASES`.
    stats : dict case → Statistics
        Mean and std of ``deck_output`` (m), ``deck_output + "_acc"`` (m/s²),
        ``"contact_force"`` and ``"wheel_unloading"`` (per axle).
    deck_output : str
        The deck point compared.
    k_sigma : float
        The "mean + k std" of the summary.
    first_frequency : dict case → float, Hz
        The lowest natural frequency of the structure under the wheels: the bridge's
        first mode without a track; with one, the coupled track–bridge structure's.
    mass_estimate : float, Hz
        ``f₁ √(μ/(μ + m_t))``: the first frequency with the track's mass riding on the
        deck (``μ`` the deck's mass per metre, ``m_t`` :func:`track_mass_per_length`);
        NaN when the bridge has no uniform ``mass_per_length`` (a modal bridge).
    """

    problems: dict = field(repr=False)
    stats: dict = field(repr=False)
    deck_output: str
    k_sigma: float
    first_frequency: dict
    mass_estimate: float

    @property
    def acceleration_output(self) -> str:
        """The name of the deck acceleration output."""
        return self.deck_output + "_acc"

    def position(self, case: str) -> np.ndarray:
        """``(n + 1, n_axles)`` axle positions of ``case`` (m from the bridge entrance).

        Parameters
        ----------
        case : str
            One of :data:`CASES`.

        Returns
        -------
        ndarray
            m.
        """
        return self.problems[_case(case)].axle_positions

    def unloading_peak(self, case: str) -> tuple[float, int, float]:
        """The largest ``mean + k std`` of the wheel unloading −F/G of ``case``.

        Parameters
        ----------
        case : str
            One of :data:`CASES`.

        Returns
        -------
        (float, int, float)
            The value, the axle (0 leads) and that axle's position then, m from the
            bridge entrance.
        """
        s = self.stats[_case(case)]
        upper = s.mean["wheel_unloading"] + self.k_sigma * s.std["wheel_unloading"]
        j, a = np.unravel_index(int(np.argmax(upper)), upper.shape)
        return float(upper[j, a]), int(a), float(self.position(case)[j, a])

    def summary(self) -> dict:
        """The key numbers of each case, SI units.

        Returns
        -------
        dict case → dict
            ``deck_acceleration_mean`` (max abs of the mean, m/s²), ``deck_acceleration_std``
            (peak std, m/s²), ``deck_acceleration_max`` (max of abs(mean) + k std, m/s²),
            ``contact_force_std`` (peak std over axles, N), ``unloading_max`` (max of
            mean + k std of −F/G), ``unloading_axle`` (0 leads), ``unloading_position``
            (m from the bridge entrance), ``first_frequency`` (Hz).
        """
        out = {}
        acc = self.acceleration_output
        for case in CASES:
            s = self.stats[case]
            peak, axle, where = self.unloading_peak(case)
            out[case] = {
                "deck_acceleration_mean": float(np.max(np.abs(s.mean[acc]))),
                "deck_acceleration_std": float(np.max(s.std[acc])),
                "deck_acceleration_max": float(np.max(np.abs(s.mean[acc]) + self.k_sigma * s.std[acc])),
                "contact_force_std": float(np.max(s.std["contact_force"])),
                "unloading_max": peak, "unloading_axle": axle, "unloading_position": where,
                "first_frequency": self.first_frequency[case]}
        return out


def _case(case: str) -> str:
    if case not in CASES:
        raise ValueError(f"case must be one of {CASES}, got {case!r}")
    return case


def first_structure_frequency(problem: Problem) -> float:
    """The lowest undamped natural frequency of the structure under the wheels, Hz.

    Without a track the bridge's first kept mode; with one the lowest eigenvalue of the
    coupled track–bridge structure ``K_s z = ω² M_s z`` (shift-invert about 0; the track's
    own modes lie above 50 Hz, far from a bridge's first).

    Parameters
    ----------
    problem : Problem

    Returns
    -------
    float
        Hz.
    """
    if problem.track is None:
        omega, _ = problem.modal
        return float(omega[0] / (2 * np.pi))
    s = problem.track_structure
    lam = spla.eigsh(s.K.tocsc(), k=1, M=s.M.tocsc(), sigma=0.0, which="LM", return_eigenvectors=False)
    return float(np.sqrt(lam[0]) / (2 * np.pi))


def track_comparison(problem: Problem, track: Track, spectrum, deck_output: str = "bridge_midspan",
                     k_sigma: float = 3.0, compression_rtol: float | None = 1e-4,
                     workers: int | None = None) -> TrackComparison:
    """Marching ETDM of ``problem`` without its track and with ``track``, both from the
    static start (see the module notes).

    Parameters
    ----------
    problem : Problem
        A vehicle (not moving loads) at constant speed; its own ``track`` is ignored
        (the comparison sets it to None and to ``track``).
    track : vbi.Track
        The track of the second case.
    spectrum : vbi.Spectrum or str
        The irregularity (e.g. ``vbi.German("low", wavelengths=(1.0, 120.0))``).
    deck_output : str
        The deck point compared (``"bridge_midspan"``, ``"bridge@X"``, ``"span2_midspan"``).
    k_sigma : float
        k of "mean + k std", >= 0.
    compression_rtol : float or None
        Of :func:`vbi.etdm` (the compressed quadrature factor; None: the full factor).
        Measured with the default 1e-4 against the full factor: one coach over a 32 m
        span, the std within 1.2e-4 of its peak (100 m approach) and 1e-3 (20 m), at
        0.43 and 0.37 of the columns; but a quarter car over a 12 m span (a 3 m
        approach) 5.5e-2 for the contact force: check it on a new problem, or pass None.
    workers : int, optional
        Threads of marching ETDM (default the usable cores); results do not depend on it.

    Returns
    -------
    TrackComparison

    Raises
    ------
    TypeError
        When ``track`` is not a :class:`vbi.Track` or ``problem`` not a Problem.
    ValueError
        When ``problem`` has moving loads, ``k_sigma`` is negative, ``compression_rtol``
        is not positive, or an output is unknown.
    """
    if not isinstance(problem, Problem):
        raise TypeError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    _check_track(track)
    k_sigma = nonnegative("k_sigma", k_sigma)
    if problem.moving_loads:
        raise ValueError("problem: moving loads have no wheels (no contact force, no unloading)")
    if compression_rtol is not None:
        compression_rtol = positive("compression_rtol", compression_rtol)
    problems = {CASES[0]: problem.replace(track=None, start="static"),
                CASES[1]: problem.replace(track=track, start="static")}
    outputs = [deck_output, deck_output + "_acc", "contact_force", "wheel_unloading"]
    spectrum = as_spectrum(spectrum)
    for p in problems.values():  # every output checked before any run starts
        parse_outputs(p, outputs)
    mu = _deck_mass_per_length(problem)
    stats = {case: etdm(p, spectrum, outputs=outputs, variant="marching",
                        compression_rtol=compression_rtol, workers=workers)
             for case, p in problems.items()}
    f1 = {case: first_structure_frequency(p) for case, p in problems.items()}
    estimate = f1[CASES[0]] * np.sqrt(mu / (mu + track_mass_per_length(track)))
    return TrackComparison(problems, stats, deck_output, k_sigma, f1, float(estimate))


def _deck_mass_per_length(problem: Problem) -> float:
    """The deck's mass per metre, kg/m; NaN when the bridge has none or it varies."""
    mu = getattr(problem.bridge, "mass_per_length", None)
    if mu is None:
        return float("nan")
    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    return float(mu[0]) if np.all(mu == mu[0]) else float("nan")


# ---------------------------------------------------------------------------- deck end
@dataclass(frozen=True)
class DeckEndComparison:
    """The mean wheel unloading around the bridge end with and without a continuous rail
    (see :func:`deck_end_comparison`).

    Parameters
    ----------
    studies : dict case → DeckEndStudy
        Keys :data:`CASES`; the estimate of the step onto rigid ground (``estimate``,
        ``estimate_distance``) is that of the case without a track in both.
    """

    studies: dict

    def peak_near_end(self, case: str, axle: int = 0, within: float = 2.0) -> tuple[float, float]:
        """``(unloading, m past the end)`` of the largest mean unloading of ``axle``
        within ``within`` m past the bridge end.

        Parameters
        ----------
        case : str
            One of :data:`CASES`.
        axle : int
            0 leads.
        within : float
            m past the end searched, > 0.

        Returns
        -------
        (float, float)
        """
        return self.studies[_case(case)].peak_after_end(axle, within=positive("within", within, "m"))

    def level_on_deck(self, case: str, axle: int = 0, margin: float = 2.0) -> float:
        """The largest mean unloading of ``axle`` on the deck, ``margin`` m clear of its
        ends (the deck's and the vehicle's vibration, and with a track the sleepers
        passing under the wheel): what the peak near the end is compared with.

        Parameters
        ----------
        case : str
            One of :data:`CASES`.
        axle : int
            0 leads.
        margin : float
            m, >= 0.

        Returns
        -------
        float
        """
        return self.studies[_case(case)].peak_on_deck(axle, margin=nonnegative("margin", margin, "m"))

    def summary(self, within: float = 2.0, margin: float = 2.0) -> dict:
        """Per case and axle: the peak near the end, where, and the level on the deck.

        Parameters
        ----------
        within : float
            m past the end searched for the peak.
        margin : float
            m kept clear of the deck's ends for the level on the deck.

        Returns
        -------
        dict case → list of dict
            One dict per axle: ``peak``, ``distance`` (m past the end), ``on_deck``.
        """
        out = {}
        for case in CASES:
            rows = []
            for a in range(self.studies[case].unloading.shape[1]):
                peak, where = self.peak_near_end(case, a, within)
                rows.append({"peak": peak, "distance": where, "on_deck": self.level_on_deck(case, a, margin)})
            out[case] = rows
        return out


def deck_end_comparison(problem: Problem, track: Track, slope_step: float = 0.01,
                        extra_time: float | None = None) -> DeckEndComparison:
    """:func:`vbi.studies.deck_end_study` of ``problem`` without a track and with
    ``track`` (static start): the smooth-deck wheel unloading around the bridge end.

    Parameters
    ----------
    problem : Problem
        A vehicle with wheels; its own ``track`` is ignored. Its Δt must resolve the
        wheel on its contact spring (about 170 Hz for a coach on 2e9 N/m: Δt ≈ 0.25 ms).
    track : vbi.Track
    slope_step : float
        m, of the deck's end slope (see :func:`vbi.studies.deck_end_study`), > 0.
    extra_time : float, optional
        s added to the run (default the time to travel 3 m), >= 0.

    Returns
    -------
    DeckEndComparison

    Raises
    ------
    TypeError
        When ``track`` is not a :class:`vbi.Track` or ``problem`` not a Problem.
    ValueError
        For moving loads, ``slope_step <= 0`` or ``extra_time < 0``.
    """
    if not isinstance(problem, Problem):
        raise TypeError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    _check_track(track)
    slope_step = positive("slope_step", slope_step, "m")
    if extra_time is not None:
        extra_time = nonnegative("extra_time", extra_time, "s")
    if problem.moving_loads:
        raise ValueError("problem: moving loads have no wheels to unload")
    without = deck_end_study(problem.replace(track=None), slope_step, extra_time)
    with_track = deck_end_study(problem.replace(track=track, start="static"), slope_step, extra_time)
    # the estimate of the step onto rigid ground is the no-track model's: keep it in both
    with_track = DeckEndStudy(with_track.distance, with_track.unloading, without.end_slope, without.estimate,
                              without.estimate_distance, with_track.speed, with_track.bridge_length)
    return DeckEndComparison({CASES[0]: without, CASES[1]: with_track})
