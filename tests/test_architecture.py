"""Imports point down the layers of ``docs/architecture.md`` and never form a cycle.

Every ``import`` / ``from ... import`` statement of every module of ``biteband_sim`` counts:
module level, inside functions and under ``if TYPE_CHECKING:`` (a deferred or type-only import
still ties a module to the contract of the one it names), and so does a dict value that is exactly
a module's name (a lazy package face's table). The layer table is read from
``docs/architecture.md``, so the document and the check cannot drift apart.
"""

from __future__ import annotations

import ast
import re
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
PACKAGE_DIR = REPO_ROOT / "biteband_sim"
PACKAGE = PACKAGE_DIR.name
ARCHITECTURE_DOC = REPO_ROOT / "docs" / "architecture.md"
ROOT_UNIT = "__init__"  # the package's own __init__.py, in the table as `__init__`


@dataclass(frozen=True)
class Import:
    """One import statement: ``importer`` (a module) names ``target`` (a module) at ``line``."""

    importer: str
    target: str
    line: int

    @property
    def where(self) -> str:
        return f"{module_path(self.importer)}:{self.line}"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE_DIR.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def all_modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE_DIR.rglob("*.py"))}


MODULES = all_modules()


def module_path(module: str) -> str:
    return str(MODULES[module].relative_to(REPO_ROOT))


def unit_of(module: str) -> str:
    """The top-level package or module of ``biteband_sim`` that ``module`` belongs to."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ROOT_UNIT


def _resolve_from(importer: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    package = importer if MODULES[importer].name == "__init__.py" else importer.rpartition(".")[0]
    base = package.split(".")
    if node.level > 1:
        base = base[: -(node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports_of(importer: str) -> Iterator[Import]:
    """Every import of a ``biteband_sim`` module in ``importer``, resolved to a module name.

    ``from biteband_sim.a import b`` names ``biteband_sim.a.b`` when that is a module, else
    ``biteband_sim.a`` (``b`` is an attribute of it). A dict value that is exactly a module's
    name counts too: it is how a lazy package face (``_lazy.lazy_exports``) names the modules
    it imports on first use.
    """
    tree = ast.parse(MODULES[importer].read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for value in node.values:
                if isinstance(value, ast.Constant) and value.value in MODULES:
                    yield Import(importer, value.value, value.lineno)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                    yield Import(importer, alias.name, node.lineno)
        elif isinstance(node, ast.ImportFrom):
            source = _resolve_from(importer, node)
            if source != PACKAGE and not source.startswith(PACKAGE + "."):
                continue
            for alias in node.names:
                child = f"{source}.{alias.name}"
                yield Import(importer, child if child in MODULES else source, node.lineno)


ALL_IMPORTS = list(dict.fromkeys(imp for module in MODULES for imp in imports_of(module)))


def read_layers(doc: Path = ARCHITECTURE_DOC) -> dict[str, tuple[int, str]]:
    """``unit -> (layer number, layer name)`` from the table under ``## Layers``."""
    text = doc.read_text(encoding="utf-8")
    section = text.split("\n## Layers", 1)[1].split("\n## ", 1)[0]
    layers: dict[str, tuple[int, str]] = {}
    for row in re.finditer(r"^\|\s*(\d+)\s*\|\s*([^|]+?)\s*\|([^|]+)\|", section, re.MULTILINE):
        number, name = int(row.group(1)), row.group(2)
        for unit in re.findall(r"`([\w.]+)`", row.group(3)):
            assert unit not in layers, f"{doc.name}: {unit} is in two layers"
            layers[unit] = (number, name)
    assert layers, f"{doc.name} has no layer table under '## Layers'"
    return layers


LAYERS = read_layers()


