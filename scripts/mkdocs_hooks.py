"""MkDocs hooks of the documentation site (mkdocs.yml): the generated reports and the changelog
join the site from where they live — ``reports/`` and ``CHANGELOG.md`` at the repository's
root — so the site links the files ``turboshaft report`` writes instead of keeping copies that
could drift from them."""

from __future__ import annotations

from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parents[1]
#: what joins the site: (a file or folder under the root, where it appears in the site)
LINKED = (("reports", "reports"), ("CHANGELOG.md", "changelog.md"))
#: generated files the site does not show (data for programs)
SKIPPED = {".json", ".parquet"}


def on_files(files, config):
    for source, target in LINKED:
        path = ROOT / source
        found = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for f in found:
            if f.suffix in SKIPPED:
                continue
            uri = target if path.is_file() else f"{target}/{f.relative_to(path).as_posix()}"
            files.append(File.generated(config, uri, abs_src_path=str(f)))
    return files
