"""Host node ``engine_plant``: the "real" helicopter and engine, stepped in 50 ms frames.

Publishes ``/clock`` (simulated time), ``/engine/measurements`` (the thirteen sensors) and
``/engine/state`` (the truth). Parameters: ``scenario`` (built-in name or TOML file), ``rtf``
(real-time factor; 1 = wall-clock pace, 0 = lockstep: the next frame waits for the slave's
estimate of the last one), ``seed`` (sensor noise), ``noise`` (bool), ``wait_subscribers``
(subscribers of /engine/measurements to wait for before the first frame) and
``health.d_com``, ``health.d_gas``, ``health.d_pow``, ``condition.altitude``, ``condition.speed``
(settable while running, validated; a negative altitude or speed follows the scenario again),
``condition.mass`` [kg] and ``condition.delta_T`` [K] (gross mass and ISA deviation: their
defaults are the scenario's values at t = 0; a start-up value that differs, or any value set
while running, is held from then on). ``engines`` (read-only): 1, one engine simulated as a
symmetric twin's (the topics above), or 2, both engines on the rotor (:mod:`turboshaft.twin`):
each one's frames on ``engine1/...`` and ``engine2/...`` (``/engine1/engine/measurements``), its
health and sensor-fault parameters prefixed ``engine1.`` and ``engine2.``
(``engine2.health.d_gas``), the lockstep waiting for both slaves' estimates.

Run: ``python -m turboshaft.ros.host --ros-args -p scenario:=fig7 -p rtf:=0.0``

Why one file of some 520 lines: the node's parameter declarations (one engine's or a twin's) and its event-driven run
(timers, callbacks); the rules and the lockstep bookkeeping live in
:mod:`.host_parameters` and :mod:`.pacing`, tested without rclpy.
"""

from __future__ import annotations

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
from rclpy.clock import Clock as RosClock
from rclpy.clock import ClockType
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger
from turboshaft_interfaces.msg import EngineMeasurements, EngineState, HealthEstimate

from turboshaft.control.scenario import CONDITION_RATES, get
from turboshaft.engine.health import LIMIT
from turboshaft.plant import Plant
from turboshaft.ros import convert, qos, topics
from turboshaft.ros.host_parameters import (
    ALT,
    CONDITION_PARAMS,
    DT,
    FAULT_PARAMS,
    HEALTH_PARAMS,
    MASS,
    RTF_RANGE,
    SPD,
    check,
    condition_change,
    fault_description,
    fault_of,
    held_at_start,
    numeric,
    unsolvable,
)
from turboshaft.ros.lifecycle import run_node
from turboshaft.ros.pacing import FIRST_FRAME_MARK, PROGRESS_EVERY, PROGRESS_MARK, Pacing
from turboshaft.sensors import SEED_RANGE, SensorModel

#: frames the host holds its last state for when the engine cannot be solved, before it stops
MAX_HELD_FRAMES = 100


def rate_note(name: str) -> str:
    """What a run-time change of a condition parameter does: it is flown to at its rate."""
    q = CONDITION_PARAMS[name]
    unit = {"altitude": "m/s", "speed": "m/s^2", "mass": "kg/s", "delta_T": "K/s"}[q]
    return f"; a change while running is flown to at {CONDITION_RATES[q]:g} {unit}"


