"""Choosing a ROS_DOMAIN_ID nobody else uses.

Two graphs on one domain mix their data silently (the slave of one estimates the other's
frames; both exit 0). Before anything is started, :func:`choose_domain` therefore checks the
domain: a probe process (rclpy in a clean environment, :mod:`turboshaft.ros.environment`)
joins it, waits for discovery and lists the nodes it sees. A domain with any node is refused
with their names; an automatic pick takes random domains until one is free.

The domain is the one asked for, else ``ROS_DOMAIN_ID`` from the environment, else an
automatic pick in 10-99, or in ``$TURBOSHAFT_DOMAIN_RANGE`` ("LO-HI": a lab's share of the
domains on a network others use too; the tests give each of their workers its own). Valid ids
are 0-101 (Fast DDS's default port mapping on Linux: 7400 + 250 x id must stay below the
ephemeral port range).

Run as a program (``python -m turboshaft.ros.domain probe ID SECONDS``) it is the probe and
prints the node names as JSON.
"""

from __future__ import annotations

import json
import os
import random
import subprocess
import sys

from turboshaft.errors import TurboshaftError
from turboshaft.ros.environment import ros_child_env

DOMAIN_MAX = 101
#: where an automatic pick looks, unless $TURBOSHAFT_DOMAIN_RANGE says otherwise (:func:`auto_range`)
AUTO_RANGE = (10, 99)
RANGE_ENV = "TURBOSHAFT_DOMAIN_RANGE"
#: how long the probe of an automatic pick listens [s]: it misses a node sitting on the domain
#: about one time in four (12 of the 46 below), and a random pick of 90 domains is seldom taken
PROBE_SECONDS = 1.5
#: how long the probe of a domain asked for by id (where a second graph is likely) listens [s]. A
#: new participant is mostly answered at once, else found at the sitting one's periodic
#: announcement (Fast DDS: every 3 s). Measured here, 46 probes of a node sitting on a domain: 32
#: found it within 0.06 s, the other 14 at 0.76-3.04 s. One probe of 3.5 s misses none of them;
#: the three fresh probes of 1.5 s it replaces took 5.9 s and missed about one time in 60
EXPLICIT_PROBE_SECONDS = 3.5


class DomainError(TurboshaftError, ValueError):
    """A ROS_DOMAIN_ID that is invalid or already in use."""


def validate(domain_id) -> int:
    """The domain id as an int, or a DomainError saying what is valid."""
    if isinstance(domain_id, str) and domain_id.strip().isdigit():
        d = int(domain_id.strip())
    elif isinstance(domain_id, int) and not isinstance(domain_id, bool):
        d = domain_id
    else:
        raise DomainError(f"ROS_DOMAIN_ID must be an integer 0-{DOMAIN_MAX}, got {domain_id!r}")
    if not 0 <= d <= DOMAIN_MAX:
        raise DomainError(f"ROS_DOMAIN_ID must be 0-{DOMAIN_MAX} (Fast DDS's ports on Linux), got {d}")
    return d


def auto_range() -> tuple[int, int]:
    """The ids an automatic pick takes from: ``$TURBOSHAFT_DOMAIN_RANGE`` ("LO-HI", both valid
    ids), else :data:`AUTO_RANGE`. A DomainError says what is wrong with a malformed one."""
    spec = os.environ.get(RANGE_ENV, "").strip()
    if not spec:
        return AUTO_RANGE
    lo, sep, hi = spec.partition("-")
    try:
        if not sep:
            raise DomainError("no '-'")
        lo_id, hi_id = validate(lo), validate(hi)
    except DomainError as exc:
        raise DomainError(f"{RANGE_ENV}={spec!r} must be LO-HI, two ROS_DOMAIN_IDs 0-{DOMAIN_MAX} ({exc})") from None
    if lo_id > hi_id:
        raise DomainError(f"{RANGE_ENV}={spec!r}: LO {lo_id} is above HI {hi_id}")
    return lo_id, hi_id


def nodes_on(domain_id: int, seconds: float = PROBE_SECONDS, probes: int = 1) -> list[str]:
    """Names of the ROS 2 nodes (or, failing their names, the topics) seen on ``domain_id``
    within ``seconds`` of discovery, by up to ``probes`` fresh probe processes; a domain is
    called free only when every probe found it empty (a probe shorter than the participants'
    announcement period, 3 s, can miss one: :data:`EXPLICIT_PROBE_SECONDS`)."""
    env = ros_child_env(validate(domain_id))
    for _ in range(probes):
        proc = subprocess.run([sys.executable, "-m", "turboshaft.ros.domain", "probe", str(domain_id), str(seconds)],
                              env=env, capture_output=True, text=True, timeout=seconds + 60)
        if proc.returncode != 0:
            raise DomainError(f"could not probe ROS_DOMAIN_ID={domain_id}: {proc.stderr.strip()[-400:]}")
        seen = json.loads(proc.stdout.strip().splitlines()[-1])
        if seen:
            return seen
    return []


