"""``turboshaft bench ros``: the node graph's timing and memory.

* latency: a measurement frame published by this process to the slave (a separate process)
  until its estimate arrives back here — a round trip, so an upper bound on publication of
  the frame to publication of its estimate (target p99 <= 2.5 ms); the slave's own estimator
  time is reported beside it;
* lockstep frame rate: each frame sent from the callback of the last estimate, as the host
  does, none lost (target >= 600/s);
* resident memory of host, slave and recorder during a lockstep Fig. 7 run.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np

from turboshaft.ros import topics


def _frames(n: int) -> list[dict]:
    from turboshaft.control.scenario import get
    from turboshaft.plant import Plant

    p = Plant(get("fig7"))
    return [p.frame.measurements] + [f.measurements for f, _ in zip(p.run(), range(n - 1))]


def _echo_main() -> int:
    """The baseline slave: answers each frame at once with an empty estimate stamped like it
    (``python -m turboshaft.experiments.bench_ros echo``) — what the node graph costs with no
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


def _lockstep(domain: int, frames: list, slave_cmd: list[str], warm: int = 20) -> dict:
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
        pub.publish(convert.measurements_msg(frames[i], convert.stamp(i, 0.05)))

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
        rclpy.spin_until_future_complete(node, done, timeout_sec=5.0 + 0.05 * len(frames))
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


def run(n_frames: int = 600, log=print, domain_id: int | None = None) -> dict:
    from turboshaft.ros.domain import choose_domain
    from turboshaft.ros.launch import run as launch

    domain = choose_domain(domain_id, log=log)
    log(f"computing {n_frames} frames of the Fig. 7 case ...")
    frames = _frames(n_frames)
    log(f"baseline: lockstep round trips to an echo node (no estimator) on ROS_DOMAIN_ID={domain} ...")
    echo = _lockstep(domain, frames, [sys.executable, "-m", "turboshaft.experiments.bench_ros", "echo"])
    log("lockstep round trips to the slave (the first 20 frames warm up and are not timed) ...")
    sl = _lockstep(domain, frames, [sys.executable, "-m", "turboshaft.ros.slave", "--ros-args", "-p",
                                    "wait_subscribers:=1"])
    out = {"latency_ms": sl["latency_ms"], "slave_estimator_us": sl["estimator_us"],
           "lockstep_frames_per_s": sl["frames_per_s"], "frames_lost": sl["frames_lost"],
           "slave_rss_mib": sl["slave_rss_mib"], "echo_latency_ms": echo["latency_ms"],
           "echo_frames_per_s": echo["frames_per_s"], "echo_frames_lost": echo["frames_lost"],
           "latency_ratio_to_echo": sl["latency_ms"]["median"] / echo["latency_ms"]["median"]}
    log("lockstep Fig. 7 run of the whole graph (memory) ...")
    g = launch("fig7", "build/bench_ros.mcap", 0.0, log=lambda m: None)
    out["graph_peak_rss_mib"] = g["peak_rss_mib"]
    out["graph_fig7_wall_s"] = g["wall_s"]
    out["graph_frames_per_s"] = 800 / g["wall_s"]
    return out


def format_table(r: dict) -> str:
    lat = r["latency_ms"]
    return "\n".join([
        "ROS benchmark",
        f"  frame -> estimate round trip: median {lat['median']:.2f} ms, p99 {lat['p99']:.2f} ms, max {lat['max']:.2f} ms "
        f"over {lat['frames']} frames (target p99 <= 2.5 ms)",
        f"  slave estimator per frame: median {r['slave_estimator_us']['median']:.1f} us, p99 "
        f"{r['slave_estimator_us']['p99']:.1f} us",
        f"  lockstep rate: {r['lockstep_frames_per_s']:.0f} frames/s, {r['frames_lost']} lost (target >= 600 frames/s)",
        f"  baseline, an echo node with no estimator (same run): median {r['echo_latency_ms']['median']:.2f} ms, "
        f"p99 {r['echo_latency_ms']['p99']:.2f} ms, {r['echo_frames_per_s']:.0f} frames/s; slave/echo median "
        f"{r['latency_ratio_to_echo']:.2f}x",
        f"  whole graph, Fig. 7 lockstep incl. start-up: {r['graph_fig7_wall_s']:.1f} s "
        f"({r['graph_frames_per_s']:.0f} frames/s overall)",
        "  peak resident memory: " + ", ".join(f"{k} {v:.0f} MiB" for k, v in r["graph_peak_rss_mib"].items()),
    ])


def main(args) -> int:
    r = run(log=lambda m: print(m, file=sys.stderr, flush=True), domain_id=args.domain_id)
    print(json.dumps(r, indent=2) if args.json else format_table(r))
    return 0


if __name__ == "__main__" and sys.argv[1:] == ["echo"]:
    sys.exit(_echo_main())