class EnginePlantNode(Node):
    def __init__(self):
        super().__init__("engine_plant")
        self.declare_parameter("scenario", "fig7", ParameterDescriptor(
            description="built-in scenario, suite flight or TOML file", read_only=True))
        self.scenario = get(self.get_parameter("scenario").value)
        self.declare_parameter("engines", 1, ParameterDescriptor(
            description="engines on the rotor: 1 (one simulated, its partner its mirror image) or 2 (both, each with "
            "its own health and sensors on engine1/... and engine2/..., the ECU's load sharing between them)",
            read_only=True, integer_range=[IntegerRange(from_value=1, to_value=2, step=1)]))
        self.engines = int(self.get_parameter("engines").value)
        #: the health and sensor-fault parameters of this node (per engine, prefixed, for two)
        self.health_names = self._per_engine(HEALTH_PARAMS)
        self.fault_names = self._per_engine(FAULT_PARAMS)
        self._declare_parameters()
        p = self.get_parameter
        # start-up values (-p name:=value) pass the same checks as later changes, then apply
        for name in ("rtf", "lockstep_timeout", *CONDITION_PARAMS, *self.health_names, *self.fault_names):
            err = check(self._split(name)[1], p(name).value)
            if err:
                raise ValueError(f"parameter {name}: {err}")
        #: the start-up values of the run-time parameters (an integer as its float): what ~/restart restores
        self._startup_values = {n: float(numeric(p(n).value)) for n in (*CONDITION_PARAMS, *self.health_names,
                                                                          *self.fault_names)}
        self.rtf = float(p("rtf").value)
        self.plant = self._new_plant()
        self._appliers = {"rtf": self._apply_rtf, "lockstep_timeout": self._apply_timeout,
                          **dict.fromkeys(CONDITION_PARAMS, self._apply_condition),
                          **dict.fromkeys(self.health_names, self._apply_health),
                          **dict.fromkeys(self.fault_names, self._apply_fault)}
        self.pacing = Pacing(recorder_lag=int(p("recorder_lag").value), timeout=float(p("lockstep_timeout").value))
        self._answered = [-1] * self.engines           # the last frame each engine's slave estimated
        self._synced = {n: float(p(n).value) for n in self.health_names}
        self._synced_at = 0
        self.add_on_set_parameters_callback(self._on_parameters)
        self.create_service(Trigger, "~/restart", self._on_restart)
        self._sync_health(force=True)                  # a scenario's initial health is in force now
        self.pub_clock = self.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        self.pub_diag = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.DIAGNOSTICS)
        self.failed = ""
        self.pub_meas = [self.create_publisher(EngineMeasurements, self._topic(i, topics.MEASUREMENTS), qos.FRAMES)
                         for i in range(self.engines)]
        self.pub_state = [self.create_publisher(EngineState, self._topic(i, topics.STATE), qos.FRAMES)
                          for i in range(self.engines)]
        for i in range(self.engines):
            self.create_subscription(HealthEstimate, self._topic(i, topics.HEALTH),
                                     lambda msg, i=i: self._on_estimate(msg, i), qos.FRAMES)
        from std_msgs.msg import UInt64

        self.create_subscription(UInt64, topics.relative(qos.PROGRESS_TOPIC), self._on_progress, qos.PROGRESS)
        self.finished = False
        self._syncing = False
        self._steady = RosClock(clock_type=ClockType.STEADY_TIME)
        self._watchdog = self._pace = self._end_timer = self._startup = None
        self.done = Future()
        self.held = 0
        self._progress_logged = time.monotonic()
        self._want = int(p("wait_subscribers").value)
        self._graph_deadline = self._settle_until = None
        self.get_logger().info(f"scenario {self.scenario.name}: {self.scenario.description} "
                               f"({self.scenario.duration:.0f} s), rtf {self.rtf:g}")

    def _per_engine(self, names) -> list[str]:
        """The parameter names of ``names`` this node has: as they are for one engine, prefixed
        ``engine1.`` and ``engine2.`` for two."""
        if self.engines == 1:
            return list(names)
        return [f"engine{i}.{n}" for i in range(1, self.engines + 1) for n in names]

    def _split(self, name: str) -> tuple[int, str]:
        """(engine index from 0, the name without its engine prefix) of a parameter."""
        head, _, rest = name.partition(".")
        if self.engines > 1 and head.startswith("engine") and head[6:].isdigit():
            return int(head[6:]) - 1, rest
        return 0, name

    def _engine(self, i: int) -> Plant:
        """Engine ``i``'s plant (from 0)."""
        return self.plant.engines[i]

    def _topic(self, i: int, topic: str) -> str:
        """The name this node uses for engine ``i``'s ``topic`` (from 0): relative, under
        ``engineN/`` for two engines."""
        rel = topics.relative(topic)
        return rel if self.engines == 1 else f"engine{i + 1}/{rel}"

    def _new_plant(self):
        """The plant at t = 0 of the scenario, with the start-up parameters (``-p name:=value``:
        the health, the held condition, the sensor faults) applied: at start-up and on ``~/restart``.
        Two engines: a :class:`~turboshaft.twin.TwinPlant`, engine 2's sensors seeded ``seed`` + 1."""
        p = self.get_parameter
        seed, noise = int(p("seed").value), bool(p("noise").value)
        if self.engines == 1:
            plant = Plant(self.scenario, SensorModel(seed=seed, enabled=noise), hold_on_failure=True)
        else:
            from turboshaft.twin import TwinPlant

            plant = TwinPlant(self.scenario, sensors=tuple(SensorModel(seed=(seed + i) % (SEED_RANGE[1] + 1),
                                                                       enabled=noise) for i in range(2)),
                              hold_on_failure=True)
        start = self._startup_values
        initial = {}
        for n in self.health_names:
            i, base = self._split(n)
            if start[n] != 0.0:
                initial.setdefault(i, {})[HEALTH_PARAMS[base]] = start[n]
        for i, h in initial.items():
            plant.engines[i].set_health(**h)
        held = held_at_start(self.scenario, *(start[n] for n in CONDITION_PARAMS))
        if held:
            plant.set_condition(**held)
        for name in self.fault_names:
            i, base = self._split(name)
            fault = fault_of(base, start[name])
            if fault is not None:
                plant.engines[i].inject_fault(fault)
                self.get_logger().info(f"start-up sensor fault: {fault.describe()}")
        if initial or held:
            said = initial.get(0, {}) if self.engines == 1 else {f"engine {i + 1}": h for i, h in initial.items()}
            self.get_logger().info(f"start-up parameters: health {said or 'as the scenario'}; held "
                                   f"{held or 'nothing (the scenario flies)'}")
        return plant

    def _on_restart(self, _request, response):
        """``~/restart`` (std_srvs/Trigger): the scenario again from t = 0, with the start-up
        parameters (what was set since is undone); its frames' stamps start again at 0, which a
        slave takes as a new run. Refused once the run is over."""
        if self.done.done() or self.pacing.ending or self.pacing.last_advance is None:
            response.success = False
            response.message = "no run to restart: " + ("it is over" if self.done.done() or self.pacing.ending
                                                       else "it has not started (waiting for the graph)")
            return response
        self.plant = self._new_plant()
        self.pacing = Pacing(recorder_lag=self.pacing.recorder_lag, timeout=self.pacing.timeout,
                             recorded=self.pacing.recorded)
        self.held = 0
        self._answered = [-1] * self.engines
        self._syncing = True
        try:
            from rclpy.parameter import Parameter

            self.set_parameters([Parameter(n, value=float(v)) for n, v in self._startup_values.items()])
        finally:
            self._syncing = False
        self._synced = {n: float(self._startup_values[n]) for n in self.health_names}
        self._synced_at = 0
        self.publish(self.plant.frame, 0)
        self.pacing.last_advance = time.monotonic()
        self._set_mode()
        self.get_logger().info(f"restart: scenario {self.scenario.name} from t = 0")
        response.success, response.message = True, f"scenario {self.scenario.name} restarted from t = 0"
        return response

    def _declare_parameters(self) -> None:
        """Every parameter but ``scenario``, with its description and range (the condition's
        defaults are the scenario's at t = 0)."""
        def fr(lo, hi):
            return [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]

        def number(description: str, rng=None) -> ParameterDescriptor:
            # a float that also takes an integer (ros2 param set /engine_plant condition.altitude 500):
            # dynamic typing lets the integer through; the callback checks its range as a float
            return ParameterDescriptor(description=description, dynamic_typing=True,
                                       **({"floating_point_range": rng} if rng else {}))

        self.declare_parameter("rtf", 1.0, number("real-time factor; 0 = lockstep", fr(*RTF_RANGE)))
        self.declare_parameter("seed", 0, ParameterDescriptor(
            description="sensor-noise seed", read_only=True,
            integer_range=[IntegerRange(from_value=SEED_RANGE[0], to_value=SEED_RANGE[1], step=1)]))
        self.declare_parameter("noise", True, ParameterDescriptor(description="sensor noise on", read_only=True))
        self.declare_parameter("wait_subscribers", 1, ParameterDescriptor(
            description="subscribers of /engine/measurements to wait for", read_only=True,
            integer_range=[IntegerRange(from_value=0, to_value=16, step=1)]))
        self.declare_parameter("recorder_lag", -1, ParameterDescriptor(
            description="lockstep: stay within this many frames of the recorder's progress (-1: no recorder)",
            read_only=True, integer_range=[IntegerRange(from_value=-1, to_value=90, step=1)]))
        self.declare_parameter("lockstep_timeout", 2.0, number("lockstep: seconds to wait for an estimate",
                                                               fr(0.01, 600.0)))
        for name, what, hi in (("condition.altitude", "altitude to hold [m]; negative: follow the scenario", ALT[1]),
                               ("condition.speed", "forward speed to hold [m/s]; negative: follow the scenario", SPD[1])):
            self.declare_parameter(name, -1.0, number(what + rate_note(name), fr(-1.0, hi)))
        self.declare_parameter("condition.mass", float(self.scenario.mass), number(
            "helicopter gross mass to hold [kg]; default the scenario's at t = 0 (a different start-up value, or a "
            "value set while running, is held)" + rate_note("condition.mass"), fr(MASS[0], MASS[1])))
        self.declare_parameter("condition.delta_T", float(self.scenario.delta_T), number(
            "ISA temperature deviation of the day to hold [K]; default the scenario's at t = 0 (a different start-up "
            "value, or a value set while running, is held)" + rate_note("condition.delta_T"), fr(DT[0], DT[1])))
        whose = (lambda n: f"engine {self._split(n)[0] + 1}: ") if self.engines > 1 else (lambda n: "")
        for name in self.fault_names:
            self.declare_parameter(name, 0.0, number(whose(name) + fault_description(self._split(name)[1])))
        for name in self.health_names:
            self.declare_parameter(name, 0.0, number(
                f"{whose(name)}{HEALTH_PARAMS[self._split(name)[1]]} in force (fraction, -0.01 = 1 %), |value| <= "
                f"{LIMIT}; set: a deterioration now; follows the scenario's events and ramps within a simulated "
                "second", fr(-LIMIT, LIMIT)))

    def _sync_health(self, force: bool = False) -> None:
        """Keep the ``health.*`` parameters telling the health in force when the scenario changes
        it (an event, a ramp): at most once a simulated second, and at the end of the run."""
        if not (force or self.plant.n - self._synced_at >= 20):
            return
        values = {n: float(getattr(self._engine(i).health, HEALTH_PARAMS[base]))
                  for n, (i, base) in ((n, self._split(n)) for n in self.health_names)}
        if values == self._synced:
            self._synced_at = self.plant.n       # looked: the next look a simulated second on
            return
        from rclpy.parameter import Parameter

        self._syncing = True
        try:
            self.set_parameters([Parameter(n, value=v) for n, v in values.items() if values[n] != self._synced.get(n)])
        finally:
            self._syncing = False
        self._synced, self._synced_at = values, self.plant.n

    def _on_parameters(self, params):
        if self._syncing:                              # the host itself, telling what is in force
            return SetParametersResult(successful=True)
        for prm in params:
            err = check(self._split(prm.name)[1], prm.value)
            if err:
                return SetParametersResult(successful=False, reason=f"{prm.name}: {err}")
        for i in range(self.engines):       # each engine with the changes of its own and the helicopter's
            mine = {self._split(prm.name)[1]: numeric(prm.value) for prm in params
                    if self._split(prm.name)[0] == i or prm.name in CONDITION_PARAMS}
            err = unsolvable(self._engine(i), mine)
            if err:
                return SetParametersResult(successful=False, reason=(f"engine {i + 1}: " if self.engines > 1 else "")
                                           + err)
        for prm in params:
            apply = self._appliers.get(prm.name)
            if apply is not None:
                apply(prm.name, numeric(prm.value))
        return SetParametersResult(successful=True)

    # what a change of each run-time parameter does (the read-only ones have none)
    def _apply_health(self, name: str, value: float) -> None:
        i, base = self._split(name)
        self._engine(i).set_health(**{HEALTH_PARAMS[base]: value})
        self.get_logger().info(f"{name}: {HEALTH_PARAMS[base]} set to {value}")

    def _apply_fault(self, name: str, value: float) -> None:
        i, base = self._split(name)
        ch, kind = FAULT_PARAMS[base]
        fault = fault_of(base, value)
        engine = self._engine(i)
        if fault is None:
            engine.clear_fault(ch)
            self.get_logger().info(f"{name}: sensor {ch}: no fault")
        else:
            engine.inject_fault(fault)
            self.get_logger().info(f"{name}: sensor fault injected at t = {self.plant.t:.2f} s: {fault.describe()}")
        # one fault a channel: the channel's other fault parameters now say none
        prefix = name[: len(name) - len(base)]
        others = [prefix + n for n, (c, k) in FAULT_PARAMS.items()
                  if c == ch and n != base and self.get_parameter(prefix + n).value]
        if others:
            from rclpy.parameter import Parameter

            self._syncing = True
            try:
                self.set_parameters([Parameter(n, value=0.0) for n in others])
            finally:
                self._syncing = False

    def _apply_rtf(self, name: str, value: float) -> None:
        self.rtf = value
        if self.pacing.last_advance is not None and not self.pacing.ending:
            self._set_mode()        # from the next frame on, at the new pace (or lockstep)

    def _apply_condition(self, name: str, value: float) -> None:
        change = condition_change(name, value)
        self.plant.set_condition(rates=CONDITION_RATES, **change)      # flown to, not jumped to
        (q, v), = change.items()
        how = "following the scenario" if v is None else f"to {v:g} at {CONDITION_RATES[q]:g} per s, then held"
        self.get_logger().info(f"{q}: {how}; held now: {self.plant.hold or 'nothing'}")

    def _apply_timeout(self, name: str, value: float) -> None:
        self.pacing.timeout = value

    def _diag(self, level, message: str) -> None:
        st = DiagnosticStatus(level=level, name="engine_plant", message=message, hardware_id="host")
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = convert.stamp(self.plant.n, self.plant.dt)   # the frame it is about (simulated time)
        self.pub_diag.publish(arr)

    def _on_progress(self, msg) -> None:
        self.pacing.on_progress(int(msg.data))
        self._advance_if_answered()

    def _on_estimate(self, msg: HealthEstimate, engine: int = 0) -> None:
        k = round(convert.stamp_seconds(msg.header.stamp) / self.plant.dt)
        self._answered[engine] = max(self._answered[engine], k)
        self.pacing.on_estimate(min(self._answered))       # a frame is answered once every engine's is
        if self.pacing.ending:
            self._check_end()
        else:
            self._advance_if_answered()

    def publish(self, frame, n: int) -> None:
        t = convert.stamp(n, self.plant.dt)
        self.pub_clock.publish(Clock(clock=t))
        for i, f in enumerate(frame.engines if self.engines > 1 else (frame,)):   # a twin's frame holds both
            self.pub_state[i].publish(convert.state_msg(f, t))
            self.pub_meas[i].publish(convert.measurements_msg(f.measurements, t))

    # -- the run, driven by events: no loop of its own -------------------------------------
    #
    # start-up: a timer checks the graph every 50 ms until it is complete (or 30 s passed),
    # lets the matching settle for 0.5 s, then publishes frame 0.
    # lockstep (rtf 0): the arrival of frame n's estimate (and, with a recorder, its progress)
    # publishes frame n+1 from that callback; a watchdog timer goes on after lockstep_timeout.
    # paced (rtf > 0): a steady-clock timer of dt/rtf publishes one frame per tick (steady, so
    # that use_sim_time — this node's clock following its own /clock — cannot stall it).
    # end: once the last estimate arrived (or the timeout passed) ``done`` completes.

    def start(self) -> Future:
        """Begin the run; the returned future completes when it is over (spin until then)."""
        self._graph_deadline = time.monotonic() + 30.0
        self._startup = self.create_timer(0.05, self._check_graph, clock=self._steady)
        return self.done

    def _graph_ready(self) -> bool:
        # every subscriber of the measurements matched, and the slave's answers have a
        # publisher that this node (and, with a recorder, the recorder too) has discovered
        want = self._want
        return want == 0 or all(self.pub_meas[i].get_subscription_count() >= want
                                and self.pub_state[i].get_subscription_count() >= want - 1
                                and self.count_publishers(self._topic(i, topics.HEALTH)) >= 1
                                and self.count_subscribers(self._topic(i, topics.HEALTH)) >= want
                                for i in range(self.engines))

    def _check_graph(self) -> None:
        now = time.monotonic()
        if self._settle_until is None:
            ready = self._graph_ready()
            if not ready and now < self._graph_deadline:
                return
            if not ready:
                got = min(pub.get_subscription_count() for pub in self.pub_meas)
                self.get_logger().warn(f"graph not complete after 30 s ({got} of {self._want} measurement "
                                       "subscribers); starting anyway")
            self._settle_until = now + 0.5   # let the matching settle so that frame 0 is not lost
            return
        if now < self._settle_until:
            return
        self._stop_timers("_startup")
        self.publish(self.plant.frame, 0)
        self.get_logger().info(f"{FIRST_FRAME_MARK} frame 0 at t = {self.plant.t:.2f} s published")
        self.pacing.last_advance = time.monotonic()
        self._set_mode()

    def _stop_timers(self, *names: str) -> None:
        for name in names:
            t = getattr(self, name, None)
            if t is not None:
                self.destroy_timer(t)
                setattr(self, name, None)

    def _set_mode(self) -> None:
        """(Re)build the timers for the current rtf: a pacing timer, or the lockstep watchdog."""
        self._stop_timers("_pace", "_watchdog")
        if self.rtf > 0.0:
            self._pace = self.create_timer(self.plant.dt / self.rtf, self._advance, clock=self._steady)
        else:
            self._watchdog = self.create_timer(min(0.05, self.pacing.timeout / 4), self._check_lockstep,
                                               clock=self._steady)
            self._advance_if_answered()

    def _advance_if_answered(self) -> None:
        if self._watchdog is not None and not self.pacing.ending and not self.pacing.behind():
            self._advance()

    def _check_lockstep(self) -> None:
        why = self.pacing.overdue(time.monotonic())
        if why:
            self.get_logger().warn(why)
            self._advance()

    def _advance(self) -> None:
        """Step the plant one frame and publish it (or, at the end, wait for the last estimate)."""
        if self.pacing.ending:
            self._check_end()
            return
        if self.plant.t >= self.scenario.duration - 1e-9:
            self._begin_end()
            return
        frame = self.plant.step()
        self.pacing.advanced(time.monotonic())
        if frame.fault:
            self.held += 1
            if self.held == 1 or self.held % 20 == 0:
                self.get_logger().error(frame.fault)
                self._diag(DiagnosticStatus.ERROR, frame.fault)
            if self.held >= MAX_HELD_FRAMES:
                self.failed = (f"the engine could not be solved for {self.held} frames in a row; stopping: "
                               f"{frame.fault}")
                self.get_logger().error(self.failed)
                self._finish()
                return
        elif self.held:
            self._diag(DiagnosticStatus.OK, f"engine solved again after {self.held} held frame(s)")
            self.held = 0
        self.publish(frame, self.pacing.n)
        now = time.monotonic()
        if now - self._progress_logged >= PROGRESS_EVERY:
            # the launcher reads the last of these lines from this node's log for its progress line
            self._progress_logged = now
            self.get_logger().info(f"{PROGRESS_MARK} {self.plant.t:.2f} of {self.scenario.duration:.2f} s simulated")
        self._sync_health(force=self.plant.t >= self.scenario.duration - 1e-9)
        if self.plant.t >= self.scenario.duration - 1e-9:
            self._begin_end()

    def _begin_end(self) -> None:
        """The last frame is out: give its estimate up to lockstep_timeout to arrive."""
        self._stop_timers("_pace", "_watchdog")
        self.pacing.begin_end(time.monotonic())
        self._end_timer = self.create_timer(0.01, self._check_end, clock=self._steady)
        self._check_end()

    def _check_end(self) -> None:
        if self.pacing.ended(time.monotonic()):
            self._finish()

    def _finish(self) -> None:
        if self.done.done():
            return
        self._stop_timers("_pace", "_watchdog", "_end_timer")
        self.get_logger().info(f"scenario done: {self.pacing.n} frames, {self.plant.t:.2f} s simulated")
        self.finished = True
        self.done.set_result(self.pacing.n)


def main(args=None) -> int:
    failed = {}

    def work(node):
        rclpy.spin_until_future_complete(node, node.start())
        failed["reason"] = node.failed

    code = run_node(EnginePlantNode, work=work, args=args)
    return code or (1 if failed.get("reason") else 0)


if __name__ == "__main__":
    sys.exit(main())
