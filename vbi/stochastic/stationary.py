"""Stationary response of the discrete vehicle on rigid track, in the frequency domain.

On the approach (rigid track, model specification "Start") the vehicle runs on its
contact springs over the irregularity: the discrete system that every vbi method steps
is the vehicle integrator on ``(M, C, K + k L_v L_vᵀ)`` loaded by ``k L_v r_j`` (the
direct and the iterative solver reduce to it when the bridge is rigid), with the contact
force ``F_j = k (r_j − L_vᵀ y_j)``.

One step of any of vbi's schemes is ``X_j = T X_{j−1} + Q1 f_{j−1} + Q2 f_j`` with
``X = [y; ẏ; ÿ]`` (:func:`vbi.solvers.amplification_matrices`). A harmonic component
``e^{iΩx}`` of the irregularity reaches axle a as ``e^{iΩ(v t_j − d_a)}`` (up to a common
phase), i.e. the sampled input ``e^{iθj}`` with ``θ = Ω v Δt``; the steady response is
``X̂ = (zI − T)⁻¹ (Q1 + z Q2) k L_v ê``, ``z = e^{iθ}``, ``ê_a = e^{−iΩ d_a}``. For
average-acceleration Newmark this is the continuous transfer function at the bilinear
transform ``s = (2/Δt)(z − 1)/(z + 1)``; for generalised-α it is the scheme's own.
The stationary variance of an output with transfer ``H(Ω)`` is

.. math:: σ² = \\int_{band} G(Ω)\\, |H(Ω)|^2 \\, dΩ

with G the one-sided PSD (m²/(rad/m)). Sampling at Δt folds the band's content above
the Nyquist frequency back, exactly as the time-stepping does — which is why the
contact forces of an unresolved Δt differ from the continuous system's.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .._deprecation import legacy_call
from .._progress import progress_bar, show_progress
from ..solvers.integrators import amplification_matrices
from ..solvers.outputs import parse_outputs
from ..solvers.problem import Problem
from ..track.registry import as_spectrum

__all__ = ["stationary_std", "one_sided_psd", "band_of"]


def one_sided_psd(spectrum, omega) -> np.ndarray:
    """One-sided PSD G(Ω) of a spectrum, m²/(rad/m), zero outside its band."""
    if hasattr(spectrum, "one_sided_psd"):
        return np.asarray(spectrum.one_sided_psd(omega))
    omega = np.asarray(omega, dtype=float)  # Eq. 56 is two-sided on |Ω| ≤ Ω_max
    return np.where(np.abs(omega) <= spectrum.omega_max, 2.0 * spectrum.psd(omega), 0.0)


def band_of(spectrum) -> tuple[float, float]:
    """(Ω_min, Ω_max) of a spectrum's band, rad/m."""
    band = getattr(spectrum, "band", None)
    return (float(band[0]), float(band[1])) if band is not None else (0.0, float(spectrum.omega_max))


