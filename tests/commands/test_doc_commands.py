"""The command lines of the README and the documentation site (docs/) are the CLI's: every
concrete one parses with the command line's own parser (a renamed or dropped flag fails here, not
in a newcomer's shell), the quick ones run as printed (outputs into a temporary folder), and the
README's tour runs as printed through a shell with only the README's set-up done."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from turboshaft.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
#: every page whose command lines are checked: the README and the site's pages
PAGES = [README, *sorted((ROOT / "docs").rglob("*.md"))]
#: placeholders of the README's command lines and a value that stands for each
PLACEHOLDERS = {"N": "7"}


def page_commands(page: Path) -> list[str]:
    """Every ``turboshaft ...`` line of a page's code blocks, its comment cut off."""
    out = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", page.read_text(encoding="utf-8"), re.S):
        for line in block.splitlines():
            m = re.match(r"^(?:\S+:\s+)?(?:\.venv/bin/)?turboshaft\s+(.*)$", line.strip())
            if m:
                out.append(re.split(r"\s+#", m.group(1))[0].strip())
    return out


def readme_commands() -> list[str]:
    """Every command line of the README and the site's pages, each once, in page order."""
    return list(dict.fromkeys(c for page in PAGES for c in page_commands(page)))


def concrete(cmd: str) -> bool:
    """A command as one types it, not a synopsis with [options], a|b choices or '...'."""
    return not (any(ch in cmd for ch in "[]|…") or "..." in cmd)


def _args(cmd: str) -> list[str]:
    return [PLACEHOLDERS.get(a, a) for a in shlex.split(cmd)]


def test_the_pages_show_many_commands():
    cmds = readme_commands()
    assert len(cmds) >= 40 and sum(map(concrete, cmds)) >= 35
    assert len(page_commands(README)) >= 5


@pytest.mark.parametrize("cmd", [c for c in readme_commands() if concrete(c)])
def test_every_readme_command_line_parses(cmd):
    parser = build_parser()
    try:
        parser.parse_args(_args(cmd))
    except SystemExit as exc:                 # --help exits 0; a bad flag exits 2
        assert exc.code == 0, f"the documentation's `turboshaft {cmd}` does not parse"


QUICK = [c for c in readme_commands() if concrete(c) and c.split()[0] == "trim"] + [
    c for c in readme_commands() if concrete(c) and c.startswith("simulate --fuel fig9")][:1]
#: the slow README commands, run with small sizes: (how the line starts, what is swapped for what)
SMALL = {
    "case --scenario examples/": {"examples/": f"{README.parent}/examples/"},
    "case --scenario": {"--method all": "--method mrr", "--seeds 5": "--seeds 1"},
    "study --cases 300 --seeds 3": {"--cases 300": "--cases 2", "--seeds 3": "--seeds 1 --serial --out s",
                                    "--methods mrr,mrr-paper,bpnn,ekf": "--methods mrr,ekf"},
    "simulate --scenario accel": {},
    "launch --scenario fig7 --method ekf": {"--scenario fig7": "--scenario fig6"},
}


def _small(cmd: str) -> str | None:
    for start, swaps in SMALL.items():
        if cmd.startswith(start):
            for a, b in swaps.items():
                cmd = cmd.replace(a, b)
            return cmd
    return None


SLOW = [s for s in (_small(c) for c in readme_commands() if concrete(c)) if s]


@pytest.mark.slow
@pytest.mark.parametrize("cmd", QUICK)
def test_the_quick_readme_commands_run_as_printed(cmd, tmp_path):
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", *_args(cmd)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]


def test_the_slow_readme_commands_have_small_versions():
    assert len(SLOW) >= len(SMALL)       # each still in the README (a renamed one drops out here)


@pytest.mark.slow
@pytest.mark.parametrize("cmd", SLOW)
def test_the_slow_readme_commands_run_with_small_sizes(cmd, tmp_path):
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", *_args(cmd)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, (cmd, r.stderr[-2000:])


def readme_tour() -> list[str]:
    """The README's shell lines in order: activating the venv, then every concrete command."""
    out = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", README.read_text(encoding="utf-8"), re.S):
        for line in block.splitlines():
            line = line.strip()
            if line.startswith("source ") or (line.startswith("turboshaft ") and concrete(line[11:])):
                out.append(line)
    return out


@pytest.mark.slow
@pytest.mark.ros
def test_the_readme_tour_runs_as_printed_in_a_new_shell(tmp_path):
    """A new shell in a checkout where only ``make`` was run (here: the venv and examples/
    beside an empty folder), the README's lines typed one after another."""
    venv = ROOT / ".venv"
    if not (venv / "bin" / "activate").is_file():
        pytest.skip("no .venv: make builds it")
    (tmp_path / ".venv").symlink_to(venv)
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    lines = readme_tour()
    assert lines[0] == "source .venv/bin/activate" and len(lines) >= 6
    env = {"HOME": os.environ.get("HOME", str(tmp_path)), "PATH": "/usr/local/bin:/usr/bin:/bin",
           "ROS_LOG_DIR": str(tmp_path / "ros_log"), "LANG": "C.UTF-8",
           "TURBOSHAFT_DOMAIN_RANGE": os.environ["TURBOSHAFT_DOMAIN_RANGE"]}     # this test worker's share
    r = subprocess.run(["bash", "-c", "set -e\n" + "\n".join(lines)], cwd=tmp_path, env=env, capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, (r.stdout[-2000:], r.stderr[-2000:])
    assert "E1_max 1.2" in r.stdout and "isolated as T45 bias" in r.stdout
    assert (tmp_path / "out" / "fig7.png").stat().st_size > 10_000 and (tmp_path / "bags" / "fig7.mcap").is_file()