def _describe(unit: str) -> str:
    number, name = LAYERS[unit]
    return f"{unit} (layer {number}, {name})"


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """The cycles of ``graph``: its strongly connected components of more than one node."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:  # Tarjan's algorithm
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _cycle_report(graph_edges: dict[tuple[str, str], list[Import]]) -> list[str]:
    graph: dict[str, set[str]] = defaultdict(set)
    for a, b in graph_edges:
        graph[a].add(b)
    lines = []
    for component in strongly_connected(graph):
        members = set(component)
        lines.append("cycle between " + ", ".join(component) + ":")
        for (a, b), imps in sorted(graph_edges.items()):
            if a in members and b in members:
                more = f" (and {len(imps) - 1} more)" if len(imps) > 1 else ""
                lines.append(f"  {a} -> {b}: {imps[0].where} imports {imps[0].target}{more}")
    return lines


# ------------------------------------------------------------------------------------ tests


def test_every_module_is_in_a_layer():
    units = {unit_of(m) for m in MODULES}
    missing = sorted(units - LAYERS.keys())
    assert not missing, f"not in the layer table of docs/architecture.md: {', '.join(missing)}"


def test_the_layer_table_names_only_what_exists():
    units = {unit_of(m) for m in MODULES}
    unknown = sorted(LAYERS.keys() - units)
    assert not unknown, f"docs/architecture.md names what biteband_sim lacks: {', '.join(unknown)}"


def test_no_import_points_up_the_layers():
    upward = [
        f"{imp.where} imports {imp.target}: {_describe(unit_of(imp.importer))} -> "
        f"{_describe(unit_of(imp.target))}"
        for imp in ALL_IMPORTS
        if unit_of(imp.importer) in LAYERS and unit_of(imp.target) in LAYERS
        and LAYERS[unit_of(imp.target)][0] > LAYERS[unit_of(imp.importer)][0]
    ]
    assert not upward, "imports against the layer order of docs/architecture.md:\n" + "\n".join(upward)


def test_no_import_cycle_between_packages():
    edges: dict[tuple[str, str], list[Import]] = defaultdict(list)
    for imp in ALL_IMPORTS:
        a, b = unit_of(imp.importer), unit_of(imp.target)
        if a != b:
            edges[(a, b)].append(imp)
    report = _cycle_report(edges)
    assert not report, "\n".join(report)


def test_no_import_cycle_between_modules():
    edges: dict[tuple[str, str], list[Import]] = defaultdict(list)
    for imp in ALL_IMPORTS:
        if imp.target != imp.importer and imp.target in MODULES:
            edges[(imp.importer, imp.target)].append(imp)
    report = _cycle_report(edges)
    assert not report, "\n".join(report)


def _defines_all(init: Path) -> bool:
    tree = ast.parse(init.read_text(encoding="utf-8"))
    return any(isinstance(node, (ast.Assign, ast.AnnAssign)) and "__all__" in
               {t.id for t in (node.targets if isinstance(node, ast.Assign) else [node.target])
                if isinstance(t, ast.Name)} for node in tree.body)


def test_every_subpackage_has_a_public_surface():
    """Each subpackage's ``__init__.py`` sets ``__all__``: what a newcomer may import from it."""
    packages = sorted(d for d in PACKAGE_DIR.iterdir()
                      if d.is_dir() and any(d.glob("*.py")) and d.name != "__pycache__")
    lacking = [p.name for p in packages if not (p / "__init__.py").is_file()
               or not _defines_all(p / "__init__.py")]
    assert not lacking, f"subpackages without an __init__.py that sets __all__: {', '.join(lacking)}"


# ------------------------------------------------------------------ the checker checks itself


def test_a_cycle_is_found_and_a_chain_is_not():
    assert strongly_connected({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert strongly_connected({"a": {"b"}, "b": {"c"}}) == []


@pytest.mark.parametrize("statement, target", [
    ("from biteband_sim.errors import ConfigError", "biteband_sim.errors"),
    ("from biteband_sim import seed", "biteband_sim.seed"),
    ("from biteband_sim import __version__", "biteband_sim"),
    ("import biteband_sim.scene.background", "biteband_sim.scene.background"),
    ("from ..actions import ACTIONS", "biteband_sim.actions"),
    ("from .oracle import OracleConfig", "biteband_sim.bandit.oracle"),
    ("def f():\n    from biteband_sim.runner.simulator import Simulator", "biteband_sim.runner.simulator"),
    ("if TYPE_CHECKING:\n    from biteband_sim.foods import FoodItem", "biteband_sim.foods"),
    ('_EXPORTS = {"Featurizer": "biteband_sim.features.featurize"}', "biteband_sim.features.featurize"),
])
def test_imports_are_resolved_to_modules(tmp_path, monkeypatch, statement, target):
    source = tmp_path / "probe.py"
    source.write_text(statement + "\n")
    monkeypatch.setitem(MODULES, "biteband_sim.bandit.policy", source)  # as if it were policy.py
    assert [imp.target for imp in imports_of("biteband_sim.bandit.policy")] == [target]
