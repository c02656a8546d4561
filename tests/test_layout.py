"""The repository's layout rules (README, "Layout"), read from the sources with ``ast``: no Python file
over 600 lines, no import circle between the project's modules (a package's ``__init__`` and its own
submodules included; imports under ``if TYPE_CHECKING:`` never run and do not count), and no private
name (one leading underscore) of one module imported or read by another.

An import edge is what a statement names: ``from a.b import c`` is an edge to ``a.b.c`` when that is a
module and to ``a.b`` (its ``__init__`` when a package) otherwise; ``import a.b`` to ``a.b``. The
package a submodule sits in is not an edge of its own: Python imports it first, but a package that
imports its submodules to re-export them is the ordinary layout, not a circle.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("pipeline", "stages", "schemas", "domain", "dataset", "graspnet", "tools", "bench", "tests")
MAX_LINES = 600


def modules(root: Path = ROOT) -> dict[str, Path]:
    """{dotted module name: file} of every Python file under the project's top-level packages."""
    out = {}
    for top in PACKAGES:
        for f in sorted((root / top).rglob("*.py")):
            if "__pycache__" in f.parts:
                continue
            rel = f.relative_to(root).with_suffix("")
            parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
            out[".".join(parts)] = f
    return out


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip |= {id(n) for n in ast.walk(node)}
    return skip


def imports(name: str, path: Path, mods: dict[str, Path]) -> list[tuple[str, str | None]]:
    """The project modules ``name`` imports: (module, the name taken from it, or None for a module)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    skip = _type_checking_nodes(tree)
    out: list[tuple[str, str | None]] = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out += [(a.name, None) for a in node.names if a.name in mods]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                parts = parts[: len(parts) - node.level + 1]
                base = ".".join(parts + ([base] if base else []))
            for a in node.names:
                if f"{base}.{a.name}" in mods:
                    out.append((f"{base}.{a.name}", None))
                elif base in mods:
                    out.append((base, a.name))
    return out


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for start in sorted(edges):
        if start in index:
            continue
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
    return found


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_uses(name: str, path: Path, mods: dict[str, Path]) -> list[str]:
    """Private names of other project modules that ``name`` imports or reads as ``module._name``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    found = [f"from {m} import {n}" for m, n in imports(name, path, mods) if n and _private(n) and m != name]
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            aliases.update({(a.asname or a.name): a.name for a in node.names if a.name in mods})
        elif isinstance(node, ast.ImportFrom) and node.module:
            aliases.update({(a.asname or a.name): f"{node.module}.{a.name}" for a in node.names
                            if f"{node.module}.{a.name}" in mods})
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            owner = aliases.get(ast.unparse(node.value))
            if owner and owner != name:
                found.append(f"{owner}.{node.attr}")
    return sorted(set(found))


def test_rules_by_hand(tmp_path):
    # a tiny tree: p/__init__ imports p.a, p.a imports p (a circle), p.b reads p.a's private name
    (tmp_path / "pipeline").mkdir()
    (tmp_path / "pipeline" / "__init__.py").write_text("from pipeline.a import f\n")
    (tmp_path / "pipeline" / "a.py").write_text("from pipeline import g\ndef f(): pass\n_x = 1\n")
    (tmp_path / "pipeline" / "b.py").write_text(
        "import pipeline.a as a\nfrom typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import pipeline.c\n"
        "y = a._x\n")
    (tmp_path / "pipeline" / "c.py").write_text("from pipeline.b import y\nfrom pipeline.a import _x\n")
    mods = modules(tmp_path)
    assert set(mods) == {"pipeline", "pipeline.a", "pipeline.b", "pipeline.c"}
    edges = {m: {t for t, _ in imports(m, f, mods)} for m, f in mods.items()}
    assert edges == {"pipeline": {"pipeline.a"}, "pipeline.a": {"pipeline"}, "pipeline.b": {"pipeline.a"},
                     "pipeline.c": {"pipeline.b", "pipeline.a"}}  # b's TYPE_CHECKING import is no edge
    assert circles(edges) == [["pipeline", "pipeline.a"]]
    assert private_uses("pipeline.b", mods["pipeline.b"], mods) == ["pipeline.a._x"]
    assert private_uses("pipeline.c", mods["pipeline.c"], mods) == ["from pipeline.a import _x"]


def test_no_file_over_600_lines():
    long = {str(f.relative_to(ROOT)): n for f in modules().values() if (n := len(f.read_text().splitlines())) > MAX_LINES}
    assert not long, f"files over {MAX_LINES} lines: {long}"


def test_no_import_circle():
    mods = modules()
    edges = {m: {t for t, _ in imports(m, f, mods)} for m, f in mods.items()}
    assert circles(edges) == []


def test_no_private_name_crosses_a_module():
    mods = modules()
    uses = {m: u for m, f in mods.items() if (u := private_uses(m, f, mods))}
    assert not uses, f"private names used across modules: {uses}"


def test_each_stage_declares_the_code_it_imports():
    """A stage's fingerprint and its dvc.yaml deps hash its declared ``code`` and the core folders; a
    project module it imports (directly or not) from outside them would change its output unnoticed."""
    from pipeline.stage import CORE_CODE
    from stages import ORDER, get_stage

    mods = modules()
    edges = {m: {t for t, _ in imports(m, f, mods)} for m, f in mods.items()}
    for name in ORDER:
        covered = [*CORE_CODE, *get_stage(name).code]
        start = f"stages.{name}"
        seen, todo = {start}, [start]
        while todo:
            for t in edges[todo.pop()] - seen:
                seen.add(t)
                todo.append(t)
        files = {str(mods[m].relative_to(ROOT)) for m in seen}
        missing = sorted(f for f in files if not any(f == c or f.startswith(f"{c}/") for c in covered))
        assert not missing, f"{name} imports code it does not declare: {missing}"
