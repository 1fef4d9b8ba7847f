"""The topic names of the node graph, in one place (no rclpy here, so the launcher and the bag
readers can use them). Their types and QoS are in :mod:`.qos`.

The names below are the full names in the root namespace. The nodes use them relative
(:func:`relative`: ``engine/measurements``), as ROS nodes do, so that a namespace
(``--ros-args -r __ns:=/engine1``, ``launch --namespace /engine1``) moves a whole graph to
``/engine1/engine/measurements`` and two engines' graphs share a domain apart; ``/clock`` and
``/diagnostics`` stay global (one clock; the diagnostics aggregator's topic, each status named by
its node's full name).
"""

from __future__ import annotations

CLOCK = "/clock"
MEASUREMENTS = "/engine/measurements"
STATE = "/engine/state"
HEALTH = "/adaptive/health"
OUTPUT = "/adaptive/output"
DIAGNOSTICS = "/diagnostics"
#: the recorder's progress (frames of which it holds every topic); not recorded
PROGRESS = "/recorder/progress"
#: topics that carry one message per frame
PER_FRAME = (CLOCK, MEASUREMENTS, STATE, HEALTH, OUTPUT)
#: what the host publishes
HOST = (CLOCK, MEASUREMENTS, STATE)
#: topics every namespace shares
GLOBAL = (CLOCK, DIAGNOSTICS)


def relative(topic: str) -> str:
    """The name a node uses for ``topic``: relative to its namespace, or global."""
    return topic if topic in GLOBAL else topic.lstrip("/")


def namespaced(namespace: str, topic: str) -> str:
    """The full name of ``topic`` for a node in ``namespace`` ("" or "/": the root)."""
    ns = normalize_namespace(namespace)
    return topic if topic in GLOBAL or ns == "/" else ns + topic


def normalize_namespace(namespace: str | None) -> str:
    """``namespace`` as ROS writes it ("/", "/engine1"); ValueError for a name ROS refuses
    (tokens of letters, digits and underscores, none starting with a digit)."""
    ns = "/" + (namespace or "").strip("/")
    for token in ns.strip("/").split("/") if ns != "/" else []:
        if not token or not (token[0].isalpha() or token[0] == "_") or not all(c.isalnum() or c == "_" for c in token):
            raise ValueError(f"namespace {namespace!r}: each part letters, digits and _, not starting with a digit")
    return ns
