"""Independent tasks run serially, on Dask's synchronous scheduler, or on a Dask cluster.

:func:`vbi.sweep` (grid points) and :func:`vbi.monte_carlo` (sample batches) both hand a
list of independent tasks to :func:`run_tasks`, which yields ``(index, result)`` as tasks
finish. Whatever runs them, every task is the same function call on the same inputs, so
its result has the same bits; callers combine results by index, never by completion order.
The bits of a BLAS product depend on the number of BLAS threads, so every task runs with
one BLAS thread (``threadpoolctl``), as Dask's workers do by default: the parallelism is
across tasks.

* ``client=None``: a loop in this process;
* ``client="synchronous"``: each task as a ``dask.delayed`` graph computed by Dask's
  synchronous scheduler, in this process (for debugging the Dask path);
* a :class:`dask.distributed.Client`: the shared inputs are scattered to every worker once,
  each task is submitted as a future; a task whose worker was lost (``KilledWorker``, a
  closed connection, a cancelled future) is resubmitted up to ``retries`` times, on top of
  the scheduler's own rescheduling; an exception raised by the task's own code is not
  retried (it would fail again) and is raised at once, the other tasks cancelled.

Dask is an optional dependency (the ``vbi[studies]`` extra), imported only here and only
when a client is given.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable, Iterator, Sequence

from threadpoolctl import threadpool_limits

from ._progress import tqdm

__all__ = ["STUDIES_EXTRA", "require_studies", "check_client", "TaskError", "run_tasks", "local_cluster"]

#: What to install for sweeps and distributed runs.
STUDIES_EXTRA = "pip install 'vbi[studies]'"


def require_studies(module: str, feature: str):
    """Import ``module`` or raise ImportError naming the extra that provides it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError(f"{feature} needs the optional dependency {module!r} "
                          f"(the 'studies' extra): {STUDIES_EXTRA}") from exc


def check_client(client, name: str = "client"):
    """``client`` checked to be None, ``"synchronous"`` or a ``dask.distributed.Client``."""
    if client is None:
        return None
    if isinstance(client, str) and client == "synchronous":
        require_studies("dask", f"{name}='synchronous' (Dask's synchronous scheduler)")
        return client
    distributed = require_studies("distributed", f"{name}= (running on Dask)")
    if not isinstance(client, distributed.Client):
        raise ValueError(f"{name} must be None (serial), 'synchronous' (Dask's synchronous scheduler) "
                         f"or a dask.distributed.Client, got {type(client).__name__}")
    return client


#: Environment of :func:`local_cluster`'s workers: one BLAS/OpenMP thread each.
ONE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def local_cluster(n_workers: int = 2, **kwargs):
    """A ``dask.distributed.LocalCluster`` of ``n_workers`` processes, one thread each,
    with one BLAS thread per worker and glibc's default memory allocator behaviour.

    Dask starts workers with ``MALLOC_TRIM_THRESHOLD_=65536``, which fixes glibc's mmap
    threshold at 128 KiB: every large temporary array is then a fresh, page-faulting
    mapping, and ETDM runs about 35 % slower (measured on the paper's example). Here the
    variable is left unset. Use it as a context manager or close it.

    Parameters
    ----------
    n_workers : int
        Worker processes (>= 1).
    **kwargs
        Passed to ``LocalCluster`` (``env`` entries are added to the single-thread ones).

    Returns
    -------
    dask.distributed.LocalCluster

    Raises
    ------
    ValueError
        If ``n_workers`` is not an integer >= 1.
    ImportError
        Without the ``studies`` extra (dask.distributed).
    """
    distributed = require_studies("distributed", "local_cluster")
    import dask

    from ._validation import integer_at_least

    n_workers = integer_at_least("n_workers", n_workers, 1)
    env = {**ONE_THREAD_ENV, **kwargs.pop("env", {})}
    options = dict(threads_per_worker=1, processes=True, dashboard_address=":0") | kwargs
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
        return distributed.LocalCluster(n_workers=n_workers, env=env, **options)


class TaskError(Exception):
    """A task's own code raised: ``message`` names the task; ``value_error`` tells whether
    the original exception was a ValueError (bad input), so the caller can re-raise one."""

    def __init__(self, message: str, value_error: bool = False):
        super().__init__(message, value_error)
        self.message = message
        self.value_error = bool(value_error)

    def __str__(self) -> str:
        return self.message

    def reraise(self):
        """Raise ValueError (bad input) or RuntimeError with this message, chained."""
        raise (ValueError if self.value_error else RuntimeError)(self.message) from self


