"""The documentation: docstrings of the public API, doctests, the README's and the guides' code.

* every name in ``vbi.__all__`` has a docstring, and a ``Parameters`` section naming every
  parameter of its signature (a class: of its constructor) where it takes parameters;
  the public methods of those classes too, with ``Returns`` where they return a value;
* the ``>>>`` examples of every module run as doctests, and every public subpackage has
  at least one;
* the README's examples and the how-to guides' code blocks run.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
import re
import warnings
from pathlib import Path

import pytest
from docstring_audit import audit, audit_callable, audit_class

import vbi

ROOT = Path(__file__).resolve().parent.parent

#: Docstrings rewritten in another line of work (signatures and the calling convention of
#: the front doors, results as xarray): checked once that work has landed.
ELSEWHERE = {"__none__",

}


def _elsewhere(name: str) -> bool:
    short = name.removeprefix("vbi.")
    return short in ELSEWHERE


def _flat_findings():
    for name in vbi.__all__:
        obj = getattr(vbi, name)
        if inspect.isclass(obj):
            yield from audit_class(f"vbi.{name}", obj)
        elif callable(obj):
            yield audit_callable(f"vbi.{name}", obj)


FLAT = [f for f in _flat_findings() if not _elsewhere(f.name)]
#: every public callable: vbi.__all__ and each subpackage's __all__, with their methods
PUBLIC = [f for f in audit() if not _elsewhere(f.name)]


def test_every_flat_name_is_audited():
    names = {f.name for f in FLAT}
    callables = [n for n in vbi.__all__ if callable(getattr(vbi, n)) and not _elsewhere(n)]
    assert {f"vbi.{n}" for n in callables} <= names


@pytest.mark.parametrize("finding", PUBLIC, ids=[f.name for f in PUBLIC])
def test_public_api_documents_its_parameters_and_returns(finding):
    assert finding.has_doc, f"{finding.name} has no docstring"
    assert not finding.missing_parameters, (
        f"{finding.name}: Parameters section misses {finding.missing_parameters}")
    if finding.needs_returns:
        assert finding.has_returns, f"{finding.name} returns a value but has no Returns section"


def test_the_audit_sees_what_is_missing():
    def documented(x: float, y: float = 1.0) -> float:
        """Sum.

        Parameters
        ----------
        x, y : float
            Terms, m.

        Returns
        -------
        float
        """
        return x + y

    def undocumented(x, *, scale=2.0):
        """Scale ``x``."""
        if scale <= 0:
            raise ValueError("scale must be > 0")
        return scale * x

    good, bad = audit_callable("documented", documented), audit_callable("undocumented", undocumented)
    assert good.problems == [] and good.parameters == ["x", "y"]
    assert bad.missing_parameters == ["x", "scale"]
    assert bad.needs_returns and not bad.has_returns and bad.needs_raises and not bad.has_raises


def test_every_public_callable_is_audited():
    names = {f.name for f in audit()}
    assert "vbi.Beam" in names and "vbi.Beam.modal_values" in names
    assert "vbi.track.as_spectrum" in names and "vbi.workbook.run_workbook" in names


# --- doctests ----------------------------------------------------------------------------

def _modules():
    yield vbi
    for info in pkgutil.walk_packages(vbi.__path__, "vbi."):
        if info.name in ("vbi.__main__", "vbi.workbook.__main__"):
            continue
        yield importlib.import_module(info.name)


MODULES = sorted({m.__name__: m for m in _modules()}.items())


@pytest.mark.parametrize("name", [n for n, _ in MODULES])
def test_doctests(name):
    module = dict(MODULES)[name]
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name, extraglobs={"vbi": vbi, "np": __import__("numpy")}):
        if test.name.split(".")[-1].startswith("_") or not test.filename or "/vbi/" not in test.filename:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", vbi.ResolutionWarning)
            runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} doctest example(s) of {name} failed"


def test_every_public_subpackage_has_a_doctest():
    counts: dict[str, int] = {}
    finder = doctest.DocTestFinder(exclude_empty=True)
    for name, module in MODULES:
        parts = name.split(".")
        package = ".".join(parts[:2]) if len(parts) > 2 or hasattr(module, "__path__") else "vbi"

        for test in finder.find(module, name):
            examples = [e for e in test.examples if not e.options.get(doctest.SKIP)]
            counts[package] = counts.get(package, 0) + len(examples)
    public = ["vbi"] + [f"vbi.{p}" for p in ("bridges", "elements", "solvers", "stochastic",
                                              "studies", "track", "vehicles", "workbook")]
    assert all(counts.get(p, 0) > 0 for p in public), {p: counts.get(p, 0) for p in public}


# --- the README's and the guides' code ---------------------------------------------------

def _python_blocks(path: Path) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", path.read_text(encoding="utf-8"), re.S | re.M)


def _run(code: str) -> dict:
    namespace = {"__name__": "__docs__"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        warnings.simplefilter("error", DeprecationWarning)  # the docs teach today's spellings only
        exec(compile(code, "<docs>", "exec"), namespace)  # noqa: S102 - the documentation's own code
    return namespace


def test_readme_ten_lines_run():
    """As printed, but 100 Monte Carlo samples instead of 1000 (20 s by the iteration)."""
    blocks = _python_blocks(ROOT / "README.md")
    ten = next(b for b in blocks if "paper_problem" in b)
    assert "n_samples=1000" in ten, "the README example changed"
    ns = _run(ten.replace("n_samples=1000", "n_samples=100"))
    assert ns["crossing"].sweeps > 1
    assert ns["F"].shape == (ns["problem"].n_steps + 1, 4)  # one column per wheelset


#: the README's own-problem example is a full study (50 s); here with a shorter train,
#: bridge and a coarser time step, so that every call of it runs, not its numbers
README_SMALLER = {"vbi.Train.repeat(coach, 8,": "vbi.Train.repeat(coach, 2,",
                  "spans=[32.0] * 5": "spans=[32.0] * 3", "dt=0.0025": "dt=0.01",
                  "span3_midspan_acc": "span2_midspan_acc"}


def test_readme_own_problem_runs_smaller():
    blocks = _python_blocks(ROOT / "README.md")
    code = next(b for b in blocks if "catalogue_vehicle" in b)
    for old, new in README_SMALLER.items():
        assert old in code, f"the README example changed: {old!r} not found"
        code = code.replace(old, new)
    ns = _run(code)
    assert 0.0 <= ns["stats"].first_passage("wheel_unloading", 0.6).poisson <= 1.0
    assert ns["psd"] is not None


GUIDES = sorted((ROOT / "docs" / "howto").glob("*.md"))


@pytest.mark.parametrize("path", [
    pytest.param(p, id=p.stem, marks=[pytest.mark.slow] if "dask" in p.stem else [])
    for p in GUIDES if _python_blocks(p)])  # the Dask guide starts a 2-worker cluster (~20 s)
def test_howto_code_runs(path, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a guide may write a file
    for code in _python_blocks(path):
        if "dask.distributed" in code:
            pytest.importorskip("dask.distributed")
            code = code.replace('if __name__ == "__main__":', "if True:")
        _run(code)
