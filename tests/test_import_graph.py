"""The package's import graph: no cycles, and no layer imports a higher one.

Layers (low to high): the core (physics, learning, estimation, the adaptive model: everything
but the three below) <- ``ros`` and ``experiments`` (adapters and studies) <- ``commands`` and
``cli``. Every import counts, also those inside functions: a lazy import is still a
dependency. The checker is tested on a small tree with a cycle and an upward import first.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
UPPER = {"ros": 1, "experiments": 1, "commands": 2, "cli": 2}


def modules(root: Path, package: str) -> dict[str, Path]:
    out = {}
    for f in (root / package).rglob("*.py"):
        parts = f.relative_to(root).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = f
    return out


def imports(mods: dict[str, Path], package: str) -> dict[str, set[str]]:
    graph = {}
    for name, f in mods.items():
        pkg = name if f.name == "__init__.py" else name.rsplit(".", 1)[0]
        deps = set()
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                for a in node.names:
                    sub = f"{target}.{a.name}"
                    deps.add(sub if sub in mods else target)
        graph[name] = {d for d in deps if d in mods and d != name and d.split(".")[0] == package}
    return graph


def layer(name: str) -> int:
    parts = name.split(".")
    return UPPER.get(parts[1], 0) if len(parts) > 1 else 0


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return out


def upward(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    return sorted((a, b) for a, deps in graph.items() for b in deps if layer(b) > layer(a))


def test_the_checker_finds_a_cycle_and_an_upward_import(tmp_path):
    pkg = tmp_path / "toy"
    (pkg / "experiments").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from toy import b\n")
    (pkg / "b.py").write_text("from toy.a import f\nfrom . import c\n")
    (pkg / "c.py").write_text("from toy.experiments import study\n")
    (pkg / "experiments" / "__init__.py").write_text("")
    (pkg / "experiments" / "study.py").write_text("import toy.c\n")
    g = imports(modules(tmp_path, "toy"), "toy")
    assert sorted(cycles(g)) == [["toy.a", "toy.b"], ["toy.c", "toy.experiments.study"]]
    assert upward(g) == [("toy.c", "toy.experiments.study")]


def test_turboshaft_has_no_import_cycle_and_no_upward_import():
    g = imports(modules(SRC, "turboshaft"), "turboshaft")
    assert len(g) > 60                                       # the whole package was read
    assert cycles(g) == [], cycles(g)
    assert upward(g) == [], upward(g)
