"""Small helpers shared by the benchmark scripts: machine facts, timing, tables, CLI."""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Sequence


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def blas_name() -> str:
    """The BLAS numpy was built against, from ``numpy.show_config(mode="dicts")``."""
    import numpy as np

    try:
        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
    except Exception:  # older numpy: no mode="dicts"
        return "unknown"
    config = blas.get("openblas configuration", "")
    arch = next((w for w in ("Haswell", "SkylakeX", "Zen", "Sandybridge") if w in config), "")
    return " ".join(x for x in (blas.get("name", "?"), blas.get("version", ""), arch) if x)


def load_average() -> float:
    """1-minute load average (nan where unavailable), to judge contention."""
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


def machine_line() -> str:
    """One line: date, CPU, core count, load, Python/NumPy/SciPy versions, BLAS."""
    import numpy as np
    import scipy

    load = load_average()
    return (f"{_dt.datetime.now().strftime('%Y-%m-%d %H:%M')} · {cpu_name()} · "
            f"os.cpu_count() = {os.cpu_count()} · load(1 min) = {load:.2f} · "
            f"Python {platform.python_version()} · NumPy {np.__version__} · "
            f"SciPy {scipy.__version__} · BLAS {blas_name()}")


def repeat(fn: Callable[[], object], n: int) -> tuple[list[float], object]:
    """Call ``fn`` n times; wall times (time.perf_counter) and the last result."""
    times, out = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return times, out


def median(xs: Sequence[float]) -> float:
    return statistics.median(xs)


def fmt_s(seconds: float) -> str:
    """Seconds with 3 significant digits, or milliseconds below 1 s."""
    if seconds < 1.0:
        return f"{seconds * 1e3:.3g} ms"
    return f"{seconds:.3g} s"


def fmt_mib(n_bytes: float) -> str:
    return f"{n_bytes / 2**20:.1f} MiB"


def aim(value: float, limit: float) -> str:
    """'≤ 0.1 s met' or '≤ 0.1 s MISSED': printed, never asserted."""
    return f"≤ {limit:g} s {'met' if value <= limit else 'MISSED'}"


class Report:
    """Collects headings and tables; prints them as plain text or Markdown."""

    def __init__(self, markdown: bool):
        self.markdown = markdown
        self.md_parts: list[str] = []  # always kept as Markdown for --out

    def _emit(self, text: str, md: str) -> None:
        """Markdown blocks are separated by one blank line."""
        md = md.strip("\n")
        print(md + "\n" if self.markdown else text, flush=True)
        self.md_parts.append(md)

    def heading(self, text: str, level: int = 3) -> None:
        self._emit(f"\n== {text} ==", f"{'#' * level} {text}")

    def line(self, text: str) -> None:
        self._emit(text, text)

    def table(self, header: Sequence[str], rows: Sequence[Sequence[object]]) -> None:
        cells = [[str(c) for c in header]] + [[str(c) for c in r] for r in rows]
        md = "\n".join(["| " + " | ".join(cells[0]) + " |",
                        "|" + "|".join("---" for _ in header) + "|"]
                       + ["| " + " | ".join(r) + " |" for r in cells[1:]]) + "\n"
        widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
        plain = "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip()
                          for r in [cells[0], ["-" * w for w in widths]] + cells[1:])
        self._emit("\n" + plain + "\n", md)

    def write(self, path: str | None) -> None:
        if path:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write("\n\n".join(self.md_parts) + "\n")
            print(f"\n(wrote Markdown to {path})", file=sys.stderr)


def parser(description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--quick", action="store_true", help="fewer repeats, skip the largest case")
    p.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    p.add_argument("--out", metavar="FILE", help="also write the Markdown tables to FILE")
    return p
