"""Round-trip timing of the slave node: an echo node (the graph's cost with no estimator
behind it) and lockstep frames sent to a slave process and timed until each estimate comes
back — what ``turboshaft bench ros`` measures (rclpy lives here, not in the benchmark).

Run the echo node: ``python -m turboshaft.ros.latency echo``
"""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np

from turboshaft.ros import topics
from turboshaft.signals import FRAME_DT


def echo_main() -> int:
    """The baseline slave: answers each frame at once with an empty estimate stamped like it
    (``python -m turboshaft.ros.latency echo``) — what the node graph costs with no
    estimator and no onboard model behind it."""
    from turboshaft_interfaces.msg import EngineMeasurements, HealthEstimate

    from turboshaft.ros import qos
    from turboshaft.ros.lifecycle import run_node

    def make():
        import rclpy

        node = rclpy.create_node("adaptive_model")
        pub = node.create_publisher(HealthEstimate, topics.HEALTH, qos.FRAMES)

        def on_frame(m):
            out = HealthEstimate(method="echo")
            out.header = m.header
            pub.publish(out)

        node.create_subscription(EngineMeasurements, topics.MEASUREMENTS, on_frame, qos.FRAMES)
        return node

    return run_node(make)


def lockstep(domain: int, frames: list, slave_cmd: list[str], warm: int = 20) -> dict:
    """Start ``slave_cmd``, send ``frames`` in lockstep (each from the callback of the last
    estimate, as the host does) and time every round trip after the first ``warm``."""
    import rclpy
    from rclpy.task import Future
    from turboshaft_interfaces.msg import EngineMeasurements, HealthEstimate

    from turboshaft.ros import convert, qos
    from turboshaft.ros.environment import ros_child_env
    from turboshaft.ros.graph import wait_for_slave
    from turboshaft.ros.launch import rss_mib

    slave = subprocess.Popen(slave_cmd, env=ros_child_env(domain), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    rclpy.init(domain_id=domain)
    node = rclpy.create_node("bench_ros")
    got: dict[int, tuple[float, float]] = {}
    sent: dict[int, float] = {}
    done = Future()
    start = {}

    def send(i: int) -> None:
        if i == warm:
            start["t"] = time.perf_counter()
        sent[i] = time.perf_counter()
        pub.publish(convert.measurements_msg(frames[i], convert.stamp(i, FRAME_DT)))

    def on_estimate(m) -> None:
        i = round(convert.stamp_seconds(m.header.stamp) * 20)
        got.setdefault(i, (time.perf_counter(), m.compute_time))
        if sent and i == len(sent) - 1:
            if len(sent) < len(frames):
                send(len(sent))
            elif not done.done():
                done.set_result(True)

    node.create_subscription(HealthEstimate, topics.HEALTH, on_estimate, qos.FRAMES)
    pub = node.create_publisher(EngineMeasurements, topics.MEASUREMENTS, qos.FRAMES)
    try:
        if not wait_for_slave(node, pub):
            raise RuntimeError("no slave answered on /adaptive/health within 30 s")
        send(0)
        rclpy.spin_until_future_complete(node, done, timeout_sec=5.0 + FRAME_DT * len(frames))
        if "t" not in start:             # stalled in the warm-up: nothing to time (after it: frames_lost says so)
            raise RuntimeError(f"the lockstep stalled in its warm-up: frame {len(sent) - 1} of {len(frames)} got no "
                               f"answer within {5.0 + FRAME_DT * len(frames):.0f} s (the slave lost it, or another "
                               f"graph shares ROS_DOMAIN_ID={domain})")
        wall = time.perf_counter() - start["t"]
        timed = [i for i in sent if i >= warm]
        lat = np.array([(got[i][0] - sent[i]) * 1e3 for i in timed if i in got])
        est = np.array([got[i][1] * 1e6 for i in got])
        return {"latency_ms": {"median": float(np.median(lat)), "p99": float(np.percentile(lat, 99)),
                               "max": float(lat.max()), "frames": len(lat)},
                "estimator_us": {"median": float(np.median(est)), "p99": float(np.percentile(est, 99))},
                "frames_per_s": len(lat) / wall,
                "frames_lost": len(timed) - len(lat) + sum(1 for i in sent if i < warm and i not in got),
                "slave_rss_mib": rss_mib(slave.pid)}
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        slave.send_signal(2)
        try:
            slave.wait(timeout=20)
        except subprocess.TimeoutExpired:
            slave.kill()
            slave.wait()


if __name__ == "__main__" and sys.argv[1:] == ["echo"]:
    sys.exit(echo_main())
