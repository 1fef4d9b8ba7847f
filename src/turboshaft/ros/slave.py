"""Slave node ``adaptive_model``: a health estimator and the onboard engine model.

Subscribes ``/engine/measurements``; publishes ``/adaptive/health`` and ``/adaptive/output``
for every frame (stamped like the frame) and ``/diagnostics`` when the status changes and at
most once a second otherwise (wall time; every fault is counted in its values): compute time, envelope status, input faults (NaN, infinite, malformed: ERROR, the last
good estimate held), out of envelope (WARN), stale input (no frame for 1 s of wall time: WARN),
frames out of order (repeated, earlier than the last, or far ahead: WARN, not estimated; see
:mod:`turboshaft.ros.ordering`), the node itself paused (stopped or starved of CPU: WARN, the
input not blamed).
Parameters: ``method`` (any method of :mod:`turboshaft.estimation.registry`: mrr, mrr-level, mrr-paper,
rr, lssvr, bpnn, ekf), ``model_file`` (a model file for a learned method instead of the shipped
one; a baseline needs one: the node never trains, and without it refuses to start with the
command that makes it), ``filter`` (the filter on the estimates:
none, lowpass:TAU, cusum; '' = the method's default), ``onboard`` (how the onboard model is
solved at the measured speeds: steady, or gas-path — its fuel matched to the measured gas path,
so that SMC and HPP follow a manoeuvre; '' = the method's default).

Run: ``python -m turboshaft.ros.slave``
"""

from __future__ import annotations

import sys
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rclpy.clock import Clock as RosClock
from rclpy.clock import ClockType
from rclpy.node import Node
from std_srvs.srv import Trigger
from turboshaft_interfaces.msg import AdaptiveOutput, EngineMeasurements, HealthEstimate

from turboshaft.adaptive import AdaptiveModel
from turboshaft.errors import MeasurementError, TurboshaftError
from turboshaft.estimation import registry
from turboshaft.estimation.fuel import ONBOARD
from turboshaft.estimation.registry import METHODS
from turboshaft.ros import convert, qos, topics
from turboshaft.ros.lifecycle import run_node
from turboshaft.ros.ordering import FrameOrder

STALE_AFTER = 1.0  # s of wall time without a frame
STALE_CHECK = 0.5  # s of wall time between checks
DIAG_PERIOD = 1.0  # s of wall time between diagnostics of an unchanged status


