"""The host's parameters as a ROS user meets them, third pass: numbers typed without a decimal
point are taken, all six health parameters are live, a condition set while running is flown to
at its rate (not jumped to), and the host restarts its scenario on ``~/restart`` and the slave
forgets its estimate on ``~/reset`` (std_srvs/Trigger)."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from turboshaft.control.scenario import CONDITION_RATES
from turboshaft.ros.environment import ros_child_env

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_an_integer_start_up_value_is_taken_as_its_float(tmp_path, ros_domain_id):
    scen = tmp_path / "short.toml"
    scen.write_text("duration = 0.5\n")
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    r = subprocess.run([sys.executable, "-m", "turboshaft.ros.host", "--ros-args", "-p", f"scenario:={scen}",
                        "-p", "wait_subscribers:=0", "-p", "rtf:=50", "-p", "condition.altitude:=300"],
                       env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "held {'altitude': 300.0}" in r.stdout + r.stderr and "scenario done: 10 frames" in r.stdout + r.stderr


def test_live_parameters_ramps_and_the_restart_and_reset_services(tmp_path, ros_domain_id, stop_all):
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    from std_srvs.srv import Trigger
    from turboshaft_interfaces.msg import EngineState

    from turboshaft.engine.health import NAMES
    from turboshaft.ros import qos

    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    host = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.host", "--ros-args", "-p", "scenario:=fig6",
                             "-p", "rtf:=2.0", "-p", "wait_subscribers:=0"], env=env)
    slave = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave"], env=env)
    rclpy.init(domain_id=ros_domain_id)
    node = rclpy.create_node("live_tester")
    states = []
    node.create_subscription(EngineState, "/engine/state", lambda m: states.append(m), qos.FRAMES)
    client = AsyncParameterClient(node, "engine_plant")

    def call(srv, timeout=20.0):
        cli = node.create_client(Trigger, srv)
        assert cli.wait_for_service(timeout_sec=timeout), srv
        fut = cli.call_async(Trigger.Request())
        rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
        return fut.result()

    def set_(params):
        fut = client.set_parameters(params)
        rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
        return fut.result().results

    def spin_until(cond, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not cond():
            rclpy.spin_once(node, timeout_sec=0.05)
        return cond()

    try:
        assert client.wait_for_services(timeout_sec=30.0)
        assert spin_until(lambda: len(states) > 10, 30.0)
        # an integer where a float is declared: taken (it was refused as the wrong type)
        ok = set_([Parameter("condition.altitude", value=200)])
        assert ok[0].successful, ok[0].reason
        # all six health parameters live, each followed by the truth
        six = {n: v for n, v in zip(NAMES, (-0.01, -0.005, -0.004, -0.012, 0.008, -0.006))}
        ok = set_([Parameter(f"health.{n.lower()}", value=v) for n, v in six.items()])
        assert all(r.successful for r in ok), [r.reason for r in ok]
        assert spin_until(lambda: all(getattr(states[-1].health, n.lower()) == v for n, v in six.items()), 10.0)
        # the altitude is flown to: climbing at the rate, not a 200 m jump between two frames
        assert spin_until(lambda: 0.0 < states[-1].altitude < 200.0, 5.0)
        path = [(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, m.altitude) for m in states[-40:]]
        steps = [(h1 - h0) / (t1 - t0) for (t0, h0), (t1, h1) in zip(path, path[1:]) if t1 > t0]
        assert max(steps) <= CONDITION_RATES["altitude"] * 1.001
        assert states[-1].climb_rate == pytest.approx(CONDITION_RATES["altitude"]) or states[-1].altitude == 200.0
        # ~/restart: the scenario again from t = 0 with the start-up parameters, once past 1 s
        assert spin_until(lambda: states[-1].header.stamp.sec >= 1, 10.0)
        r = call("/engine_plant/restart")
        assert r.success, r.message
        n0 = len(states)
        assert spin_until(lambda: len(states) > n0 + 5, 10.0)
        after = states[n0:]
        assert after[0].header.stamp.sec == 0
        assert after[-1].health.d_com_eff == 0.0 and after[-1].altitude == 0.0
        # ~/reset on the slave: answered
        r = call("/adaptive_model/reset")
        assert r.success and "reset" in r.message
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        stop_all([host, slave])
