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
