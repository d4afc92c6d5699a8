"""The front door of the explicit time-domain method (ETDM): :func:`etdm` chooses an engine.

The engines (:data:`ETDM_METHODS`, the way ``scipy.integrate.solve_ivp`` chooses from its
``METHODS``), each with the options it takes:

* ``"dense"`` — the explicit map with its N × N matrices, Sections 5.1–5.4
  (:func:`vbi.stochastic.dense.dense_etdm`); options ``max_memory``, ``rank_rtol``;
* ``"marching"`` — the moments marched step by step with the columns of a covariance
  factor, memory linear in time (:func:`vbi.stochastic.marching.marching_etdm`); options
  ``factor_rtol``, ``chunk_size``, ``workers``, ``compression_rtol``;
* ``"gaussian"`` — for a nonlinear problem (Bouc–Wen vehicle elements): marching ETDM on
  the Gaussian equivalent linearisation of every element
  (:func:`vbi.stochastic.linearized.etdm_gaussian`), chosen by ``linearization="gaussian"``;
  option ``factor_rtol``.

``variant="auto"`` picks dense when the map fits in memory and has at most
:data:`AUTO_DENSE_MAX_UNKNOWNS` unknowns, marching otherwise, and marching whenever a
marching option is given. An option that the chosen engine does not take is refused
(``TypeError``), never silently dropped.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from types import MappingProxyType

from .._deprecation import legacy_call
from .._progress import show_progress
from .._validation import choice, integer_at_least, positive
from ..solvers.coupled import Engine, check_engine_options
from ..solvers.outputs import parse_outputs
from ..solvers.problem import Problem
from ..track.registry import as_spectrum
from ..track.spectra import band_max
from .dense import dense_etdm
from .linearized import LINEARIZATIONS, etdm_gaussian
from .marching import marching_etdm
from .memory import available_memory, etdm_memory_estimate
from .statistics import Statistics

__all__ = ["etdm", "ETDM_METHODS", "AUTO_DENSE_MAX_UNKNOWNS"]

#: The engines of :func:`etdm`, by name, with their options and defaults (None: see the engine).
ETDM_METHODS = MappingProxyType({
    "dense": Engine("dense", False, MappingProxyType({"max_memory": None, "rank_rtol": 1e-12}),
                    "the explicit map with its N × N matrices (Sections 5.1–5.4)"),
    "marching": Engine("marching", False,
                       MappingProxyType({"factor_rtol": 1e-8, "chunk_size": 1024, "workers": None,
                                         "compression_rtol": None}),
                       "moments marched with the columns of a covariance factor"),
    "gaussian": Engine("gaussian", True, MappingProxyType({"factor_rtol": 1e-8}),
                       "marching ETDM on the Gaussian equivalent linearisation"),
})
#: "auto" uses the dense explicit map up to this many unknown contact forces N = n·n_axles
#: (measured: dense is faster than marching below it on the paper's example, see benchmarks)
AUTO_DENSE_MAX_UNKNOWNS = 4000


@legacy_call(positional=("outputs", "max_memory", "rank_rtol", "mean_profile", "method", "factor_rtol",
                         "chunk_size", "workers", "linearization"),
             renamed={"method": "variant"}, name="etdm")
def etdm(problem: Problem, irregularity=None, *, outputs: Iterable[str] | None = None,
         variant: str = "auto", mean_profile=None, max_memory: float | None = None,
         rank_rtol: float | None = None, factor_rtol: float | None = None,
         chunk_size: int | None = None, workers: int | None = None,
         linearization: str | None = None, progress: bool | None = None,
         compression_rtol: float | None = None) -> Statistics:
    """Means and standard deviations of responses by the explicit time-domain method.

    Parameters
    ----------
    problem : Problem
        The crossing: vehicle, bridge, speed, Δt, start.
    irregularity : spectrum or str, optional
        Random deck irregularity (default: Eq. 56 with the paper's parameters), a vbi
        spectrum or its name (:func:`vbi.spectrum_from_name`). ETDM uses the correlation
        function of its band-limited field, the field Monte Carlo samples.
    outputs : iterable of str, optional
        Response names (see :mod:`vbi.solvers.outputs`); only these are formed.
    max_memory : float, optional
        Dense (and auto): bytes the dense method may use; default 70 % of the available
        memory. A larger dense problem is refused with a ValueError saying how large it is.
    rank_rtol : float, optional
        Dense only: pivots of cov(r) below ``rank_rtol · R(0)`` are dropped (default 1e-12).
    mean_profile : callable r̄(x), optional
        A deterministic mean irregularity E(r) (m at x in m), so that the deck is
        ``r̄(x) + r(x)`` with r the zero-mean random field: Eq. 47 with ``E(r) ≠ 0``. The
        means then equal :func:`vbi.simulate` on ``mean_profile``.
    variant : {"auto", "dense", "marching"}
        The ETDM variant (see the module); ``Statistics.info["method"]`` says which ran.
        Dense runs with a track (the structure's impulse responses,
        :mod:`vbi.stochastic.track_impulses`) and from ``start="static"`` too; for those
        "auto" picks marching, as it did before dense could.
        Before this release ``method=``, still accepted with a DeprecationWarning.
    factor_rtol : float, optional
        Marching and Gaussian: the covariance factor from the spectrum's quadrature
        reproduces ``R_W(τ)`` to ``factor_rtol · variance`` over the path (reported in
        ``info["covariance_error"]``), in (0, 1); default 1e-8.
    chunk_size : int, optional
        Marching only: factor columns advanced together (memory grows linearly with it;
        default 1024).
    workers : int, optional
        Marching only: threads advancing chunks at once (default: the usable cores); the
        result does not depend on it.
    compression_rtol : float, optional
        Marching only: compress the quadrature factor to the directions above
        ``compression_rtol`` times the largest eigenvalue of each group of frequencies over
        the contact samples (:mod:`vbi.stochastic.compressed`), in (0, 1); every variance is
        lowered, never raised, by at most ``info["dropped_covariance"]`` times the squared
        norm of its row of the explicit map. Default None: no compression.
    linearization : {None, "gaussian"}
        For a nonlinear problem (Bouc–Wen vehicle elements): "gaussian" runs marching
        ETDM on the Gaussian equivalent linearisation of every element with time-varying
        coefficients (:mod:`vbi.stochastic.linearized`); a nonlinear problem without it is
        refused (ValueError).
    progress : bool, optional
        Marching: a progress bar over the covariance factor's columns (``tqdm.auto``), its
        description the number of columns and steps and the memory the chunks in flight
        hold; default on in a terminal or a Jupyter kernel. The dense variant, chosen by
        "auto" only for small problems (at most :data:`AUTO_DENSE_MAX_UNKNOWNS`
        unknowns, a fraction of a second on the paper's example), shows none.

    Returns
    -------
    Statistics
        ``mean`` and ``std`` of every output at t_0 … t_n; dense also gives the
        contact-force covariance factor and the :class:`ExplicitMap` (``.explicit_map``).

    Raises
    ------
    TypeError
        An option that the chosen variant does not take; an unknown keyword (naming the
        nearest valid one).
    ValueError
        Bad input; a nonlinear problem without ``linearization``; a dense map too large.

    Warns
    -----
    ResolutionWarning
        When Δt does not resolve the band (v·Ω_max·Δt > π/2).

    Examples
    --------
    >>> import vbi
    >>> problem = vbi.paper_problem("simplified", speed=20.0, dt=0.02)
    >>> stats = vbi.etdm(problem, outputs=["bridge_midspan"])
    >>> stats.info["method"], stats.std["bridge_midspan"].shape == problem.t.shape
    ('dense', True)
    """
    start = time.perf_counter()
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    irregularity = as_spectrum(irregularity)
    show_progress(progress)  # checks the value before any work
    method = variant
    choice("variant", method, ("auto",) + tuple(k for k, e in ETDM_METHODS.items() if not e.nonlinear))
    given = dict(max_memory=max_memory, rank_rtol=rank_rtol, factor_rtol=factor_rtol,
                 chunk_size=chunk_size, workers=workers, compression_rtol=compression_rtol)
    if rank_rtol is not None:
        positive("rank_rtol", rank_rtol)
    if factor_rtol is not None and not (isinstance(factor_rtol, (int, float)) and 0 < factor_rtol < 1):
        raise ValueError(f"factor_rtol must be a number in (0, 1), got {factor_rtol!r}")
    if compression_rtol is not None and not (isinstance(compression_rtol, (int, float))
                                             and 0 < compression_rtol < 1):
        raise ValueError(f"compression_rtol must be a number in (0, 1), got {compression_rtol!r}")
    if chunk_size is not None:
        integer_at_least("chunk_size", chunk_size, 1)
    if workers is not None:
        integer_at_least("workers", workers, 1)
    if max_memory is not None:
        positive("max_memory", max_memory, "bytes")
    specs = parse_outputs(problem, outputs)
    problem.check_resolution(band_max(irregularity), stacklevel=4)  # the user, past legacy_call
    if linearization is not None or problem.is_nonlinear:
        if linearization is None:
            raise ValueError("the problem is nonlinear (Bouc–Wen vehicle elements or a nonlinear "
                             "contact law) and ETDM is linear: pass linearization='gaussian' for the "
                             "equivalent linearisation, or use vbi.monte_carlo")
        choice("linearization", linearization, LINEARIZATIONS)
        if method == "dense":
            raise ValueError("linearization='gaussian' runs on marching ETDM; "
                             "use variant='auto' or 'marching'")
        options = check_engine_options("etdm", ETDM_METHODS, "gaussian", given, word="linearization")
        return etdm_gaussian(problem, irregularity, specs, mean_profile, options["factor_rtol"], start)
    if problem.moving_loads:  # no dynamics: the deterministic bridge response, std 0
        method = "marching"
    if (problem.start == "static" or problem.track is not None or problem.contact == "rigid") \
            and method == "auto":
        # dense runs a track and the static start (the track's impulse responses, the static
        # start's mean); "auto" keeps marching for them, as before dense could: their results
        # do not change
        method = "marching"
    if method == "auto":
        method = _auto_method(problem, len(specs), given)
        if method == "marching":
            given.pop("max_memory")  # it served the choice: dense does not fit
    options = check_engine_options("etdm", ETDM_METHODS, method, given, word="variant")
    if method == "marching":
        return marching_etdm(problem, irregularity, specs, mean_profile, start=start,
                             factor_rtol=options["factor_rtol"], chunk_size=options["chunk_size"],
                             workers=options["workers"], progress=progress,
                             compression_rtol=options["compression_rtol"])
    return dense_etdm(problem, irregularity, specs, mean_profile, start=start,
                      max_memory=options["max_memory"], rank_rtol=options["rank_rtol"])


def _auto_method(problem: Problem, n_outputs: int, given: dict) -> str:
    """``variant="auto"``: marching when a marching option is given or dense does not fit."""
    marching_only = [k for k in ETDM_METHODS["marching"].options if given.get(k) is not None]
    dense_only = [k for k in ("rank_rtol",) if given.get(k) is not None]
    if marching_only and dense_only:
        raise TypeError(f"etdm: {dense_only} are options of variant='dense' and {marching_only} of "
                        f"variant='marching'; give the options of one variant (and name it)")
    if marching_only:
        return "marching"
    max_memory = given.get("max_memory")
    N = problem.n_steps * problem.vehicle.n_axles
    fits = etdm_memory_estimate(problem, n_outputs) <= (
        0.7 * available_memory() if max_memory is None else max_memory)
    return "dense" if (fits and N <= AUTO_DENSE_MAX_UNKNOWNS) or dense_only else "marching"
