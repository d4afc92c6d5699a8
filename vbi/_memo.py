"""Memoised pure array functions: a result is kept, keyed on the exact bytes of the inputs.

Models are rebuilt as users build them (a new :class:`vbi.Problem`, a new beam, a new
spectrum for every call), so per-instance caches miss on the second call of the same
analysis. The expensive pure steps under them — a beam's generalised eigenproblem, the
correlation table of a spectrum, the pivoted Cholesky factor of an irregularity
covariance — are functions of arrays alone; :class:`ArrayMemo` keeps their last results
keyed on those arrays' dtype, shape and bytes (and on any plain hashable arguments), so
equal inputs give the very same (read-only) arrays, bit for bit, whichever object asked.
Nothing is pickled with a model: a worker process builds its own cache.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable

import numpy as np

__all__ = ["ArrayMemo", "readonly_tree"]


def readonly_tree(value):
    """``value`` with every ndarray in it (a tuple is walked) made read-only, in place.

    Parameters
    ----------
    value : ndarray, tuple or anything
        A function's result.

    Returns
    -------
    The same object.
    """
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
    elif isinstance(value, tuple):
        for item in value:
            readonly_tree(item)
    return value


def _nbytes(value) -> int:
    if isinstance(value, np.ndarray):
        return value.nbytes
    if isinstance(value, tuple):
        return sum(_nbytes(v) for v in value)
    return 0


def _key_of(arg):
    if isinstance(arg, np.ndarray):
        return ("ndarray", arg.dtype.str, arg.shape, np.ascontiguousarray(arg).tobytes())
    hash(arg)  # a plain argument must be hashable (TypeError otherwise)
    return arg


class ArrayMemo:
    """A bounded least-recently-used cache of a pure function of arrays and plain values.

    Parameters
    ----------
    function : callable
        Pure: its result depends only on the values of its positional arguments
        (ndarrays compared by dtype, shape and bytes; others by ``==`` and hash).
    maxsize : int
        Results kept (the least recently used is dropped first), >= 1.
    max_bytes : int, optional
        Bytes of result arrays kept at most (the least recently used dropped first; a
        result larger than this alone is returned but not kept). Default: no limit.

    Raises
    ------
    ValueError
        If ``maxsize`` is not an integer >= 1 or ``max_bytes`` not a positive integer.

    Notes
    -----
    Results are made read-only (:func:`readonly_tree`): every caller gets the same arrays
    and must copy before changing them. Thread safe; the function may run twice when two
    threads miss at once (both results are equal).
    """

    _every: list[ArrayMemo] = []

    def __init__(self, function: Callable, maxsize: int, max_bytes: int | None = None):
        if not isinstance(maxsize, int) or maxsize < 1:
            raise ValueError(f"maxsize must be an integer >= 1, got {maxsize!r}")
        if max_bytes is not None and (not isinstance(max_bytes, int) or max_bytes < 1):
            raise ValueError(f"max_bytes must be a positive integer (bytes) or None, got {max_bytes!r}")
        self.max_bytes = max_bytes
        ArrayMemo._every.append(self)
        self.function = function
        self.maxsize = maxsize
        self._store: OrderedDict = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def __call__(self, *args):
        """``function(*args)``, from the cache when the same inputs were seen.

        Parameters
        ----------
        *args
            The function's positional arguments.

        Returns
        -------
        The function's result, its arrays read-only.
        """
        key = tuple(_key_of(a) for a in args)
        with self._lock:
            if key in self._store:
                self._store.move_to_end(key)
                self.hits += 1
                return self._store[key]
            self.misses += 1
        value = readonly_tree(self.function(*args))
        size = _nbytes(value)
        if self.max_bytes is not None and size > self.max_bytes:
            return value  # too large to keep
        with self._lock:
            self._store[key] = value
            while len(self._store) > self.maxsize or self._over_budget():
                self._store.popitem(last=False)
        return value

    def cache_clear(self) -> None:
        """Forget every kept result (and reset the hit and miss counts)."""
        with self._lock:
            self._store.clear()
            self.hits = self.misses = 0

    def _over_budget(self) -> bool:
        return self.max_bytes is not None and sum(_nbytes(v) for v in self._store.values()) > self.max_bytes

    @classmethod
    def clear_all(cls) -> None:
        """:meth:`cache_clear` on every ArrayMemo made so far (e.g. to time a cold call)."""
        for memo in cls._every:
            memo.cache_clear()

    def __len__(self) -> int:
        return len(self._store)
