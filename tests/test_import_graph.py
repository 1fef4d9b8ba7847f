"""The package's import graph: no cycles, and no layer imports a higher one.

Layers (low to high): the core (physics, learning, estimation, the adaptive model: everything
not named below) <- ``evaluation`` and ``parallel`` (figures of merit, the paper's numbers; the
executor) <- ``ros`` (the nodes: they read only what lies below) <- ``training`` <- ``studies``
<- ``reports`` and ``bench`` <- ``commands`` <- ``cli``. Every import counts, also those inside
functions: a lazy import is still a dependency. ROS client libraries (rclpy, the message
packages) are imported only under ``ros/``, at any depth. The checker is tested on a small
tree with a cycle, an upward import and a stray rclpy import first.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
UPPER = {"evaluation": 1, "parallel": 1, "ros": 2, "training": 3, "studies": 4, "reports": 5, "bench": 5,
         "commands": 6, "cli": 7}
#: what only ``ros/`` may import (the ROS 2 client library and the message packages)
ROS_ONLY = ("rclpy", "rosidl_runtime_py", "turboshaft_interfaces", "builtin_interfaces", "diagnostic_msgs",
            "rcl_interfaces", "rosgraph_msgs", "std_msgs", "mcap_ros2")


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


def ros_imports(mods: dict[str, Path]) -> list[tuple[str, str]]:
    """(module, imported ROS package) for every import of :data:`ROS_ONLY` outside ``ros/``."""
    out = []
    for name, f in mods.items():
        if name.split(".")[1:2] == ["ros"]:
            continue
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            out += [(name, n) for n in names if n.split(".")[0] in ROS_ONLY]
    return sorted(out)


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


def test_the_checker_finds_a_cycle_an_upward_import_and_a_stray_rclpy(tmp_path):
    pkg = tmp_path / "toy"
    for sub in ("studies", "ros", "bench"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from toy import b\n")
    (pkg / "b.py").write_text("from toy.a import f\nfrom . import c\n")
    (pkg / "c.py").write_text("from toy.studies import study\n")
    (pkg / "studies" / "study.py").write_text("import toy.c\n")
    (pkg / "ros" / "node.py").write_text("import rclpy\ndef g():\n    from toy.studies import study\n")
    (pkg / "bench" / "graph.py").write_text("def h():\n    import rclpy.node\n    from turboshaft_interfaces.msg import X\n")
    g = imports(modules(tmp_path, "toy"), "toy")
    assert sorted(cycles(g)) == [["toy.a", "toy.b"], ["toy.c", "toy.studies.study"]]
    assert upward(g) == [("toy.c", "toy.studies.study"), ("toy.ros.node", "toy.studies.study")]
    assert ros_imports(modules(tmp_path, "toy")) == [("toy.bench.graph", "rclpy.node"),
                                                     ("toy.bench.graph", "turboshaft_interfaces.msg")]


def test_turboshaft_has_no_import_cycle_and_no_upward_import():
    g = imports(modules(SRC, "turboshaft"), "turboshaft")
    assert len(g) > 60                                       # the whole package was read
    assert cycles(g) == [], cycles(g)
    assert upward(g) == [], upward(g)


def test_only_ros_imports_the_ros_client_library():
    assert ros_imports(modules(SRC, "turboshaft")) == []