def _guarded(fn, label, *args):
    """Run ``fn(*args)`` with one BLAS thread; an exception becomes a :class:`TaskError`
    naming ``label``."""
    try:
        with threadpool_limits(limits=1):
            return fn(*args)
    except TaskError:
        raise
    except Exception as exc:  # noqa: BLE001 - re-raised with the task named
        raise TaskError(f"{label}: {type(exc).__name__}: {exc}", isinstance(exc, ValueError)) from exc


def run_tasks(fn: Callable, shared: Sequence, tasks: Sequence[tuple], labels: Sequence[str],
              client=None, retries: int = 2, progress: bool = False, desc: str = "",
              weights: Sequence[int] | None = None, initial: int = 0, total: int | None = None
              ) -> Iterator[tuple[int, object]]:
    """Yield ``(i, fn(*shared, *tasks[i]))`` for every task, as the tasks finish.

    Parameters
    ----------
    fn : callable
        Must be importable by the workers (a module-level function).
    shared : sequence
        Inputs common to every task (scattered once to every worker).
    tasks : sequence of tuple
        Per-task arguments.
    labels : sequence of str
        A description of each task for error messages.
    client : None, "synchronous" or dask.distributed.Client
    retries : int
        Resubmissions of a task whose worker was lost.
    progress, desc, weights, initial, total
        A tqdm progress bar over ``total`` units, advanced by ``weights[i]`` when task i
        finishes (default one per task), starting at ``initial``.

    Raises
    ------
    TaskError
        When a task's code raised (the first such task, other tasks cancelled).
    RuntimeError
        When a task was lost more than ``retries`` times.
    """
    weights = [1] * len(tasks) if weights is None else list(weights)
    total = initial + sum(weights) if total is None else total
    with tqdm(total=total, initial=initial, disable=not progress, desc=desc, leave=False) as bar:
        if client is None:
            for i, args in enumerate(tasks):
                result = _guarded(fn, labels[i], *shared, *args)
                bar.update(weights[i])
                yield i, result
        elif isinstance(client, str):  # "synchronous"
            import dask

            for i, args in enumerate(tasks):
                (result,) = dask.compute(dask.delayed(_guarded, pure=False)(fn, labels[i], *shared, *args),
                                         scheduler="synchronous")
                bar.update(weights[i])
                yield i, result
        else:
            yield from _run_distributed(fn, shared, tasks, labels, client, retries, bar, weights)


def _run_distributed(fn, shared, tasks, labels, client, retries, bar, weights):
    from distributed import as_completed

    if bar.disable is False:
        link = getattr(client, "dashboard_link", None)
        if link:
            bar.write(f"Dask dashboard: {link}")
    tag = uuid.uuid4().hex[:12]
    scattered = client.scatter(list(shared), broadcast=True, hash=False) if shared else []
    attempts = [0] * len(tasks)

    def submit(i):
        return client.submit(_guarded, fn, labels[i], *scattered, *tasks[i],
                             key=f"vbi-{tag}-{i}-{attempts[i]}", pure=False)

    def rescatter():
        """Scatter the shared inputs again if a lost worker held their last copy."""
        nonlocal scattered
        if any(f.status != "finished" for f in scattered):
            scattered = client.scatter(list(shared), broadcast=True, hash=False)

    pending = {}  # key -> (task index, future)
    for i in range(len(tasks)):
        f = submit(i)
        pending[f.key] = (i, f)
    queue = as_completed([f for _, f in pending.values()])
    lost = {}
    try:
        for future in queue:
            i, _ = pending.pop(future.key)
            if future.status == "finished":
                result = future.result()
                future.release()
                bar.update(weights[i])
                yield i, result
                continue
            try:
                exc = future.exception()
            except Exception as cancelled:  # noqa: BLE001 - a cancelled future: the worker or connection went
                exc = cancelled
            future.release()
            if isinstance(exc, TaskError):
                raise exc
            if attempts[i] < retries:
                attempts[i] += 1
                rescatter()
                again = submit(i)
                pending[again.key] = (i, again)
                queue.add(again)
            else:
                lost[i] = exc
    finally:
        if pending:  # an error or an abandoned generator: cancel what is left
            client.cancel([f for _, f in pending.values()])
        for f in scattered:
            f.release()
    if lost:
        names = "; ".join(f"{labels[i]} ({type(e).__name__}: {e})" for i, e in sorted(lost.items())[:5])
        more = f" and {len(lost) - 5} more" if len(lost) > 5 else ""
        raise RuntimeError(f"{len(lost)} task(s) were lost {retries + 1} time(s) (worker died or the "
                           f"connection failed) and were not computed: {names}{more}; raise retries= "
                           f"or check the cluster")
