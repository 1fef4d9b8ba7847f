"""Host node ``engine_plant``: the "real" helicopter and engine, stepped in 50 ms frames.

Publishes ``/clock`` (simulated time), ``/engine/measurements`` (the eight sensors) and
``/engine/state`` (the truth). Parameters: ``scenario`` (built-in name or TOML file), ``rtf``
(real-time factor; 1 = wall-clock pace, 0 = lockstep: the next frame waits for the slave's
estimate of the last one), ``seed`` (sensor noise), ``noise`` (bool), ``wait_subscribers``
(subscribers of /engine/measurements to wait for before the first frame) and
``health.d_com``, ``health.d_gas``, ``health.d_pow``, ``condition.altitude``, ``condition.speed``
(settable while running, validated; a negative condition follows the scenario again).

Run: ``python -m turboshaft.ros.host --ros-args -p scenario:=fig7 -p rtf:=0.0``
"""

from __future__ import annotations

import math
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from turboshaft_interfaces.msg import EngineMeasurements, EngineState, HealthEstimate

from turboshaft.control.scenario import get
from turboshaft.engine.health import LIMIT
from turboshaft.plant import Plant
from turboshaft.ros import convert, qos, topics
from turboshaft.ros.lifecycle import run_node
from turboshaft.sensors import SensorModel

_HEALTH_PARAMS = {"health.d_com": "D_com", "health.d_gas": "D_gas", "health.d_pow": "D_pow"}
#: frames the host holds its last state for when the engine cannot be solved, before it stops
MAX_HELD_FRAMES = 100


#: (what is valid, the test) of every parameter that changes the run
_RULES = {
    "rtf": ("a finite float >= 0 (0 = lockstep)", lambda v: v >= 0),
    "lockstep_timeout": ("a finite float > 0 [s]", lambda v: v > 0),
    "condition.altitude": ("a finite float <= 6000 m (negative: follow the scenario)", lambda v: v <= 6000.0),
    "condition.speed": ("a finite float <= 90 m/s (negative: follow the scenario)", lambda v: v <= 90.0),
    **{n: (f"a finite float with |value| <= {LIMIT}", lambda v: abs(v) <= LIMIT) for n in _HEALTH_PARAMS},
}


def _check(name: str, value) -> str | None:
    """None, or why ``value`` is not valid for parameter ``name``."""
    if name not in _RULES:
        return None
    what, ok = _RULES[name]
    if not isinstance(value, float) or not math.isfinite(value) or not ok(value):
        return f"must be {what}, got {value!r}"
    return None


