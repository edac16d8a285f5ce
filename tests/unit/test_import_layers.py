"""The import graph of ``src/railvib``: no loop, and no import from a lower layer to a higher one.

The layers, from the bottom (``docs/overview.rst``, "How the code is layered")::

    0 foundation        _version, _files, conventions, validation, filon, cache, parallel,
                        hookspecs, plugins (the registry knows the model kinds by name only)
    1 soil              railvib.soil
    2 interface         railvib.interface
    3 track             railvib.track
    4 vehicle, unevenness, presets
    5 moving frame      kx_integrals, moving, freefield, interaction
    6 tables, pass-by   tables, passby, labelled, metrics, assessment
    7 pipeline          pipeline, history
    8 system            scenario, system, estimate
    9 studies, tools    sweeps, figures, results (files and plots), mainjob, console, cli,
                        railvib (the package), testing

What counts as an import (read with :mod:`ast` from the source, nothing is imported):

* **module-level imports** (run when the module is imported) and **function-level imports**
  (deferred to the first call) are collected and reported separately, and both must obey
  both rules: a deferred import is the same dependency, only hidden. Deferring is for
  import cost (scipy, tqdm), never a way to reach a higher layer or to close a loop -- the
  strip interface and its table that imported each other, one of them inside a method, were
  two modules that could not be read or tested apart (issue 13).
* imports under ``if TYPE_CHECKING:`` are not counted: they never run (annotations only).
* the registry's loading of the built-in plugin modules by name
  (``importlib.import_module`` over :data:`railvib.plugins.BUILTIN_PLUGINS`) is not an
  import statement and is not counted: built-in models are found the way third-party plugins
  are, through the hook.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import railvib

PACKAGE = Path(railvib.__file__).resolve().parent

#: Layer of each module: the longest matching dotted prefix decides.
LAYERS = {
    "railvib._version": 0, "railvib._files": 0, "railvib.conventions": 0,
    "railvib.validation": 0, "railvib.cache": 0, "railvib.parallel": 0,
    "railvib.hookspecs": 0, "railvib.plugins": 0, "railvib.filon": 0,
    "railvib.soil": 1,
    "railvib.interface": 2,
    "railvib.track": 3,
    "railvib.vehicle": 4, "railvib.unevenness": 4, "railvib.presets": 4,
    "railvib.kx_integrals": 5, "railvib.moving": 5, "railvib.freefield": 5,
    "railvib.interaction": 5,
    "railvib.tables": 6, "railvib.passby": 6, "railvib.labelled": 6, "railvib.metrics": 6,
    "railvib.assessment": 6, "railvib.results": 9,
    "railvib.pipeline": 7, "railvib.history": 7,
    "railvib.scenario": 8, "railvib.system": 8, "railvib.estimate": 8,
    "railvib.sweeps": 9, "railvib.figures": 9, "railvib.mainjob": 9, "railvib.cli": 9,
    "railvib.console": 9, "railvib.__main__": 9, "railvib.testing": 9,
}

#: The package ``railvib`` itself (its ``__init__``) is the top: it re-exports the API.
PACKAGE_LAYER = 9

LAYER_NAMES = ("foundation", "soil", "interface", "track", "vehicle/unevenness",
               "moving frame", "tables/pass-by", "pipeline", "system", "studies/tools")


def _modules() -> dict[str, tuple[Path, bool]]:
    modules = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        modules[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return modules


MODULES = _modules()


def _targets(module: str, is_package: bool, node: ast.Import | ast.ImportFrom) -> set[str]:
    """The railvib modules an import statement names (``from . import x`` names ``x``)."""
    if isinstance(node, ast.Import):
        return {alias.name for alias in node.names if alias.name.split(".")[0] == "railvib"}
    if node.level:
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[:len(base) - (node.level - 1)]
        target = ".".join(base + ([node.module] if node.module else []))
    elif (node.module or "").split(".")[0] == "railvib":
        target = node.module
    else:
        return set()
    return {f"{target}.{alias.name}" if f"{target}.{alias.name}" in MODULES else target
            for alias in node.names}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(module: str) -> tuple[set[str], set[str]]:
    """``(module_level, function_level)`` railvib imports of ``module``."""
    path, is_package = MODULES[module]
    top: set[str] = set()
    deferred: set[str] = set()

    def visit(body, in_function: bool) -> None:
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                visit(node.body, True)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                (deferred if in_function else top).update(_targets(module, is_package, node))
            elif isinstance(node, ast.If) and _is_type_checking(node.test):
                visit(node.orelse, in_function)
            else:
                for field in ("body", "orelse", "finalbody"):
                    block = getattr(node, field, None)
                    if isinstance(block, list):
                        visit(block, in_function)
                for handler in getattr(node, "handlers", ()):
                    visit(handler.body, in_function)

    visit(ast.parse(path.read_text(encoding="utf-8")).body, False)
    return top, deferred - top


GRAPH = {module: _imports(module) for module in MODULES}


def layer(module: str) -> int:
    if module == "railvib":
        return PACKAGE_LAYER
    parts = module.split(".")
    for end in range(len(parts), 0, -1):
        prefix = ".".join(parts[:end])
        if prefix in LAYERS:
            return LAYERS[prefix]
    raise KeyError(module)


def test_every_module_has_a_layer():
    unplaced = []
    for module in MODULES:
        try:
            layer(module)
        except KeyError:
            unplaced.append(module)
    assert not unplaced, (f"modules without a layer: {unplaced}; add them to LAYERS here and "
                          f"to the layer list in docs/overview.rst")


def test_the_parser_sees_known_imports():
    """Guards the reader of the graph itself: edges that exist are found, of both kinds, and
    a TYPE_CHECKING import is not."""
    top, deferred = GRAPH["railvib.moving"]
    assert "railvib.kx_integrals" in top and "railvib.validation" in top
    assert "railvib.track.base" not in top | deferred          # under TYPE_CHECKING
    assert "railvib.interface.table" in GRAPH["railvib.interface.strips"][1]
    assert "railvib.system" in GRAPH["railvib.figures.common"][0]


@pytest.mark.parametrize("kind", ["module-level", "function-level"])
def test_no_import_from_a_lower_layer_to_a_higher_one(kind):
    upward = [f"{module} ({LAYER_NAMES[layer(module)]}) imports {target} "
              f"({LAYER_NAMES[layer(target)]})"
              for module, (top, deferred) in GRAPH.items()
              for target in sorted(top if kind == "module-level" else deferred)
              if target in MODULES and layer(target) > layer(module)]
    assert not upward, f"{kind} imports that go up a layer:\n" + "\n".join(upward)


def test_the_package_is_imported_by_the_top_layer_only():
    users = [module for module, (top, deferred) in GRAPH.items()
             if "railvib" in top | deferred and layer(module) < PACKAGE_LAYER]
    assert not users, f"modules below the top that import the railvib package: {users}"


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def connect(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in edges[node]:
            if other not in index:
                connect(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                other = stack.pop()
                on_stack.discard(other)
                component.append(other)
                if other == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in edges:
        if node not in index:
            connect(node)
    return found


@pytest.mark.parametrize("kind", ["module-level", "module- and function-level"])
def test_no_import_loop(kind):
    edges = {module: {t for t in (top if kind == "module-level" else top | deferred)
                      if t in MODULES and t != module}
             for module, (top, deferred) in GRAPH.items()}
    loops = {tuple(loop) for loop in _cycles(edges)}
    assert not loops, f"{kind} import loops: {sorted(loops)}"


def test_the_cycle_finder_finds_a_loop():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
