"""The package's shape: no import circles, and each folder imports only folders below it.

Every import counts, including those inside functions and under TYPE_CHECKING: a
circle through a type hint is still a circle in the design.
"""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import ROOT

PACKAGE = ROOT / "shadergen"

# Bottom to top.  A module may import its own folder and any folder on a lower floor.
FLOORS = [
    {"util"},
    {"frontend", "tools"},
    {"semantics"},
    {"analysis"},
    {"codegen"},
    {"build"},
    {"render", "report"},
    {"bench", "testing"},
    {"cli"},
    {"__init__", "__main__"},
]


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in PACKAGE.rglob("*.py")}


def _imports(path: Path, name: str, modules: dict[str, Path]) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, *([base] if base else [])])
            targets = [f"{base}.{alias.name}" for alias in node.names] + [base]
        else:
            continue
        for target in targets:
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != name and target.startswith("shadergen"):
                found.add(target)
    return found


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    graph = {name: _imports(path, name, modules) for name, path in modules.items()}
    # importing a submodule runs its packages' __init__ files: they are not edges of their own
    for name, targets in graph.items():
        graph[name] = {t for t in targets if not name.startswith(t + ".")}
    return graph


def _folder(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1:
        return "__init__"
    if len(parts) == 2 and (PACKAGE / f"{parts[1]}.py").is_file():
        return parts[1]
    return parts[1]


def _floor(folder: str) -> int:
    for number, floor in enumerate(FLOORS):
        if folder in floor:
            return number
    raise AssertionError(f"folder '{folder}' is on no floor of tests/test_architecture.py")


def test_no_import_circles():
    graph = _graph()
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    circles: list[list[str]] = []
    counter = [0]

    def visit(node: str) -> None:  # Tarjan's strongly connected components
        index[node] = low[node] = counter[0]
        counter[0] += 1
        stack.append(node)
        on_stack.add(node)
        for target in sorted(graph.get(node, ())):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in on_stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    assert circles == []


def test_each_folder_imports_only_folders_below_it():
    upward = []
    for module, targets in sorted(_graph().items()):
        here = _floor(_folder(module))
        for target in sorted(targets):
            there = _floor(_folder(target))
            if there > here or (there == here and _folder(target) != _folder(module)):
                upward.append(f"{module} -> {target}")
    assert upward == []


def test_every_package_is_installed():
    """pyproject.toml lists each subpackage (setuptools does not find them itself here)."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    packages = {_module_name(p) for p in PACKAGE.rglob("__init__.py")}
    missing = sorted(p for p in packages if f'"{p}"' not in text)
    assert missing == []
