"""The design notes under docs/design/: every page a module names exists, every page is in the
index and is named by some module (the reasoning moved out of the code stays reachable from it)."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "docs" / "design"


def _named_in_code() -> dict[str, list[str]]:
    named: dict[str, list[str]] = {}
    for f in sorted((ROOT / "src" / "turboshaft").rglob("*.py")):
        for page in re.findall(r"docs/design/([\w.-]+\.md)", f.read_text(encoding="utf-8")):
            named.setdefault(page, []).append(str(f.relative_to(ROOT)))
    return named


def test_every_page_a_module_names_exists():
    missing = {p: where for p, where in _named_in_code().items() if not (DESIGN / p).is_file()}
    assert missing == {}


def test_every_page_is_indexed_and_named_by_the_code():
    pages = {p.name for p in DESIGN.glob("*.md")} - {"index.md"}
    index = (DESIGN / "index.md").read_text(encoding="utf-8")
    assert {p for p in pages if f"({p})" not in index} == set()
    named = _named_in_code()
    assert {p for p in pages if p not in named} == set()


def test_links_between_pages_resolve():
    broken = []
    for page in DESIGN.glob("*.md"):
        for target in re.findall(r"\]\(([\w.-]+\.md)(?:#[\w-]+)?\)", page.read_text(encoding="utf-8")):
            if not (DESIGN / target).is_file():
                broken.append(f"{page.name} -> {target}")
    assert broken == []
