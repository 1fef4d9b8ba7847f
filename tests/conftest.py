"""Shared test fixtures."""

from __future__ import annotations

import itertools
import os

import pytest

from turboshaft.jit import cache_root

# The compiled kernels stay where `make venv` put them, for this process and every node and
# command it starts, whatever cache folder a test gives its models and data (TURBOSHAFT_CACHE):
# otherwise the first child after such a test compiles every kernel again (38 s), inside its first
# frame (a slave then reported "stale input" for what was its own work).
os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_root()))

_domain_counter = itertools.count()


@pytest.fixture
def ros_domain_id() -> int:
    """A ROS_DOMAIN_ID private to one test: spread by PID so parallel runs do not meet."""
    return 20 + (os.getpid() * 7 + next(_domain_counter)) % 70


@pytest.fixture(scope="session")
def ros_domain_id_session() -> int:
    """The same, for a session-scoped fixture (e.g. one recorded bag shared by several modules)."""
    return 20 + (os.getpid() * 7 + next(_domain_counter)) % 70


@pytest.fixture(scope="session")
def grid(tmp_path_factory):
    """The 121 x 64 grid, generated once per test session into a private cache folder."""
    import os

    from turboshaft.training.data import grid_data

    os.environ["TURBOSHAFT_CACHE"] = str(tmp_path_factory.mktemp("cache"))
    return grid_data(workers=2)


@pytest.fixture
def cli(capsys):
    """Run ``turboshaft ARGS`` in this process as the console script runs it: returns (exit code,
    stdout, stderr). An exception the command lets through fails the test (where a subprocess
    would print a traceback); argparse's own exits are caught as their codes."""
    from turboshaft.cli import main

    def run(*args: str) -> tuple[int, str, str]:
        capsys.readouterr()
        try:
            rc = main(list(args))
        except SystemExit as exc:   # argparse: usage errors exit 2
            rc = exc.code if isinstance(exc.code, int) else 1
        out, err = capsys.readouterr()
        return rc, out, err

    return run


def _sigint_default() -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.fixture
def ctrl_c_reaches_it():
    """``preexec_fn`` of a child a test will Ctrl-C: SIGINT back to its default, so that Python
    turns it into KeyboardInterrupt. A test run started in the background (``nohup make test &``)
    inherits SIGINT ignored, as the shell's background jobs do, and so would the child (both
    Ctrl-C tests failed so: the child never saw the signal)."""
    return _sigint_default
