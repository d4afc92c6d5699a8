"""The pseudo-excitation method (PEM, Lin Jiahao) on vbi's discrete coupled system.

For a zero-mean Gaussian irregularity with one-sided PSD G(Ω), the pseudo-excitation of
frequency Ω is the harmonic deck ``r̃(x) = √G(Ω) e^{iΩx}``. Marched through the coupled
system — the same discrete equations as every other vbi method, time-varying because the
contact points move — it gives the pseudo-response ``ỹ(t, Ω)``, and

.. math:: S_y(t, Ω) = |ỹ(t, Ω)|^2, \\qquad σ_y^2(t) = \\int_{band} S_y(t, Ω)\\, dΩ

the evolutionary PSD of output y and its variance (Lin et al., train–bridge random
vibration). The complex excitation is marched as its real and imaginary parts, cos and
sin columns, so ``|ỹ|² = ỹ_c² + ỹ_s²``; all frequencies go through
:func:`vbi.solvers.march` as one batch. The frequency integral is a midpoint rule over
``n_frequencies`` equal cells of the band: PEM equals ETDM for the same discretisation up
to this quadrature alone, and converges to it as ``n_frequencies`` grows (the error of a
midpoint rule, O(ΔΩ²) once ΔΩ resolves the path length, 2π/ΔΩ ≫ path).

With ``rtol`` PEM chooses the count itself: starting from :data:`RTOL_START_FREQUENCIES`
cells it divides every cell in three (the old midpoints stay nodes, so only the 2K new
frequencies are marched) until the Richardson estimate of the finer rule's error,
``|σ_K − σ_3K| / 8`` (the midpoint rule's error falls ninefold), is at most ``rtol``
times the peak std of every output; the estimate is ``info["error_estimate"]``.
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import numpy as np

from .._deprecation import legacy_call
from .._progress import format_bytes, progress_bar, show_progress
from .._validation import integer_at_least
from ..solvers.linear import march
from ..solvers.outputs import parse_outputs
from ..solvers.problem import Problem
from ..solvers.taps import OutputTaps
from ..track.registry import as_spectrum
from ..track.spectra import band_max
from .covariance import QuadratureColumns
from .marching import (
    FirstSample,
    MeanExcitation,
    chunk_memory,
    default_workers,
    history_arrays,
    march_columns,
    mean_rate_of,
)
from .stationary import band_of, one_sided_psd
from .statistics import Statistics

__all__ = ["pem", "RTOL_START_FREQUENCIES", "RTOL_MAX_FREQUENCIES"]

#: First midpoint count of ``pem(rtol=…)``; then 3×, 9×, … of it.
RTOL_START_FREQUENCIES = 128
#: ``pem(rtol=…)`` stops refining beyond this count (and says so in ``info``).
RTOL_MAX_FREQUENCIES = 3456


class _PairSquares:
    """Writes ``ỹ_c² + ỹ_s²`` of its frequencies into the shared PSD arrays (columns come
    in cos/sin pairs: frequency k is columns 2k, 2k + 1)."""

    def __init__(self, taps: OutputTaps, psd: dict[str, np.ndarray], columns: slice):
        self.taps, self.psd = taps, psd
        self.frequencies = slice(columns.start // 2, columns.stop // 2)

    def __call__(self, j, veh, bri, F):
        for name, value in self.taps(veh, bri, F).items():
            pair = value[0::2] ** 2 + value[1::2] ** 2  # (c, …)
            self.psd[name][j, ..., self.frequencies] = np.moveaxis(pair, 0, -1)


@legacy_call(positional=("outputs", "n_frequencies", "mean_profile", "chunk_size", "workers"), name="pem")
def pem(problem: Problem, irregularity=None, *, outputs: Iterable[str] | None = None,
        n_frequencies: int = 1024, mean_profile=None, chunk_size: int = 512,
        workers: int | None = None, progress: bool | None = None, rtol: float | None = None) -> Statistics:
    """Evolutionary PSD, mean and standard deviation of responses by PEM.

    Parameters
    ----------
    problem : Problem
        The crossing (linear: no Bouc–Wen elements, linear contact).
    irregularity : spectrum or str, optional
        Default Eq. 56 with the paper's parameters; a vbi spectrum or its name.
    outputs : iterable of str, optional
        Response names (:mod:`vbi.solvers.outputs`).
    n_frequencies : int
        Midpoint cells of the band, >= 2.
    mean_profile : callable, optional
        Deterministic mean irregularity (as in :func:`vbi.etdm`).
    chunk_size : int
        Frequencies marched together (memory grows linearly with it).
    workers : int, optional
        Threads marching chunks of frequencies at once (default: the usable cores).
    progress : bool, optional
        A progress bar over the frequencies (``tqdm.auto``), its description the memory
        of the evolutionary PSD and of the chunks in flight; default on in a terminal or
        a Jupyter kernel.
    rtol : float, optional
        In (0, 1): choose the frequency count (``n_frequencies`` is then ignored) by
        tripling it until the estimated error of every output's std is at most ``rtol``
        times its peak (see the module); ``info`` gives ``n_frequencies``,
        ``error_estimate`` (max over outputs of ``max_t abs(σ_K − σ_3K) / 8 / max_t σ_3K``) and
        ``converged``.

    Returns
    -------
    Statistics
        ``method="pem"``, ``mean``, ``std``, ``evolutionary_psd`` (one-sided, per Ω_k) and
        ``omega`` (Ω_k, rad/m).

    Raises
    ------
    TypeError
        An unknown keyword (naming the nearest valid one).
    ValueError
        A nonlinear problem; bad ``n_frequencies`` or ``chunk_size``.
    """
    start = time.perf_counter()
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    if problem.is_nonlinear:
        raise ValueError("pem needs a linear problem (the pseudo-excitation method superposes "
                         "harmonics); for Bouc-Wen suspensions or contact loss use "
                         "etdm(..., linearization='gaussian') or monte_carlo")
    irregularity = as_spectrum(irregularity)
    show_progress(progress)  # checks the value before any work
    n_frequencies = integer_at_least("n_frequencies", n_frequencies, 2)
    if rtol is not None and not (isinstance(rtol, (int, float)) and not isinstance(rtol, bool)
                                 and 0 < rtol < 1):
        raise ValueError(f"rtol must be a number in (0, 1), got {rtol!r}")
    chunk_size = integer_at_least("chunk_size", chunk_size, 1)
    specs = parse_outputs(problem, outputs)
    problem.check_resolution(band_max(irregularity), stacklevel=4)  # the user, past legacy_call
    lo, hi = band_of(irregularity)
    taps = OutputTaps(problem, specs)
    mean_run = FirstSample(taps, problem)
    na = problem.vehicle.n_axles
    mean_excitation = None if mean_profile is None else MeanExcitation(problem, mean_profile)
    mean_rate = mean_rate_of(problem, mean_excitation)
    if mean_excitation is None:
        zero = np.zeros((1, na))
        march(problem, lambda j: zero, 1, mean_run, gravity=True, rate=mean_rate)
    else:
        march(problem, lambda j: mean_excitation(j)[None, :], 1, mean_run, gravity=True, rate=mean_rate)
    info = {"band": (lo, hi)}
    if rtol is None:
        d_omega = (hi - lo) / n_frequencies
        omega = lo + d_omega * (np.arange(n_frequencies) + 0.5)
        H2 = _response_squares(problem, taps, omega, chunk_size, workers, progress)
    else:
        n_frequencies, d_omega, omega, H2, estimate, converged = _refine(
            problem, irregularity, taps, (lo, hi), rtol, chunk_size, workers, progress)
        info |= {"rtol": float(rtol), "error_estimate": estimate, "converged": converged}
    G = one_sided_psd(irregularity, omega)
    psd = {name: value * G for name, value in H2.items()}
    std = {name: np.sqrt(value.sum(axis=-1) * d_omega) for name, value in psd.items()}
    return Statistics(problem=problem, t=problem.t, mean=mean_run.value, std=std, method="pem",
                      elapsed=time.perf_counter() - start,
                      info={"n_frequencies": n_frequencies, "d_omega": d_omega} | info,
                      evolutionary_psd=psd, omega=omega)


def _response_squares(problem: Problem, taps: OutputTaps, omega: np.ndarray, chunk_size: int,
                      workers: int | None, progress: bool | None = None) -> dict[str, np.ndarray]:
    """``|H(t_j, Ω_k)|²`` of every output for unit pseudo-excitations ``e^{iΩ_k x}``:
    ``(n + 1, …, K)`` arrays, with a progress bar over the frequencies."""
    n_frequencies = omega.size
    # unit-amplitude pseudo-excitations √1·e^{iΩx}: |ỹ|² is then |H(t, Ω)|², times G later
    source = QuadratureColumns(problem, omega, np.ones(n_frequencies))
    H2 = history_arrays(taps, problem, (n_frequencies,))
    chunks = [slice(2 * k0, 2 * min(k0 + chunk_size, n_frequencies))
              for k0 in range(0, n_frequencies, chunk_size)]
    workers = default_workers() if workers is None else workers
    held = sum(v.nbytes for v in H2.values()) + chunk_memory(problem, 2 * min(chunk_size, n_frequencies),
                                                             len(taps.specs)) * min(workers, len(chunks))
    desc = f"PEM, {n_frequencies} frequencies × {problem.n_steps} steps (≈ {format_bytes(held)})"
    with progress_bar(n_frequencies, desc, progress, unit="freq") as bar:
        march_columns(problem, source, chunks, lambda cols: _PairSquares(taps, H2, cols), workers,
                      on_done=lambda k: bar.update(k // 2))
    return H2


def _refine(problem, irregularity, taps, band, rtol, chunk_size, workers, progress=None):
    """Midpoint rules of K, 3K, 9K, … cells until the Richardson estimate meets ``rtol``.

    Returns (K, ΔΩ, Ω, |H|², estimate, converged) of the last rule.
    """
    lo, hi = band
    K = RTOL_START_FREQUENCIES
    d_omega = (hi - lo) / K
    omega = lo + d_omega * (np.arange(K) + 0.5)
    H2 = _response_squares(problem, taps, omega, chunk_size, workers, progress)

    def stds(H2, omega, d_omega):
        G = one_sided_psd(irregularity, omega)
        return {name: np.sqrt((value * G).sum(axis=-1) * d_omega) for name, value in H2.items()}

    coarse = stds(H2, omega, d_omega)
    while True:
        fine_d = d_omega / 3
        new = np.concatenate([omega - fine_d, omega + fine_d])  # the old midpoints stay
        H2_new = _response_squares(problem, taps, new, chunk_size, workers, progress)
        omega = np.concatenate([omega, new])
        order = np.argsort(omega, kind="stable")
        omega = omega[order]
        H2 = {name: np.concatenate([H2[name], H2_new[name]], axis=-1)[..., order] for name in H2}
        K, d_omega = 3 * K, fine_d
        fine = stds(H2, omega, d_omega)
        estimate = max(float(np.abs(coarse[name] - fine[name]).max() / 8 / max(fine[name].max(), 1e-300))
                       for name in fine)
        if estimate <= rtol or 3 * K > RTOL_MAX_FREQUENCIES:
            return K, d_omega, omega, H2, estimate, estimate <= rtol
        coarse = fine
