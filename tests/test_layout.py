"""The package layout: layers that only look down, no import circles, no private names
borrowed across modules, every module reachable by its dotted name and none shadowed.

The import graph is read from the source with :mod:`ast` (every ``import`` statement,
including those inside functions), so a lazy import that reaches up is caught as well.
"""

import ast
import importlib
import pkgutil
from pathlib import Path

import vbi

PACKAGE = Path(vbi.__file__).parent

#: Layers from the bottom up: a module may import from its own layer and the ones below.
LAYERS = {
    "foundations": ["vbi._version", "vbi._lazy", "vbi._frozen", "vbi._validation", "vbi._deprecation",
                    "vbi._display", "vbi._progress", "vbi._cores", "vbi._parallel", "vbi._memo",
                    "vbi.parameters",
                    "vbi.units"],
    "element laws, irregularity, bridges": ["vbi.elements", "vbi.track", "vbi.bridges"],
    "vehicles": ["vbi.vehicles"],
    "solvers": ["vbi.solvers"],
    "stochastic": ["vbi.stochastic"],
    "studies": ["vbi.studies", "vbi.en1991"],
    "presentation and old addresses": ["vbi.workbook", "vbi.nonlinear"],
    "front": ["vbi.cli", "vbi"],
}


def _modules() -> dict[str, Path]:
    out = {"vbi": PACKAGE / "__init__.py"}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _layer(module: str) -> int:
    best, rank = -1, None
    for i, prefixes in enumerate(LAYERS.values()):
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and len(p) > best:
                best, rank = len(p), i
    assert rank is not None, f"module {module} is in no layer of LAYERS"
    return rank


def _imports(module: str) -> list[tuple[str, list[str], int]]:
    """(imported module, names taken, line) for every import statement of ``module``."""
    path = MODULES[module]
    is_package = path.name == "__init__.py"
    tree = ast.parse(path.read_text(), str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, [], node.lineno) for a in node.names if a.name.split(".")[0] == "vbi"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".") if is_package else module.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "vbi":
                continue
            names = [a.name for a in node.names]
            submodules = [f"{target}.{n}" for n in names if f"{target}.{n}" in MODULES]
            if submodules:
                out += [(s, [], node.lineno) for s in submodules]
                names = [n for n in names if f"{target}.{n}" not in MODULES]
            if names or not submodules:
                out.append((target, names, node.lineno))
    return out


GRAPH = {m: sorted({t for t, _, _ in _imports(m) if t in MODULES and t != m}) for m in MODULES}


def test_every_module_is_in_a_layer_and_imports_only_its_layer_or_below():
    upward = []
    for module in MODULES:
        for target, _, line in _imports(module):
            if target in MODULES and _layer(target) > _layer(module):
                upward.append(f"{MODULES[module].relative_to(PACKAGE.parent)}:{line} {module} -> {target}")
    assert upward == []


def test_import_graph_has_no_circles():
    """Tarjan's strongly connected components of the module graph: all of size one."""
    index, low, stack, on, circles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in GRAPH[v]:
            # a package's __init__ gathering its own submodules is not a circle with them
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    for v in GRAPH:
        if v not in index:
            visit(v)
    assert circles == []


def test_the_checks_see_a_circle_and_an_upward_import():
    """The graph reader itself: the edges it must find in today's code, with lazy imports."""
    assert "vbi.solvers.crossing" in GRAPH["vbi.solvers.coupled"]
    assert "vbi.stochastic.linearized" in GRAPH["vbi.stochastic.explicit"]
    assert "vbi.elements.bouc_wen" in GRAPH["vbi.vehicles.hysteretic"]
    assert _layer("vbi.solvers.coupled") < _layer("vbi.stochastic.explicit")
    assert "vbi.workbook.runner" in GRAPH["vbi.cli"]  # an import inside a function


def test_no_private_name_is_imported_from_another_module():
    borrowed = []
    for module in MODULES:
        for target, names, line in _imports(module):
            private = [n for n in names if n.startswith("_") and not n.startswith("__")]
            if private and target != module:
                borrowed.append(f"{module}:{line} takes {private} from {target}")
    assert borrowed == []


def test_no_module_is_shadowed_by_a_function_of_the_same_name():
    shadowed = []
    for info in pkgutil.walk_packages(vbi.__path__, prefix="vbi."):
        if info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        parent_name, _, attr = info.name.rpartition(".")
        parent = importlib.import_module(parent_name)
        if getattr(parent, attr) is not module:
            shadowed.append(info.name)
    assert shadowed == []


def test_flat_api_names_exist():
    for name in vbi.__all__:
        assert hasattr(vbi, name), name


def test_import_vbi_defers_the_heavy_optional_parts():
    """``import vbi`` loads SymPy, tqdm, SciPy, xarray, Dask and matplotlib only when first used
    (issue: ``import vbi`` ≤ 0.5 s; its time is measured in benchmarks, not here)."""
    import subprocess
    import sys

    deferred = ["sympy", "tqdm", "scipy.special", "scipy.linalg", "scipy.sparse", "xarray", "dask",
                "matplotlib", "scipy.signal"]
    code = ("import sys, vbi; print(' '.join(m for m in %r if m in sys.modules))" % deferred)
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert loaded.stdout.split() == []
