"""Environments for child processes that run rclpy from this virtual environment.

The ROS 2 wheels re-execute Python once with ``LD_LIBRARY_PATH`` set, guarded by the
variable ``_ROS_WHEELS_BOOTSTRAP_COMPLETE``. A child that inherits the guard but not the
library path cannot import rclpy, so children get a clean copy of the environment without
the guard and let the bootstrapper run again. No rclpy import here.

Children also get the project's Fast DDS profile (:data:`DISCOVERY_PROFILE`: a participant
announces itself every 0.5 s, not every 3 s, so that a node that missed another's first answer
finds it within half a second, not three), unless the caller's environment names its own.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

_BOOTSTRAP_GUARD = "_ROS_WHEELS_BOOTSTRAP_COMPLETE"
# Variables a ROS child process may take from its parent. Everything else is dropped.
_KEPT = (
    "HOME", "USER", "LOGNAME", "PATH", "LANG", "LC_ALL", "TMPDIR", "TERM",
    "ROS_LOG_DIR", "ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_STATIC_PEERS",
    "RMW_IMPLEMENTATION", "FASTRTPS_DEFAULT_PROFILES_FILE", "RCUTILS_LOGGING_BUFFERED_STREAM",
    "RCUTILS_CONSOLE_OUTPUT_FORMAT", "PYTHONPATH", "PYTHONUNBUFFERED", "COVERAGE_PROCESS_START",
    "NUMBA_CACHE_DIR",     # where the compiled kernels are (turboshaft.jit): a node must not compile them again
)
#: the Fast DDS profile the children run with unless FASTRTPS_DEFAULT_PROFILES_FILE names another
#: (Fast DDS 2.14 reads that variable, not FASTDDS_DEFAULT_PROFILES_FILE; the file says why)
DISCOVERY_PROFILE = Path(__file__).with_name("discovery.xml")


def ros_child_env(
    domain_id: int | None = None,
    *,
    localhost_only: bool = True,
    extra: Mapping[str, str] | None = None,
    base: Mapping[str, str] | None = None,
) -> dict[str, str]:
    """Return a clean environment for a child process that will use rclpy.

    ``domain_id`` sets ``ROS_DOMAIN_ID`` (0–101 on Linux with Fast DDS's default ports);
    ``localhost_only`` keeps discovery on this host unless the caller's environment chose a range
    (``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`` for two computers); ``extra`` overrides anything.
    """
    source = os.environ if base is None else base
    env = {k: source[k] for k in _KEPT if k in source}
    env.setdefault("HOME", tempfile.gettempdir())  # rcutils needs a logging directory
    env.setdefault("PATH", "/usr/bin:/bin")
    env["PYTHONUNBUFFERED"] = "1"
    if domain_id is not None:
        if not 0 <= int(domain_id) <= 101:
            raise ValueError(f"ROS_DOMAIN_ID must be in 0..101, got {domain_id}")
        env["ROS_DOMAIN_ID"] = str(int(domain_id))
    if localhost_only:
        env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(DISCOVERY_PROFILE))
    if extra:
        env.update(extra)
    env.pop(_BOOTSTRAP_GUARD, None)
    return env


def inspect_hint(env: Mapping[str, str]) -> str:
    """How to point the ROS tools at the nodes started with ``env``, and how to widen discovery."""
    rng = env.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET")
    hint = (f"inspect from another shell with ROS_DOMAIN_ID={env.get('ROS_DOMAIN_ID', '0')} "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE={rng} (then ros2 daemon start; ros2 node list)")
    if rng == "LOCALHOST":
        hint += "; discovery stays on this machine: export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET first for two computers"
    return hint
