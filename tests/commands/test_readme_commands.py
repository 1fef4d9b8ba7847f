"""The README's command lines are the CLI's: every concrete one parses with the command line's
own parser (a renamed or dropped flag fails here, not in a newcomer's shell), and the quick ones
run as printed (outputs into a temporary folder)."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from turboshaft.cli import build_parser

README = Path(__file__).resolve().parents[2] / "README.md"
#: placeholders of the README's command lines and a value that stands for each
PLACEHOLDERS = {"N": "7"}


def readme_commands() -> list[str]:
    """Every ``turboshaft ...`` line of the README's code blocks, its comment cut off."""
    out = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", README.read_text(encoding="utf-8"), re.S):
        for line in block.splitlines():
            m = re.match(r"^(?:\S+:\s+)?(?:\.venv/bin/)?turboshaft\s+(.*)$", line.strip())
            if m:
                out.append(re.split(r"\s+#", m.group(1))[0].strip())
    return out


def concrete(cmd: str) -> bool:
    """A command as one types it, not a synopsis with [options], a|b choices or '...'."""
    return not (any(ch in cmd for ch in "[]|…") or "..." in cmd)


def _args(cmd: str) -> list[str]:
    return [PLACEHOLDERS.get(a, a) for a in shlex.split(cmd)]


def test_the_readme_shows_many_commands():
    cmds = readme_commands()
    assert len(cmds) >= 30 and sum(map(concrete, cmds)) >= 25


@pytest.mark.parametrize("cmd", [c for c in readme_commands() if concrete(c)])
def test_every_readme_command_line_parses(cmd):
    parser = build_parser()
    try:
        parser.parse_args(_args(cmd))
    except SystemExit as exc:                 # --help exits 0; a bad flag exits 2
        assert exc.code == 0, f"the README's `turboshaft {cmd}` does not parse"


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
