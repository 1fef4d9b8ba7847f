"""``turboshaft echo TOPIC``: print messages as ``ros2 topic echo`` does (for machines without
the ros2 command line): block YAML, nested messages indented, sequences as ``- item`` lines,
every scalar as PyYAML writes it (ros2's own writer), so that a byte field is a quoted escape
(``level: "\\0"``), a string that reads as a number or a boolean is quoted (``value: '63'``), an
empty string ``''``, NaN and infinity ``.nan`` and ``.inf``."""

from __future__ import annotations

import sys
import time

from turboshaft.ros import qos


def _scalar(value) -> str:
    """One scalar as YAML: a byte (rosidl's ``bytes`` of length one) as the character it holds,
    as ros2 shows it; a document's end marker dropped."""
    import yaml

    if isinstance(value, (bytes, bytearray)):
        value = bytes(value).decode("latin-1")
    elif hasattr(value, "item") and not isinstance(value, (list, tuple)):
        value = value.item()                      # a numpy scalar out of an array field
    text = yaml.dump(value, allow_unicode=True, width=sys.maxsize, default_flow_style=False)
    return text.removesuffix("\n...\n").removesuffix("\n")


def format_message(msg, indent: int = 0) -> str:
    """YAML-like text of a message, as ``ros2 topic echo`` prints it."""
    lines = []
    pad = "  " * indent
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        if hasattr(value, "get_fields_and_field_types"):
            lines.append(f"{pad}{name}:")
            lines.append(format_message(value, indent + 1))
        elif isinstance(value, (list, tuple)) and value and hasattr(value[0], "get_fields_and_field_types"):
            lines.append(f"{pad}{name}:")
            for item in value:
                body = format_message(item, 0).split("\n")
                lines.append(f"{pad}- {body[0]}")
                lines.extend(f"{pad}  {ln}" for ln in body[1:])
        elif isinstance(value, (list, tuple)) or (hasattr(value, "ndim") and getattr(value, "ndim", 0) == 1):
            if len(value):
                lines.append(f"{pad}{name}:")
                lines.extend(f"{pad}- {_scalar(v)}" for v in value)
            else:
                lines.append(f"{pad}{name}: []")
        else:
            lines.append(f"{pad}{name}: {_scalar(value)}")
    return "\n".join(lines)


def run(topic: str, count: int | None = None, timeout: float | None = None, out=sys.stdout,
        domain_id: int | None = None) -> int:
    """Print ``topic``'s messages until ``count`` arrived or ``timeout`` [s] passed (on
    ``domain_id``, default $ROS_DOMAIN_ID). 0 when done, 2 on a bad topic, 3 when fewer than
    ``count`` arrived (said on stderr); SIGINT and SIGTERM end it quietly. Only messages sent
    from now on, as ``ros2 topic echo`` shows them (every topic is volatile: :mod:`turboshaft.ros.qos`)."""
    import signal

    import rclpy
    from rclpy.signals import SignalHandlerOptions

    if topic not in qos.TOPICS:
        print(f"turboshaft echo: unknown topic {topic}; the project's topics: {', '.join(qos.TOPICS)}", file=sys.stderr)
        return 2
    type_name, profile = qos.TOPICS[topic]
    cls = qos.message_class(type_name)
    # SIGINT and SIGTERM only ask the loop to stop, and it ends between two spins: rclpy's own
    # handlers shut the context down wherever the spin was, and rcl then refused the executor's
    # guard condition ("rcl_shutdown() was called"): a traceback for a quiet end (seen once, in a
    # fresh clone's make test, 2026-12-25; not in six tries by hand)
    stop: list[int] = []
    rclpy.init(domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
    old = {s: signal.signal(s, lambda signum, frame: stop.append(signum)) for s in (signal.SIGINT, signal.SIGTERM)}
    node = rclpy.create_node("turboshaft_echo")
    seen = [0]

    def on_msg(msg) -> None:
        print(format_message(msg), file=out)
        print("---", file=out, flush=True)
        seen[0] += 1

    node.create_subscription(cls, topic, on_msg, profile)
    end = None if timeout is None else time.monotonic() + timeout
    try:
        while not stop and (count is None or seen[0] < count) and (end is None or time.monotonic() < end):
            rclpy.spin_once(node, timeout_sec=0.1)
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        node.destroy_node()
        rclpy.try_shutdown()
    if count is None or seen[0] >= count:
        return 0
    import os

    where = domain_id if domain_id is not None else os.environ.get("ROS_DOMAIN_ID", "0 (the default)")
    print(f"turboshaft echo: {seen[0]} of {count} message(s) on {topic} on ROS_DOMAIN_ID={where}"
          + (f" within {timeout:g} s" if timeout is not None else "") + "; is the graph running there? "
          "(turboshaft launch prints the domain it picked; give it here with --domain-id)", file=sys.stderr)
    return 3
