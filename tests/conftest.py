"""Shared test fixtures."""

from __future__ import annotations

import itertools
import os
import zlib

import pytest

from turboshaft.jit import cache_root

# The compiled kernels stay where `make venv` put them, for this process and every node and
# command it starts, whatever cache folder a test gives its models and data (TURBOSHAFT_CACHE):
# otherwise the first child after such a test compiles every kernel again (38 s), inside its first
# frame (a slave then reported "stale input" for what was its own work).
os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_root()))

_domain_counter = itertools.count()
# Domains 20-87 as 34 pairs (d, d + 1: a test may use the next one as "another domain"). Under
# pytest-xdist each worker owns a block of pairs, so two workers never meet; within a block, a
# session starts at an offset of its own (the run's id under xdist, else the PID), so two test
# runs on one machine (a fresh clone's beside a working copy's) seldom do either.
_PAIRS = 34
# A command a test runs without a domain picks a free one at random (turboshaft.ros.domain): here
# from the ids outside the pairs (10-19, 88-99), a share of them per worker, so that no pick lands
# on a domain another worker's test is about to use (its probe sees a domain empty until then).
_SPARE = [*range(10, 20), *range(88, 100)]


def _worker() -> tuple[int, int]:
    """(this pytest-xdist worker's index, the number of workers); (0, 1) without xdist."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")           # "gw0", "gw1", ... under xdist
    return (int(worker[2:]) if worker.startswith("gw") else 0), max(1, int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))


def _spare_range() -> str:
    index, workers = _worker()
    share = max(1, len(_SPARE) // workers)
    mine = _SPARE[(index % workers) * share:][:share] if workers <= len(_SPARE) else _SPARE
    # one contiguous run of ids: the larger piece of a share that straddles the gap between the two
    runs = [[d for d in mine if d < 20], [d for d in mine if d >= 88]]
    run = max(runs, key=len)
    return f"{run[0]}-{run[-1]}"


def _private_domain() -> int:
    index, workers = _worker()
    block = max(1, _PAIRS // workers)
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    base = zlib.crc32(run.encode()) if run else os.getpid() * 7
    pair = (index % workers) * block + (base + next(_domain_counter)) % block
    return 20 + 2 * pair


os.environ["TURBOSHAFT_DOMAIN_RANGE"] = _spare_range()     # each worker its own (not the controller's)


@pytest.fixture
def ros_domain_id() -> int:
    """A ROS_DOMAIN_ID private to one test, and the one after it (see _private_domain)."""
    return _private_domain()


@pytest.fixture(scope="session")
def ros_domain_id_session() -> int:
    """The same, for a session-scoped fixture (e.g. one recorded bag shared by several modules)."""
    return _private_domain()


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


#: the modules whose tests take longest together (a fixture of one to two minutes: the paper's ten
#: seeds, the colcon install tree), collected first: under pytest-xdist a module kept on one worker
#: (``--dist loadgroup``) then starts first, and the short tests fill the workers' ends. Collected in
#: path order, the ten seeds came among the last and the suite waited on them.
LONG_FIRST = ("tests/studies/test_cases.py", "tests/ros/test_colcon.py")


def pytest_collection_modifyitems(session, config, items):
    rank = {path: i for i, path in enumerate(LONG_FIRST)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::", 1)[0], len(LONG_FIRST)))    # stable: else as collected