def choose_domain(requested: int | None = None, log=print, seconds: float = PROBE_SECONDS, tries: int = 8,
                  explicit_seconds: float = EXPLICIT_PROBE_SECONDS) -> int:
    """A free domain: ``requested`` (probed for ``explicit_seconds``), else $ROS_DOMAIN_ID (the
    same), else a random free one (each pick probed for ``seconds``). Raises DomainError when
    the one asked for is in use (naming its nodes) or none is found."""
    if requested is None and os.environ.get("ROS_DOMAIN_ID", "").strip():
        requested = os.environ["ROS_DOMAIN_ID"].strip()
        origin = "ROS_DOMAIN_ID from the environment"
    else:
        origin = "--domain-id"
    if requested is not None:
        d = validate(requested)
        busy = nodes_on(d, explicit_seconds)
        if busy:
            raise DomainError(f"ROS_DOMAIN_ID={d} ({origin}) is in use: {', '.join(busy)}; "
                              "another graph there would mix its data with this one — choose another id")
        return d
    lo, hi = auto_range()
    rng = random.Random()
    for _ in range(tries):
        d = rng.randint(lo, hi)
        if not nodes_on(d, seconds):
            return d
        log(f"ROS_DOMAIN_ID={d} is in use; trying another")
    raise DomainError(f"no free ROS_DOMAIN_ID found in {tries} tries in {lo}-{hi}")


def _hidden(name: str) -> bool:
    """A hidden node (its name begins with an underscore, as ROS's tools hide them); a node whose
    name is not announced yet (DDS's ``_NODE_NAME_UNKNOWN_``) is not known to be hidden."""
    return name.startswith("_") and "_UNKNOWN_" not in name


def _probe(domain_id: int, seconds: float) -> None:
    import time

    import rclpy

    rclpy.init(domain_id=domain_id)
    # a leading underscore hides a node from `ros2 node list` (ROS convention); the probe is hidden,
    # and hidden nodes (a ros2 daemon `/_ros2cli_daemon_...`, a `ros2` command's `/_ros2cli_NNN`) do
    # not make a domain busy: they run no graph of their own
    node = rclpy.create_node(f"_turboshaft_domain_probe_{os.getpid()}")
    try:
        end = time.monotonic() + seconds
        seen: set[str] = set()
        topics: set[str] = set()
        extended = False
        while time.monotonic() < end or (not extended and topics and not seen):
            if time.monotonic() >= end:          # something is there but unnamed yet: wait for its name
                extended, end = True, time.monotonic() + 2.0
            rclpy.spin_once(node, timeout_sec=0.1)
            for name, ns in node.get_node_names_and_namespaces():
                if name != node.get_name() and not _hidden(name):
                    seen.add(f"{ns.rstrip('/')}/{name}")
            # node announcements can come late; the endpoints (discovered by DDS itself) do not:
            # every node publishes /rosout
            for info in node.get_publishers_info_by_topic("/rosout"):
                if info.node_name != node.get_name() and "_UNKNOWN_" not in info.node_name \
                        and not _hidden(info.node_name):
                    seen.add(f"{info.node_namespace.rstrip('/')}/{info.node_name}")
            # topics of participants whose names are not known yet (or not hidden): recomputed
            # each time, so that a hidden node's endpoint counts only until its name arrives
            topics = set()
            for topic, _types in node.get_topic_names_and_types():
                if topic in ("/rosout", "/parameter_events"):
                    continue
                ends = node.get_publishers_info_by_topic(topic) + node.get_subscriptions_info_by_topic(topic)
                if any(e.node_name != node.get_name() and not _hidden(e.node_name) for e in ends):
                    topics.add(topic)
        if not seen and node.get_publishers_info_by_topic("/rosout"):
            others = [i for i in node.get_publishers_info_by_topic("/rosout")
                      if i.node_name != node.get_name() and not _hidden(i.node_name)]
            if others:
                seen.add(f"{len(others)} node(s) whose names were not announced yet")
        found = sorted(seen) or ([f"unnamed participants on {', '.join(sorted(topics))}"] if topics else [])
        print(json.dumps(found))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "probe":
        _probe(int(sys.argv[2]), float(sys.argv[3]))
    else:
        print("usage: python -m turboshaft.ros.domain probe DOMAIN_ID SECONDS", file=sys.stderr)
        sys.exit(2)
