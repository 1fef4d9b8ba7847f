"""No module of the package over 300 lines without a reason stated in its docstring (the house
rule of issue #21: a big room says why it is one room)."""

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "turboshaft"
MAX_LINES = 300


def test_every_big_module_says_why_it_is_one_room():
    unexplained = []
    for f in sorted(SRC.rglob("*.py")):
        n = len(f.read_text(encoding="utf-8").splitlines())
        if n <= MAX_LINES:
            continue
        doc = ast.get_docstring(ast.parse(f.read_text(encoding="utf-8"))) or ""
        if "Why one file" not in doc:
            unexplained.append(f"{f.relative_to(SRC)} ({n} lines)")
    assert unexplained == [], unexplained
