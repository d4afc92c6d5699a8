"""Drive-by monitoring: what a vehicle's axle feels of the bridge, against the roughness noise.

A two-axle road vehicle crosses a span slowly (Yang's drive-by setting: the bridge's
frequency appears in the vehicle's response). The response is two parts:

* the **mean**, the response to the vehicle's own weight on the smooth deck: it carries
  the bridge's frequency f₁ (and moves with it when the beam is damaged);
* the **random part** from the road roughness (ISO 8608), zero-mean with the standard
  deviation σ(t) that ETDM gives exactly (checked here against Monte Carlo).

How much of the bridge stands above the roughness noise is then a ratio of two known
quantities: the RMS of the mean acceleration over the crossing of the span against the
RMS of σ(t) over the same time (:attr:`DriveByStudy.signal_to_noise`), and how much of the
damage does, the RMS of the difference of the two means against the same noise
(:attr:`DriveByStudy.damage_to_noise`). The spectra of the means (intact, damaged) show the
frequency shift; Monte Carlo samples give the noise's own spectrum beside them.

The response used is the front axle's vertical acceleration. (Yang's contact-point response
would need the tyre force's second derivative, which the solvers do not output; the axle
carries the same bridge frequency, filtered by the tyre.)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._deprecation import legacy_call
from .._validation import choice, integer_at_least, positive
from ..bridges import Beam, StiffnessLoss
from ..solvers.problem import Problem
from ..stochastic.explicit import etdm
from ..stochastic.montecarlo import monte_carlo, seed_root
from ..track.standard import ISO8608
from ..vehicles.road import half_car, two_axle_truck, tyre_stiffness

__all__ = ["DriveByStudy", "drive_by_study", "DRIVE_BY_OUTPUT"]

#: The response of the study: the front axle's vertical acceleration (m/s²).
DRIVE_BY_OUTPUT = "z_uf_acc"


@dataclass(frozen=True)
class DriveByStudy:
    """What :func:`drive_by_study` returns.

    Parameters
    ----------
    t : (n + 1,) ndarray, s
    position : (n + 1,) ndarray, m
        Front-axle position x₁(t).
    on_span : (n + 1,) bool ndarray
        Instants with the front axle on the span.
    frequencies : dict label → (3,) ndarray, Hz
        The three lowest bridge frequencies, ``"intact"`` and ``"damaged"``.
    stats : dict label → Statistics
        ETDM (mean and std of :data:`DRIVE_BY_OUTPUT`).
    monte_carlo : dict label → Statistics
        Monte Carlo of the same, with its samples.
    spectrum_frequency : (m,) ndarray, Hz
    mean_spectrum, noise_spectrum : dict label → (m,) ndarray, m/s²
        One-sided amplitude spectra, over the crossing of the span, of the mean and of the
        random part (the RMS over the Monte Carlo samples of abs(FFT(sample − mean))).
    signal_to_noise, damage_to_noise : dict label → float, float
        RMS(mean)/RMS(σ) on the span per bridge; RMS(mean_damaged − mean_intact)/RMS(σ_intact).
    """

    t: np.ndarray
    position: np.ndarray
    on_span: np.ndarray
    frequencies: dict
    stats: dict
    monte_carlo: dict = field(repr=False)
    spectrum_frequency: np.ndarray = field(repr=False)
    mean_spectrum: dict = field(repr=False)
    noise_spectrum: dict = field(repr=False)
    signal_to_noise: dict
    damage_to_noise: float


@legacy_call(renamed={"seed": "rng"}, name="drive_by_study")
def drive_by_study(vehicle: str = "two_axle_truck", speed: float = 2.0, roughness: str = "A",
                   span: float = 20.0,
                   EI: float = 3.0e9, mass_per_length: float = 5.0e3, damping: float = 0.02,
                   severity: float = 0.3, damage_position: float = 10.0, damage_length: float = 2.0,
                   n_elements: int = 20, dt: float = 0.005, approach: float = 10.0, taper: float = 5.0,
                   n_samples: int = 100, rng=0) -> DriveByStudy:
    """A two-axle road vehicle over an intact and a damaged span, on ISO 8608 roughness.

    Parameters
    ----------
    vehicle : {"two_axle_truck", "half_car"}
        :func:`vbi.two_axle_truck` or :func:`vbi.half_car`, with their published tyres.
    speed : float
        m/s, a drive-by speed (slow: the bridge's frequency dominates the axle's response).
    roughness : str
        ISO 8608 road class, "A" … "H".
    span, EI, mass_per_length, damping : float
        The simply supported span: m, N·m², kg/m, damping ratio (Rayleigh on modes 1 and 2).
    severity, damage_position, damage_length : float
        The damage, a stiffness loss (:class:`vbi.StiffnessLoss`): fraction, m, m.
    n_elements : int
        Beam elements.
    dt : float
        Time step, s.
    approach, taper : float
        m of road before the bridge, and over which the roughness ramps in (a clean start).
    n_samples : int
        Monte Carlo samples per bridge (the check of ETDM, and the noise spectrum).
    rng : int, numpy.random.SeedSequence or numpy.random.Generator
        Monte Carlo seed.

    Returns
    -------
    DriveByStudy
    """
    positive("speed", speed, "m/s")
    integer_at_least("n_samples", n_samples, 2)
    choice("vehicle", vehicle, ("two_axle_truck", "half_car"))
    model = two_axle_truck() if vehicle == "two_axle_truck" else half_car()
    spectrum = ISO8608(roughness)
    bridges = {"intact": Beam(span, EI, mass_per_length, n_elements=n_elements, damping=damping),
               "damaged": Beam(span, StiffnessLoss(EI, severity, damage_position, damage_length),
                               mass_per_length, n_elements=n_elements, damping=damping)}
    problems = {k: Problem(model, b, speed, tyre_stiffness(vehicle), dt, approach=approach, taper=taper)
                for k, b in bridges.items()}
    outs = [DRIVE_BY_OUTPUT]
    stats = {k: etdm(p, spectrum, outputs=outs) for k, p in problems.items()}
    rng = seed_root(rng)  # one root for every run: the same samples, a Generator advanced once
    mc = {k: monte_carlo(p, spectrum, n_samples=n_samples, rng=rng, solver="direct", outputs=outs,
                         keep_samples=True, progress=False) for k, p in problems.items()}
    p = problems["intact"]
    position = p.axle_positions[:, 0]
    on = (position >= 0) & (position <= span)
    n_on = int(on.sum())
    freq = np.fft.rfftfreq(n_on, dt)
    window = np.hanning(n_on)
    scale = 2.0 / window.sum()

    def amplitude(y):
        return scale * np.abs(np.fft.rfft(window * y, axis=-1))

    mean_spec = {k: amplitude(s.mean[DRIVE_BY_OUTPUT][on]) for k, s in stats.items()}
    noise_spec = {}
    for k, m in mc.items():
        dev = m.samples[DRIVE_BY_OUTPUT][:, on] - stats[k].mean[DRIVE_BY_OUTPUT][on]
        noise_spec[k] = np.sqrt(np.mean(amplitude(dev) ** 2, axis=0))
    rms = lambda y: float(np.sqrt(np.mean(y**2)))  # noqa: E731
    snr = {k: rms(s.mean[DRIVE_BY_OUTPUT][on]) / rms(s.std[DRIVE_BY_OUTPUT][on]) for k, s in stats.items()}
    diff = stats["damaged"].mean[DRIVE_BY_OUTPUT][on] - stats["intact"].mean[DRIVE_BY_OUTPUT][on]
    return DriveByStudy(
        t=p.t, position=position, on_span=on,
        frequencies={k: np.asarray(b.frequencies[:3]) for k, b in bridges.items()},
        stats=stats, monte_carlo=mc, spectrum_frequency=freq, mean_spectrum=mean_spec,
        noise_spectrum=noise_spec, signal_to_noise=snr,
        damage_to_noise=rms(diff) / rms(stats["intact"].std[DRIVE_BY_OUTPUT][on]))

