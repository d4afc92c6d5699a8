"""Progress bars of long analyses (``tqdm.auto``: a text bar in a terminal, a widget in Jupyter).

``progress=None`` (the default of the front doors) shows a bar where someone watches: in
a terminal (standard error is a tty) or in a Jupyter kernel; ``True`` and ``False``
force it on or off. The bar's description carries an estimate of the memory the run
holds at once, so a user sees before the bar moves whether the run fits.
"""

from __future__ import annotations

import sys

__all__ = ["show_progress", "progress_bar", "format_bytes", "tqdm"]


def tqdm(*args, **kwargs):
    """``tqdm.auto.tqdm(*args, **kwargs)``, imported on first use (it costs a tenth of
    ``import vbi``).

    Parameters
    ----------
    *args, **kwargs
        Those of ``tqdm.auto.tqdm``.

    Returns
    -------
    tqdm.auto.tqdm
        The bar.
    """
    from tqdm.auto import tqdm as bar

    return bar(*args, **kwargs)


def show_progress(progress: bool | None) -> bool:
    """Whether to show a bar: ``progress`` itself, or for None, a terminal or a Jupyter kernel."""
    if progress is not None:
        if not isinstance(progress, (bool, int)):
            raise TypeError(f"progress must be True, False or None, got {progress!r}")
        return bool(progress)
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if getattr(shell, "kernel", None) is not None:  # a Jupyter kernel (not merely ipykernel imported)
        return True
    stream = sys.stderr
    return bool(getattr(stream, "isatty", lambda: False)())


def format_bytes(n: float) -> str:
    """``n`` bytes as ``"340 MiB"`` or ``"1.2 GiB"``."""
    for unit, size in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{int(n)} B"


def progress_bar(total: int, desc: str, progress: bool | None, unit: str = "it"):
    """A ``tqdm.auto`` bar over ``total`` units (disabled unless :func:`show_progress`).

    Parameters
    ----------
    total : int
        Units of work (steps, chunks of columns, passes).
    desc : str
        Description, e.g. ``"marching ETDM (≈ 340 MiB)"``.
    progress : bool or None
        See :func:`show_progress`.
    unit : str
        Name of a unit in the bar.

    Returns
    -------
    tqdm.auto.tqdm
        Use as a context manager; ``update(k)`` advances it (thread-safe).
    """
    return tqdm(total=total, desc=desc, unit=unit, disable=not show_progress(progress), leave=False)
