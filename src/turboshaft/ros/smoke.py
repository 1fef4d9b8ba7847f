"""Two-process check of the ROS 2 install: one process publishes EngineMeasurements, another
subscribes and prints what it received as JSON lines.

Used by ``turboshaft doctor`` and by the tests::

    python -m turboshaft.ros.smoke sub --count 5 --timeout 20
    python -m turboshaft.ros.smoke pub --count 5 --timeout 20 --seed 7

Run each in its own process with the same ``ROS_DOMAIN_ID``. The publisher waits until a
subscriber is matched, sends ``count`` frames whose values follow from ``--seed`` (see
:func:`frame_values`), then waits for the subscriber to go away. Exit codes: 0 done,
3 timed out.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

TOPIC = "/turboshaft/smoke/measurements"
FIELDS = ("altitude", "forward_speed", "ng_pct", "np_pct", "p3", "p44", "t44", "t45")


def frame_values(seed: int, index: int) -> dict[str, float]:
    """The values of frame ``index`` for a given seed: plausible, distinct, exactly representable."""
    base = {
        "altitude": 100.0, "forward_speed": 12.0, "ng_pct": 95.25, "np_pct": 100.0,
        "p3": 1.35e6, "p44": 3.0e5, "t44": 1050.5, "t45": 850.25,
    }
    return {k: v + 0.5 * index + 0.125 * seed for k, v in base.items()}


def _qos():
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)


def run_publisher(count: int, timeout: float, seed: int) -> int:
    import rclpy
    from turboshaft_interfaces.msg import EngineMeasurements

    rclpy.init()
    node = rclpy.create_node("turboshaft_smoke_pub")
    try:
        pub = node.create_publisher(EngineMeasurements, TOPIC, _qos())
        deadline = time.monotonic() + timeout
        while pub.get_subscription_count() == 0:
            if time.monotonic() > deadline:
                print("publisher: no subscriber matched before the timeout", file=sys.stderr)
                return 3
            rclpy.spin_once(node, timeout_sec=0.05)
        for i in range(count):
            msg = EngineMeasurements()
            msg.header.stamp.sec = i
            msg.header.frame_id = f"smoke-{seed}"
            for name, value in frame_values(seed, i).items():
                setattr(msg, name, value)
            pub.publish(msg)
            rclpy.spin_once(node, timeout_sec=0.02)
        # Reliable delivery needs the writer alive until the reader has everything.
        while pub.get_subscription_count() > 0 and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def run_subscriber(count: int, timeout: float) -> int:
    import rclpy
    from turboshaft_interfaces.msg import EngineMeasurements

    received: list[dict] = []

    def on_message(msg) -> None:
        row = {name: getattr(msg, name) for name in FIELDS}
        row["stamp_sec"] = msg.header.stamp.sec
        row["frame_id"] = msg.header.frame_id
        received.append(row)
        print(json.dumps(row), flush=True)

    rclpy.init()
    node = rclpy.create_node("turboshaft_smoke_sub")
    try:
        node.create_subscription(EngineMeasurements, TOPIC, on_message, _qos())
        deadline = time.monotonic() + timeout
        while len(received) < count and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        return 0 if len(received) >= count else 3
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m turboshaft.ros.smoke", description=__doc__.splitlines()[0])
    parser.add_argument("role", choices=("pub", "sub"))
    parser.add_argument("--count", type=int, default=5)
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.role == "pub":
        return run_publisher(args.count, args.timeout, args.seed)
    return run_subscriber(args.count, args.timeout)


if __name__ == "__main__":
    sys.exit(main())