@legacy_call(positional=("outputs", "epsrel"), renamed={"spectrum": "irregularity"}, name="stationary_std")
def stationary_std(problem: Problem, irregularity, *, outputs: Iterable[str],
                   epsrel: float = 1e-9, progress: bool | None = None) -> dict[str, np.ndarray]:
    """Stationary standard deviation of vehicle outputs on rigid track (module docstring).

    Parameters
    ----------
    problem : Problem
        Its vehicle, contact stiffness, speed, Δt and integration scheme are used.
    irregularity : Spectrum
        The irregularity spectrum: a vbi spectrum or a spectrum name
        (:func:`vbi.track.as_spectrum`). Before this release ``spectrum=``,
        still accepted with a DeprecationWarning.
    outputs : iterable of str
        Vehicle DOFs or aliases (with ``_vel``/``_acc``), ``"contact_force"``,
        ``"wheel_unloading"``; bridge outputs have no meaning on rigid track.
    epsrel : float
        Relative accuracy of the adaptive quadrature over the band (its nodes are
        refined around every pole of the discrete transfer function).
    progress : bool, optional
        A progress bar over the segments of the band between the poles (``tqdm.auto``),
        each integrated adaptively; default on in a terminal or a Jupyter kernel.

    Returns
    -------
    dict name → float array: ``()`` for DOF outputs, ``(n_axles,)`` for contact outputs.

    Raises
    ------
    TypeError
        An unknown keyword (naming the nearest valid one).
    ValueError
        Bridge outputs, moving loads or a nonlinear problem.
    NotImplementedError
        With a track: over discrete sleepers the response is cyclostationary (period l/v),
        not stationary (the message says what to use instead); with ``contact="rigid"``.
    """
    spectrum = as_spectrum(irregularity)
    show_progress(progress)  # checks the value before any work
    if problem.track is not None:
        raise NotImplementedError(
            "vbi.stationary_std with a track: the rail rests on discrete sleepers, so the wheel–rail "
            "receptance is periodic in x with the sleeper spacing l, the system the wheels see is "
            "periodically time-varying (period l/v) and the response to a stationary irregularity is "
            "cyclostationary, not stationary: there is no one stationary std. vbi.etdm (dense or marching) "
            "over a long approach gives the std at every instant, its variation over a sleeper bay included")
    if problem.contact == "rigid":
        raise NotImplementedError(
            "vbi.stationary_std with contact='rigid' is not supported: its frequency-domain system is "
            "the vehicle on contact springs; give contact='linear' with a stiff contact_stiffness, or use "
            "vbi.etdm over a long approach")
    specs = parse_outputs(problem, outputs)
    for s in specs:
        if s.kind == "bridge":
            raise ValueError(f"output {s.name!r}: stationary_std is for the vehicle on rigid "
                             f"track; bridge outputs are not stationary")
    if problem.moving_loads:
        raise ValueError("stationary_std needs a vehicle with dynamics, not vbi.MovingLoads")
    if not problem.uniform_motion:
        raise ValueError("stationary_std is the stationary response of one vehicle at constant speed; "
                         "this problem has several vehicles or an acceleration")
    if problem.is_nonlinear:
        raise ValueError("stationary_std is the frequency-domain response of a linear vehicle; "
                         "this problem has Bouc-Wen elements or a nonlinear contact")
    vehicle, k = problem.vehicle, problem.axle_stiffness
    n = vehicle.n_dof
    L = vehicle.L
    T, Q1, Q2 = amplification_matrices(problem.integrator(vehicle.M, vehicle.C, vehicle.K + (L * k) @ L.T))
    h = problem.speed * problem.dt  # m travelled per step
    d = vehicle.axle_offsets
    identity = np.eye(3 * n)

    def squared_gains(omega: float) -> np.ndarray:
        z = np.exp(1j * omega * h)
        e = np.exp(-1j * omega * d)
        X = np.linalg.solve(z * identity - T, (Q1 + z * Q2) @ (L @ (k * e)))
        values = []
        for s in specs:
            if s.kind == "vehicle":
                values.append([X[s.order * n + s.index]])
            else:
                F = k * (e - L.T @ X[:n])
                values.append(F if s.kind == "contact" else -F / vehicle.axle_loads)
        gains = np.abs(np.concatenate(values)) ** 2
        return float(one_sided_psd(spectrum, omega)) * gains

    lo, hi = band_of(spectrum)
    # refine around the discrete poles: angle θ of each eigenvalue of T → Ω = θ / (v Δt)
    poles = np.abs(np.angle(np.linalg.eigvals(T))) / h
    points = np.unique(poles[(poles > lo) & (poles < hi)])
    edges = np.concatenate([[lo], points, [hi]])
    from scipy.integrate import quad_vec  # scipy.integrate loads when first needed

    total = 0.0
    desc = f"stationary_std, {len(edges) - 1} segments of the band (epsrel {epsrel:g})"
    with progress_bar(len(edges) - 1, desc, progress, unit="segment") as bar:
        for a, b in zip(edges[:-1], edges[1:]):
            value, _ = quad_vec(squared_gains, a, b, epsrel=epsrel, epsabs=0.0, limit=2000)
            total = total + value
            bar.update(1)
    out, i = {}, 0
    for s in specs:
        width = 1 if s.kind == "vehicle" else vehicle.n_axles
        sd = np.sqrt(total[i:i + width])
        out[s.name] = sd[0] if s.kind == "vehicle" else sd
        i += width
    return out
