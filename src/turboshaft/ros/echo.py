"""``turboshaft echo TOPIC``: print messages in the layout of ``ros2 topic echo`` (for machines
without the ros2 command line)."""

from __future__ import annotations

import sys
import time

from turboshaft.ros import qos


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
        elif isinstance(value, (list, tuple)):
            if value:
                lines.append(f"{pad}{name}:")
                lines.extend(f"{pad}- {v}" for v in value)
            else:
                lines.append(f"{pad}{name}: []")
        elif isinstance(value, bytes):
            lines.append(f"{pad}{name}: {value[0] if len(value) == 1 else list(value)}")
        elif isinstance(value, bool):
            lines.append(f"{pad}{name}: {'true' if value else 'false'}")
        elif isinstance(value, str):
            lines.append(f"{pad}{name}: {value if value else repr('')}")
        else:
            lines.append(f"{pad}{name}: {value}")
    return "\n".join(lines)


def run(topic: str, count: int | None = None, timeout: float | None = None, out=sys.stdout) -> int:
    import rclpy

    if topic not in qos.TOPICS:
        print(f"turboshaft echo: unknown topic {topic}; the project's topics: {', '.join(qos.TOPICS)}", file=sys.stderr)
        return 2
    type_name, profile = qos.TOPICS[topic]
    cls = qos.message_class(type_name)
    rclpy.init()
    node = rclpy.create_node("turboshaft_echo")
    seen = [0]

    def on_msg(msg) -> None:
        print(format_message(msg), file=out)
        print("---", file=out, flush=True)
        seen[0] += 1

    node.create_subscription(cls, topic, on_msg, profile)
    end = None if timeout is None else time.monotonic() + timeout
    try:
        while rclpy.ok() and (count is None or seen[0] < count) and (end is None or time.monotonic() < end):
            rclpy.spin_once(node, timeout_sec=0.1)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0 if (count is None or seen[0] >= count) else 3