class EnginePlantNode(Node):
    def __init__(self):
        super().__init__("engine_plant")
        def fr(lo, hi):
            return [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]

        self.declare_parameter("scenario", "fig7", ParameterDescriptor(
            description="built-in scenario or TOML file", read_only=True))
        self.declare_parameter("rtf", 1.0, ParameterDescriptor(
            description="real-time factor; 0 = lockstep", floating_point_range=fr(0.0, 1000.0)))
        self.declare_parameter("seed", 0, ParameterDescriptor(
            description="sensor-noise seed", read_only=True,
            integer_range=[IntegerRange(from_value=0, to_value=2**31 - 1, step=1)]))
        self.declare_parameter("noise", True, ParameterDescriptor(description="sensor noise on", read_only=True))
        self.declare_parameter("wait_subscribers", 1, ParameterDescriptor(
            description="subscribers of /engine/measurements to wait for", read_only=True,
            integer_range=[IntegerRange(from_value=0, to_value=16, step=1)]))
        self.declare_parameter("recorder_lag", -1, ParameterDescriptor(
            description="lockstep: stay within this many frames of the recorder's progress (-1: no recorder)",
            read_only=True, integer_range=[IntegerRange(from_value=-1, to_value=90, step=1)]))
        self.declare_parameter("lockstep_timeout", 2.0, ParameterDescriptor(
            description="lockstep: seconds to wait for an estimate", floating_point_range=fr(0.01, 600.0)))
        for name, what, hi in (("condition.altitude", "altitude to hold [m]; negative: follow the scenario", 6000.0),
                               ("condition.speed", "forward speed to hold [m/s]; negative: follow the scenario", 90.0)):
            self.declare_parameter(name, -1.0, ParameterDescriptor(description=what, floating_point_range=fr(-1.0, hi)))
        for name in _HEALTH_PARAMS:
            self.declare_parameter(name, 0.0, ParameterDescriptor(
                description=f"{_HEALTH_PARAMS[name]} in force (fraction, -0.01 = 1 %), |value| <= {LIMIT}",
                floating_point_range=fr(-LIMIT, LIMIT)))
        p = self.get_parameter
        # start-up values (-p name:=value) pass the same checks as later changes, then apply
        for name in ("rtf", "lockstep_timeout", "condition.altitude", "condition.speed", *_HEALTH_PARAMS):
            err = _check(name, p(name).value)
            if err:
                raise ValueError(f"parameter {name}: {err}")
        self.scenario = get(p("scenario").value)
        self.rtf = float(p("rtf").value)
        self.plant = Plant(self.scenario, SensorModel(seed=int(p("seed").value), enabled=bool(p("noise").value)),
                           hold_on_failure=True)
        initial = {_HEALTH_PARAMS[n]: float(p(n).value) for n in _HEALTH_PARAMS if p(n).value != 0.0}
        if initial:
            self.plant.set_health(**initial)
        H, V = (float(p(n).value) for n in ("condition.altitude", "condition.speed"))
        if H >= 0 or V >= 0:
            self.plant.set_condition(H if H >= 0 else None, V if V >= 0 else None)
        if initial or H >= 0 or V >= 0:
            self.get_logger().info(f"start-up parameters: health {initial or 'as the scenario'}; altitude "
                                   f"{H if H >= 0 else 'scenario'}, speed {V if V >= 0 else 'scenario'}")
        self.add_on_set_parameters_callback(self._on_parameters)
        self.pub_clock = self.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        self.pub_diag = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.DIAGNOSTICS)
        self.failed = ""
        self.pub_meas = self.create_publisher(EngineMeasurements, topics.MEASUREMENTS, qos.FRAMES)
        self.pub_state = self.create_publisher(EngineState, topics.STATE, qos.FRAMES)
        self.answered = -1
        self.create_subscription(HealthEstimate, topics.HEALTH, self._on_estimate, qos.FRAMES)
        from std_msgs.msg import UInt64

        self.recorded = 0
        self.recorder_lag = int(p("recorder_lag").value)
        self.create_subscription(UInt64, qos.PROGRESS_TOPIC, self._on_progress, qos.PROGRESS)
        self.finished = False
        self.get_logger().info(f"scenario {self.scenario.name}: {self.scenario.description} "
                               f"({self.scenario.duration:.0f} s), rtf {self.rtf:g}")

    def _on_parameters(self, params):
        for prm in params:
            err = _check(prm.name, prm.value)
            if err:
                return SetParametersResult(successful=False, reason=f"{prm.name}: {err}")
        err = self._solvable(params)
        if err:
            return SetParametersResult(successful=False, reason=err)
        for prm in params:
            if prm.name in _HEALTH_PARAMS and hasattr(self, "plant"):
                self.plant.set_health(**{_HEALTH_PARAMS[prm.name]: prm.value})
                self.get_logger().info(f"{_HEALTH_PARAMS[prm.name]} set to {prm.value}")
            elif prm.name == "rtf":
                self.rtf = prm.value
            elif prm.name.startswith("condition.") and hasattr(self, "plant"):
                H, V = self.plant.hold
                v = None if prm.value < 0 else prm.value
                H, V = (v, V) if prm.name == "condition.altitude" else (H, v)
                self.plant.set_condition(H, V)
                self.get_logger().info(f"holding altitude {H} m, speed {V} m/s (None: scenario)")
        return SetParametersResult(successful=True)

    def _solvable(self, params) -> str | None:
        """None, or why the plant would have no steady state with the new flight condition or
        health (a coupled trim there fails): such a change is refused, not run into."""
        changes = {prm.name: prm.value for prm in params}
        if not any(n.startswith(("condition.", "health.")) for n in changes) or not hasattr(self, "plant"):
            return None
        from turboshaft.errors import TurboshaftError
        from turboshaft.plant import coupled_trim

        H, V = self.plant.hold
        H = changes.get("condition.altitude", H if H is not None else -1.0)
        V = changes.get("condition.speed", V if V is not None else -1.0)
        t = self.plant.t
        sH, sV, _ = self.scenario.condition(t)
        H, V = (sH if H is None or H < 0 else H), (sV if V is None or V < 0 else V)
        health = self.plant.engine.health.replace(
            **{_HEALTH_PARAMS[n]: v for n, v in changes.items() if n in _HEALTH_PARAMS})
        try:
            coupled_trim(H, V, health)
        except (TurboshaftError, ValueError) as exc:
            return f"the plant has no steady state at {H:g} m, {V:g} m/s with that health: {exc}"
        return None

    def _diag(self, level, message: str) -> None:
        st = DiagnosticStatus(level=level, name="engine_plant", message=message, hardware_id="host")
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)

    def _on_progress(self, msg) -> None:
        self.recorded = max(self.recorded, int(msg.data))

    def _behind(self, n: int) -> bool:
        """Lockstep: frame n-1 not yet estimated, or the recorder more than recorder_lag frames
        behind (it holds every topic of ``recorded`` frames, 0 .. recorded-1)."""
        if self.answered < n:
            return True
        return self.recorder_lag >= 0 and self.recorded < n - self.recorder_lag

    def _on_estimate(self, msg: HealthEstimate) -> None:
        n = round(convert.stamp_seconds(msg.header.stamp) / self.plant.dt)
        self.answered = max(self.answered, n)

    def publish(self, frame, n: int) -> None:
        t = convert.stamp(n, self.plant.dt)
        self.pub_clock.publish(Clock(clock=t))
        self.pub_state.publish(convert.state_msg(frame, t))
        self.pub_meas.publish(convert.measurements_msg(frame.measurements, t))

    def run(self) -> None:
        want = int(self.get_parameter("wait_subscribers").value)
        deadline = time.monotonic() + 30.0

        def ready() -> bool:
            # every subscriber of the measurements matched, and the slave's answers have a
            # publisher that this node (and, with a recorder, the recorder too) has discovered
            if want == 0:
                return True
            return (self.pub_meas.get_subscription_count() >= want
                    and self.pub_state.get_subscription_count() >= want - 1
                    and self.count_publishers(topics.HEALTH) >= 1
                    and self.count_subscribers(topics.HEALTH) >= want)

        while not ready() and time.monotonic() < deadline:
            rclpy.spin_once(self, timeout_sec=0.05)
        if not ready():
            self.get_logger().warn(f"graph not complete after 30 s ({self.pub_meas.get_subscription_count()} of "
                                   f"{want} measurement subscribers); starting anyway")
        end = time.monotonic() + 0.5  # let the matching settle so that frame 0 is not lost
        while time.monotonic() < end:
            rclpy.spin_once(self, timeout_sec=0.05)
        self.publish(self.plant.frame, 0)
        n = 0
        held = 0
        t_wall = time.monotonic()
        timeout = float(self.get_parameter("lockstep_timeout").value)
        while rclpy.ok() and self.plant.t < self.scenario.duration - 1e-9:
            if self.rtf == 0.0:
                wait_until = time.monotonic() + timeout
                while self._behind(n) and time.monotonic() < wait_until:
                    rclpy.spin_once(self, timeout_sec=0.01)
                if self.answered < n:
                    self.get_logger().warn(f"no estimate for frame {n} within {timeout} s; going on")
                elif self._behind(n):
                    self.get_logger().warn(f"the recorder holds {self.recorded} frames at frame {n} after {timeout} s; "
                                           "going on")
            else:
                t_wall += self.plant.dt / self.rtf
                while time.monotonic() < t_wall:
                    rclpy.spin_once(self, timeout_sec=max(0.0, min(0.01, t_wall - time.monotonic())))
            frame = self.plant.step()
            n += 1
            if frame.fault:
                held += 1
                if held == 1 or held % 20 == 0:
                    self.get_logger().error(frame.fault)
                    self._diag(DiagnosticStatus.ERROR, frame.fault)
                if held >= MAX_HELD_FRAMES:
                    self.failed = f"the engine could not be solved for {held} frames in a row; stopping: {frame.fault}"
                    self.get_logger().error(self.failed)
                    break
            elif held:
                self._diag(DiagnosticStatus.OK, f"engine solved again after {held} held frame(s)")
                held = 0
            self.publish(frame, n)
            rclpy.spin_once(self, timeout_sec=0.0)
        # give the last estimate a moment to arrive before leaving
        end = time.monotonic() + timeout
        while self.answered < n and time.monotonic() < end:
            rclpy.spin_once(self, timeout_sec=0.01)
        self.get_logger().info(f"scenario done: {n} frames, {self.plant.t:.2f} s simulated")
        self.finished = True


def main(args=None) -> int:
    failed = {}

    def work(node):
        node.run()
        failed["reason"] = node.failed

    code = run_node(EnginePlantNode, work=work, args=args)
    return code or (1 if failed.get("reason") else 0)


if __name__ == "__main__":
    sys.exit(main())
