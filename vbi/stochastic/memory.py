"""Memory of the dense explicit map: an estimate, what the machine has, and the guard."""

from __future__ import annotations

import os

from .._validation import positive
from ..solvers.problem import Problem

__all__ = ["etdm_memory_estimate", "available_memory", "check_memory"]


def etdm_memory_estimate(problem: Problem, n_outputs: int = 6) -> int:
    """Peak memory of dense ETDM for ``problem``: about four N × N matrices, N = n·n_axles
    (with a track also the structure states of the N impulses, N × DOFs, seven times).

    Parameters
    ----------
    problem : Problem
        The problem.
    n_outputs : int
        Number of outputs requested.

    Returns
    -------
    int
        Bytes (float64).

    Examples
    --------
    >>> vbi.etdm_memory_estimate(vbi.paper_problem("simplified", dt=0.02)) / 2**20 > 40
    True
    """
    n, na = problem.n_steps, problem.vehicle.n_axles
    N = n * na
    extra = 2 * N * problem.n_modes
    if getattr(problem, "track", None) is not None:  # the N impulses' structure states while they march
        extra = 7 * N * problem.track_structure.n_dof
    return int(8 * (4 * N * N + n_outputs * n * N + extra))


def available_memory() -> int:
    """Memory available to a new allocation, bytes: MemAvailable (not MemFree, which
    ignores the page cache the kernel gives back on demand)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover - not Linux
        pass
    try:  # pragma: no cover - other POSIX
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8 * 2**30


def check_memory(problem: Problem, n_outputs: int, max_memory: float | None) -> None:
    need = etdm_memory_estimate(problem, n_outputs)
    limit = 0.7 * available_memory() if max_memory is None else positive("max_memory", max_memory, "bytes")
    if need > limit:
        n, na = problem.n_steps, problem.vehicle.n_axles
        raise ValueError(
            f"ETDM for this problem needs about {need / 2**30:.1f} GiB (N = n_steps × n_axles "
            f"= {n} × {na} = {n * na} unknown contact forces, four N × N matrices), more than "
            f"the {limit / 2**30:.1f} GiB allowed; use a larger dt or a shorter duration, or "
            f"raise max_memory")
