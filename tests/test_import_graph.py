"""The import graph of the project: no cycles, and dependencies in one direction
(parser -> compiler -> lang -> tools). Imports under `if TYPE_CHECKING:` do not count; imports
inside functions do (a lazy import is still a dependency)."""
from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("xabsl", "editor/server", "docs_gen")
EXTENSIONS = ("xabsl.sim._kernels", "xabsl.runtime._engine")   # compiled, import nothing of ours


def _modules() -> dict[str, Path | None]:
    found: dict[str, Path | None] = dict.fromkeys(EXTENSIONS)
    for package in PACKAGES:
        for path in (REPO / package).rglob("*.py"):
            parts = list(path.relative_to(REPO).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            found[".".join(parts)] = path
    return found


def _imports(name: str, path: Path, modules) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    typing_only = {id(n) for block in ast.walk(tree)
                   if isinstance(block, ast.If) and "TYPE_CHECKING" in ast.unparse(block.test)
                   for n in ast.walk(block)}
    found = set()
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(parent + ([node.module] if node.module else []))
            subs = [f"{base}.{a.name}" for a in node.names]
            targets = [s for s in subs if s in modules] or [base]
        else:
            continue
        for target in targets:
            while target and target not in modules:   # `import a.b.c` depends on the module a.b.c
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def import_graph() -> dict[str, set[str]]:
    modules = _modules()
    return {name: (_imports(name, path, modules) if path else set()) for name, path in modules.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def test_there_are_no_import_cycles():
    graph = import_graph()
    assert len(graph) > 100 and sum(map(len, graph.values())) > 300   # the scan found the project
    assert _cycles(graph) == []


def test_a_cycle_would_be_found():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


# layer -> the layers it must not import
FORBIDDEN = {
    "xabsl.parser": ("xabsl.compiler", "xabsl.lang", "xabsl.lsp", "editor", "docs_gen", "xabsl.sim"),
    "xabsl.compiler": ("xabsl.lang", "xabsl.lsp", "editor", "docs_gen", "xabsl.sim", "xabsl.runtime"),
    "xabsl.lang": ("xabsl.lsp", "editor", "docs_gen", "xabsl.sim", "xabsl.parser.parse", "xabsl.parser.ast"),
    "xabsl.lsp": ("editor", "xabsl.parser.parse", "xabsl.parser.ast"),
    "editor": ("xabsl.lsp", "xabsl.parser.parse", "xabsl.parser.ast"),
    "docs_gen": ("editor", "xabsl.lsp", "xabsl.parser.parse", "xabsl.parser.ast"),
}


def test_dependencies_point_one_way():
    wrong = []
    for module, imports in import_graph().items():
        for layer, forbidden in FORBIDDEN.items():
            if module == layer or module.startswith(layer + "."):
                wrong += [f"{module} -> {i}" for i in sorted(imports)
                          if any(i == f or i.startswith(f + ".") for f in forbidden)]
    assert wrong == []