class AdaptiveModelNode(Node):
    def __init__(self):
        super().__init__("adaptive_model")
        self.declare_parameter("model_file", "", ParameterDescriptor(
            description="model file of a learned method ('' = the shipped one; baselines need one)", read_only=True))
        self.declare_parameter("method", "mrr", ParameterDescriptor(
            description=f"health estimator: one of {', '.join(METHODS)}", read_only=True))
        self.declare_parameter("filter", "", ParameterDescriptor(
            description="filter on the estimates: none, lowpass:TAU [s], cusum; '' = the method's default",
            read_only=True))
        self.declare_parameter("onboard", "", ParameterDescriptor(
            description=f"how the onboard model is solved: {', '.join(ONBOARD)}; '' = the method's default",
            read_only=True))
        self.declare_parameter("validate_sensors", True, ParameterDescriptor(
            description="the sensor validation in front of the estimator (false: every reading believed, as "
            "before it; docs/guide/sensor-faults.md)", read_only=True))
        self.declare_parameter("wait_subscribers", 0, ParameterDescriptor(
            description="subscribe to the measurements only once /adaptive/health has this many subscribers "
            "(up to 10 s)", read_only=True, integer_range=[IntegerRange(from_value=0, to_value=16, step=1)]))
        path = self.get_parameter("model_file").value or None
        self.method = self.get_parameter("method").value
        spec = self.get_parameter("filter").value or None
        onboard = self.get_parameter("onboard").value or None
        estimator = registry.create(self.method, path)     # an EstimatorError says which command makes a file
        self.model = AdaptiveModel(estimator, method=self.method, estimate_filter=spec, onboard=onboard,
                                   validate_sensors=bool(self.get_parameter("validate_sensors").value))
        try:
            warm = f"compiled kernels loaded in {self.model.warm_up():.2f} s"   # now, not at the first frame
        except TurboshaftError as exc:     # (a model that cannot take the warm-up frame: at the first one then)
            warm = f"no warm-up ({exc}): the kernels load at the first frame"
        self.pub_health = self.create_publisher(HealthEstimate, topics.relative(topics.HEALTH), qos.FRAMES)
        self.pub_out = self.create_publisher(AdaptiveOutput, topics.relative(topics.OUTPUT), qos.FRAMES)
        self.pub_diag = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.DIAGNOSTICS)
        self._ready_at = None
        self._ready_deadline = time.monotonic() + 10.0
        # both on the steady clock: with use_sim_time the node's clock stands until the host's
        # /clock, which the host sends only once this node subscribed (a 30 s stall otherwise)
        steady = RosClock(clock_type=ClockType.STEADY_TIME)
        self._ready_timer = self.create_timer(0.01, self._check_ready, clock=steady)
        self.create_timer(STALE_CHECK, self._check_stale, clock=steady)
        self._last_check = time.monotonic()
        self.order = FrameOrder(new_run_after=STALE_AFTER)
        self.last_frame_wall = None
        self.last_stamp = Time()
        self.frames = 0
        self.faults = 0
        self.outside_frames = 0
        self.status = (DiagnosticStatus.OK, "waiting for measurements")
        self._last_diag, self._diag_key = -1e9, None
        self._sensor_key, self._sensor_sent = None, -1e9
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.get_logger().info(f"estimator {self.method} ({type(self.model.estimator).__name__}, filter "
                               f"{self.model.filter_spec}, onboard model {self.model.onboard}) ready; {warm}")

    def _on_reset(self, _request, response):
        """``~/reset`` (std_srvs/Trigger): forget every estimate and what the stages learned (the
        health, the day, the sensor validation), as for a new engine; the next frame, whatever its
        stamp, starts the new run."""
        self.model.reset()
        self.order = FrameOrder(new_run_after=STALE_AFTER)
        self.frames = self.faults = self.outside_frames = 0
        self.get_logger().info("reset: the estimator starts again from a new engine at the next frame")
        self._diag(DiagnosticStatus.OK, "reset: waiting for measurements", frames=0)
        response.success, response.message = True, f"{self.method} reset; estimating afresh from the next frame"
        return response

    def _diag(self, level: bytes, message: str, **values) -> None:
        """Publish a status if it differs from the last one published (level and the kind of
        message, the text before its first colon) or the last one is DIAG_PERIOD old."""
        now = time.monotonic()
        key = (level, message.split(":", 1)[0])
        if key == self._diag_key and now - self._last_diag < DIAG_PERIOD:
            return
        self._last_diag, self._diag_key = now, key
        st = DiagnosticStatus(level=level, name="adaptive_model", message=message, hardware_id="slave")
        st.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        arr = DiagnosticArray(status=[st])
        # one clock per run: simulated time, as the host stamps its frames and diagnostics
        # (the last frame this status is about; 0 before the first)
        arr.header.stamp = self.last_stamp
        self.pub_diag.publish(arr)
        self.status = (level, message)

    def _on_frame(self, msg: EngineMeasurements) -> None:
        arrived = time.monotonic()
        try:
            self._estimate_frame(msg, arrived)
        finally:
            # the input is stale after STALE_AFTER without a frame from the end of this one: the
            # node's own work on a frame is not its input's silence
            self.last_frame_wall = time.monotonic()

    def _estimate_frame(self, msg: EngineMeasurements, arrived: float) -> None:
        why = self.order.check(convert.stamp_seconds(msg.header.stamp), arrived)
        if why is not None:
            self.get_logger().warning(f"frame at t = {convert.stamp_seconds(msg.header.stamp):.3f} s not estimated: {why}")
            self._diag(DiagnosticStatus.WARN, f"frames out of order: {why}", frames=self.frames,
                       out_of_order=self.order.refused)
            return
        if self.order.new_run:
            self.get_logger().info("frames started again from an earlier time after a silence: taken as a new run")
        self.last_stamp = msg.header.stamp
        try:
            result = self.model.update(convert.measurements_from_msg(msg))
        except MeasurementError as exc:
            self.faults += 1
            self.get_logger().error(f"frame refused: {exc}")
            self._diag(DiagnosticStatus.ERROR, f"input fault: {exc}", frames=self.frames, faults=self.faults)
            held = self.model.held(f"frame refused: {exc}")
            if held is not None:  # the last good estimate held, stamped with this frame, marked as not its own
                self.pub_health.publish(convert.health_estimate_msg(held, msg.header.stamp, self.method))
                self.pub_out.publish(convert.output_msg(held, msg.header.stamp))
            return
        except Exception as exc:  # never let a callback kill the node: report and go on
            self.faults += 1
            self.get_logger().error(f"estimation failed: {type(exc).__name__}: {exc}")
            self._diag(DiagnosticStatus.ERROR, f"estimation failed: {exc}", frames=self.frames, faults=self.faults)
            return
        self.frames += 1
        self.pub_health.publish(convert.health_estimate_msg(result, msg.header.stamp, self.method))
        self.pub_out.publish(convert.output_msg(result, msg.header.stamp))
        self._sensor_diag(result)
        if result.held:
            self._diag(DiagnosticStatus.WARN, "sensor fault suspected, not isolated: estimates held at their values "
                       "before it; " + "; ".join(w for w in result.warnings if "not isolated" in w)[:300],
                       frames=self.frames)
        elif not result.in_envelope:
            self.outside_frames += 1
            self._diag(DiagnosticStatus.WARN, "operating point outside the trained envelope: "
                       + ("; ".join(result.outside) or "(no channel named)"),
                       frames=self.frames, frames_outside=self.outside_frames)
        elif not result.valid:
            self._diag(DiagnosticStatus.WARN, f"onboard model not solved: {result.message}")
        else:
            self._diag(DiagnosticStatus.OK, "estimating", frames=self.frames, faults=self.faults,
                       compute_us=f"{result.compute_time * 1e6:.1f}", model_us=f"{result.model_time * 1e6:.0f}")

    def _sensor_diag(self, result) -> None:
        """One DiagnosticStatus per sensor (``adaptive_model/sensor/<channel>``: OK; WARN suspected;
        ERROR isolated, with the kind, the bias taken off and since when), sent when any changes
        (its level, kind, or the bias's first two digits) and at least every DIAG_PERIOD."""
        key = tuple((c, st.level, st.kind, f"{st.bias:.2g}") for c, st in result.sensors.items())
        now = time.monotonic()
        if not key or (key == self._sensor_key and now - self._sensor_sent < DIAG_PERIOD):
            return
        self._sensor_key, self._sensor_sent = key, now
        arr = DiagnosticArray(status=convert.sensor_statuses(result.sensors))
        arr.header.stamp = self.last_stamp
        self.pub_diag.publish(arr)

    def _check_ready(self) -> None:
        """Timer, until the graph is ready: subscribe to the measurements once this node's
        estimates have ``wait_subscribers`` subscribers (or after 10 s), and a tenth of a second
        later, so that the matching has settled and no estimate is lost for a late reader. A host
        publishes its first frame only once this subscription has matched it, so nothing is
        missed meanwhile (the frames are volatile: :mod:`turboshaft.ros.qos`). No callback ever sleeps."""
        want = int(self.get_parameter("wait_subscribers").value)
        now = time.monotonic()
        if self._ready_at is None:
            matched = (self.pub_health.get_subscription_count() >= want
                       and self.pub_out.get_subscription_count() >= want - 1)
            if matched or now > self._ready_deadline:
                self._ready_at = now + 0.1
            return
        if now >= self._ready_at:
            self.destroy_timer(self._ready_timer)
            self.create_subscription(EngineMeasurements, topics.relative(topics.MEASUREMENTS), self._on_frame, qos.FRAMES)

    def _check_stale(self) -> None:
        now = time.monotonic()
        paused, self._last_check = now - self._last_check, now
        if paused > STALE_AFTER + STALE_CHECK:
            # this timer did not run: the node itself stood still (SIGSTOP, a starved CPU), not its
            # input; frames queued meanwhile are on their way
            if self.last_frame_wall is not None:
                self.last_frame_wall = now
            self._diag(DiagnosticStatus.WARN, f"node paused: it did not run for {paused:.1f} s (stopped, or "
                       "starved of CPU); the input is not to blame", frames=self.frames)
            return
        if self.last_frame_wall is not None and time.monotonic() - self.last_frame_wall > STALE_AFTER:
            self._diag(DiagnosticStatus.WARN, "stale input: no measurement for "
                       f"{time.monotonic() - self.last_frame_wall:.1f} s", frames=self.frames)


def main(args=None) -> int:
    return run_node(AdaptiveModelNode, args=args)


if __name__ == "__main__":
    sys.exit(main())
