"""Shared test fixtures."""

from __future__ import annotations

import itertools
import os

import pytest

_domain_counter = itertools.count()


@pytest.fixture
def ros_domain_id() -> int:
    """A ROS_DOMAIN_ID private to one test: spread by PID so parallel runs do not meet."""
    return 20 + (os.getpid() * 7 + next(_domain_counter)) % 70


@pytest.fixture(scope="module")
def ros_domain_id_module() -> int:
    """The same, for a module-scoped fixture (e.g. one recorded bag shared by a module's tests)."""
    return 20 + (os.getpid() * 7 + next(_domain_counter)) % 70


@pytest.fixture(scope="session")
def grid(tmp_path_factory):
    """The 121 x 64 grid, generated once per test session into a private cache folder."""
    import os

    from turboshaft.training.data import grid_data

    os.environ["TURBOSHAFT_CACHE"] = str(tmp_path_factory.mktemp("cache"))
    return grid_data(workers=2)
