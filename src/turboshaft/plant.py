"""The integrated host plant: scenario (flight controller) -> rotor load -> engine controller
-> T700 engine -> sensors, advanced in 50 ms frames (the paper's Fig. 1 loop).

One engine of a symmetric twin is simulated (see :mod:`turboshaft.helicopter.drivetrain`).
Each frame: the scenario gives the flight condition (altitude, speed, climb rate, gross mass,
the day's ISA deviation) and the health in force; the drive train turns it into the load
torque on the power-turbine shaft at the current rotor speed (the rotor's power at that mass
and the day's density); the governor sets the fuel flow from the previous frame's
measurements; the engine advances on the day's inlet conditions; the sensors read the new
state. Sensor faults (:mod:`turboshaft.sensor_faults`: the scenario's sensor events, or
:meth:`Plant.inject_fault`) are in the monitoring channels the frame publishes; the engine
control reads its own, healthy sensors, so a faulted flight flies as the same flight without it.

Why one file of some 320 lines: the plant is one loop (flight -> load -> governor -> engine ->
sensors) and the checks of what it can fly (:func:`preflight`, :func:`check_flyable`) that its
constructor and the host run before it starts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.control.governor import NGREF, T45REF, Governor
from turboshaft.control.scenario import CONDITION, Scenario, check_value
from turboshaft.engine import constants as k
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.engine.stations import EngineState
from turboshaft.errors import EnvelopeError, TurboshaftError
from turboshaft.helicopter.drivetrain import DriveTrain
from turboshaft.helicopter.rotor import PAPER_MASS, gross_weight
from turboshaft.sensor_faults import SensorFault, SensorFaults
from turboshaft.sensors import SensorModel
from turboshaft.signals import FRAME_DT, Measurements, measured

#: the units of the plant's own records in :meth:`PlantFrame.truth` (the state's: engine.stations.unit)
TRUTH_UNITS = {"t": "s", "HPP": "W", "climb_rate": "m/s", "mass": "kg", "delta_T": "K", "limit": "", "sensor_faults": ""}


def truth_unit(name: str) -> str:
    """The unit of a record of :meth:`PlantFrame.truth` (health parameters, SMC: 1)."""
    from turboshaft.engine.health import NAMES
    from turboshaft.engine.stations import unit

    if name in TRUTH_UNITS:
        return TRUTH_UNITS[name]
    return "1" if name in NAMES else unit(name)


@dataclass
class PlantFrame:
    """One frame of the host plant's truth and its measurements."""

    t: float                     # s
    state: EngineState           # the engine's truth (stations, speeds, Wf, power, SMC)
    HPP: float                   # rotor power one engine must deliver during this frame [W]
    climb_rate: float            # m/s
    limit: str                   # the governor limit active this frame ("none" if the speed loop rules)
    measurements: Measurements   # the sensors' reading of this frame (the signal contract's channels)
    fault: str = ""              # with hold_on_failure: why this frame holds the last state ('' = it does not)
    mass: float = PAPER_MASS     # gross mass [kg]
    delta_T: float = 0.0         # ISA deviation of the day [K]
    sensor_faults: tuple[str, ...] = ()   # the sensor faults in force (SensorFault.describe, with their onset)

    def row(self) -> dict:
        """The frame as one record: t, the truth, the governor's limit and ``meas_<channel>`` (what ``simulate`` writes)."""
        r = {"t": self.t}
        r.update(self.truth())
        r["limit"] = self.limit
        r.update({f"meas_{k}": v for k, v in self.measurements.items()})
        r["sensor_faults"] = "; ".join(self.sensor_faults)
        return r

    def truth(self) -> dict[str, float]:
        d = self.state.table1()
        d.update(Wf=self.state.Wf, power=self.state.power, torque=self.state.torque, SMC=self.state.SMC,
                 HPP=self.HPP, climb_rate=self.climb_rate, mass=self.mass, delta_T=self.delta_T)
        d.update(self.state.health)
        return d


def coupled_trim(altitude: float, speed: float, health: Health | None = None, climb_rate: float = 0.0,
                 drive: DriveTrain | None = None, engine: TurboshaftEngine | None = None,
                 mass: float = PAPER_MASS, delta_T: float = 0.0) -> tuple[EngineState, float]:
    """Steady state of the coupled system: the engine delivers the rotor's required power at
    Np = 100 % for flight at ``altitude`` [m], ``speed`` [m/s], ``climb_rate`` [m/s], gross
    ``mass`` [kg] on a day ``delta_T`` [K] off ISA. Returns (engine state, HPP [W])."""
    drive = drive or DriveTrain()
    engine = engine or TurboshaftEngine(health or Health())
    _, P = drive.load(altitude, speed, climb_rate, k.NP_RATED, weight=gross_weight(mass), delta_T=delta_T)
    return engine.trim(FlightCondition(altitude, speed, delta_T), power=P, health=health), P


def available_power(engine: TurboshaftEngine, cond: FlightCondition, health: Health | None = None) -> float:
    """The most one engine delivers steadily at ``cond`` [W], Np 100 %: at the governor's Ng
    limiter (NGREF = 101 %) unless its T45 limiter (T45REF) holds it lower, then at the Ng where
    T45 = T45REF (Brent's method on Ng over :data:`NG_FLOOR`..NGREF, to 0.01 %; a secant from the
    limiter's Ng, as before, ran off a strongly deteriorated engine's curve and returned 1.0 MW
    where 0.15 MW was right). Where even NG_FLOOR is over the T45 limit: that Ng's power."""
    from scipy.optimize import brentq

    hi = engine.trim_at_speed(cond, NGREF, health=health)
    if hi.T44 <= T45REF:
        return hi.power
    lo = engine.trim_at_speed(cond, NG_FLOOR, health=health)
    if lo.T44 >= T45REF:
        return lo.power
    states = {}

    def over(ng: float) -> float:
        states[ng] = st = engine.trim_at_speed(cond, ng, health=health)
        return st.T44 - T45REF

    ng = brentq(over, NG_FLOOR, NGREF, xtol=0.01, rtol=1e-9)
    return (states.get(ng) or engine.trim_at_speed(cond, ng, health=health)).power


#: the lowest Ng [%] :func:`available_power` looks at for the T45 limit (flight idle is about 75 %)
NG_FLOOR = 75.0


#: sampled along every ramp of the flight condition by :func:`preflight` (start, inside, end)
PREFLIGHT_SAMPLES = 5


def preflight(scenario: Scenario, drive: DriveTrain | None = None, engine: TurboshaftEngine | None = None) -> None:
    """Refuse, before anything runs, a scenario the rotor and the engine cannot fly: at t = 0,
    along every ramp of altitude, speed, mass or ISA deviation (PREFLIGHT_SAMPLES points each) and
    at every health event and the end of every health ramp (a deterioration lowers what the
    engine can give), :func:`check_flyable` at that condition and health. EnvelopeError names
    the time, the condition and both powers (a climb of 300 m in 1 s asked 9 MW of each engine and
    ran until the rotor turned backwards)."""
    drive = drive or DriveTrain()
    engine = engine or TurboshaftEngine()
    times = {0.0}
    for r in scenario.ramps:
        a, b = r.t0, min(r.t0 + r.duration, scenario.duration)
        if r.quantity in CONDITION:
            span = b - a
            times.update(a + span * (i + 0.5) / PREFLIGHT_SAMPLES for i in range(PREFLIGHT_SAMPLES))
        times.add(b)
    times.update(te for te, _ in scenario.health_events)
    for t in sorted(times):
        fp = scenario.flight(t)
        check_flyable(fp.altitude, fp.speed, fp.climb_rate, fp.mass, fp.delta_T, scenario.health_at(t), drive, engine,
                      where=f"scenario {scenario.name} at t = {t:.1f} s")


def check_flyable(altitude: float, speed: float, climb_rate: float, mass: float, delta_T: float,
                  health: Health | None = None, drive: DriveTrain | None = None,
                  engine: TurboshaftEngine | None = None, where: str = "") -> float:
    """The rotor's required power [W] at ``altitude`` [m], ``speed`` [m/s], ``climb_rate`` [m/s],
    gross ``mass`` [kg] on a day ``delta_T`` [K] off ISA, if it is computable (a descent into the
    vortex ring is not) and within :func:`available_power` with ``health``; else an
    EnvelopeError naming the condition and both powers (past the governor's Ng and T45 limits
    the engine holds its limit and the rotor slows down)."""
    drive = drive or DriveTrain()
    engine = engine or TurboshaftEngine()
    at = (f"H {altitude:.0f} m, Vx {speed:.1f} m/s, climb {climb_rate:+.1f} m/s, {mass:.0f} kg, ISA{delta_T:+.0f} K")
    where = f"{where} ({at})" if where else at
    try:
        _, need = drive.load(altitude, speed, climb_rate, k.NP_RATED, weight=gross_weight(mass), delta_T=delta_T)
    except TurboshaftError as exc:
        raise EnvelopeError(f"{where}: the rotor cannot fly it: {exc}") from None
    have = available_power(engine, FlightCondition(altitude, speed, delta_T), health)
    if need > have:
        raise EnvelopeError(f"{where}: the rotor needs {need / 1e3:,.0f} kW of each engine, which gives at most "
                            f"{have / 1e3:,.0f} kW there (Ng {NGREF:g} %, T45 {T45REF:.0f} K limits); "
                            "slow the climb or lighten the helicopter")
    return need


class Plant:
    """The host's "real" helicopter and engine, stepped in frames of ``dt`` [s].

    The engine integrator defaults to explicit Euler, one gas-path solve per frame plus the
    end state (the paper's once-pass-through spirit): on a 5 % fuel step it stays within 0.018 %
    Ng (3 % of the rise) of a 5 ms Heun reference, and it keeps the plant faster than 100 x
    real time; ``method="heun"`` is second order (0.2 % of the rise) at about 1.4 x the cost.
    ``heat_sink`` (on) gives the engine the report's station-4.1 heat sink (T41 and what lies
    behind it lag the combustor by the metal's heat soak, time constants of 1-4 s); off, T41
    follows the combustor at once, as in the paper's component-level engine.
    ``engine``: which engine of the helicopter's two this is (its own scenario events, as
    :meth:`~turboshaft.control.scenario.Scenario.for_engine` gives them); :attr:`load_offset`
    [N m] is added to the rotor's torque on its shaft (a twin's coupling: :mod:`turboshaft.twin`).
    """

    def __init__(self, scenario: Scenario, sensors: SensorModel | None = None, drive: DriveTrain | None = None,
                 dt: float = FRAME_DT, method: str = "euler", hold_on_failure: bool = False, heat_sink: bool = True,
                 engine: int = 1):
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"frame time must be positive, got {dt!r}")
        scenario = scenario.for_engine(engine)
        self.scenario = scenario
        #: torque [N m] added to the rotor's on this engine's shaft (0: a symmetric twin's share)
        self.load_offset = 0.0
        self.sensors = sensors or SensorModel()
        self.drive = drive or DriveTrain()
        self.dt = dt
        self.t = 0.0
        self.n = 0
        #: a failed engine step raises (False) or holds the last state for that frame, with the
        #: reason in ``frame.fault`` (True: what a node that must keep running wants)
        self.hold_on_failure = hold_on_failure
        #: the flight-condition quantities held instead of the scenario's (CONDITION names)
        self.hold: dict[str, float] = {}
        #: quantities on their way to a held value: name -> (value [its unit], at t [s], rate [unit/s])
        self._ramps: dict[str, tuple[float, float, float]] = {}
        self._cond_key = None
        self._cond = None
        preflight(scenario, self.drive)
        fp = scenario.flight(0.0)
        H, V, climb = fp.altitude, fp.speed, fp.climb_rate
        health = scenario.health_at(0.0)
        # the maps and gas of the simulated engine; its condition is the transient's (one copy:
        # :attr:`health`), passed to every solve
        self.engine = TurboshaftEngine()
        state, P = coupled_trim(H, V, health, climb_rate=climb, drive=self.drive, engine=self.engine, mass=fp.mass,
                                delta_T=fp.delta_T)
        # load anticipation from the engine's own fuel-power line at this condition
        probe = TurboshaftEngine().trim(FlightCondition(H, V, fp.delta_T), power=0.7 * P, health=health)
        self.governor = Governor.from_trims(0.7 * P, probe.Wf, P, state.Wf)
        self.governor.integral = 0.0
        self.transient = EngineTransient(self.engine, state, FlightCondition(H, V, fp.delta_T),
                                         J_load=self.drive.J_load, method=method, heat_sink=heat_sink,
                                         health=health)
        #: the faults in the monitoring channels (the control's own sensors stay healthy)
        self.faults = SensorFaults(self.sensors.seed, self.sensors.noise)
        self._faults_due(-math.inf, 0.0)
        self.frame = self._frame(0.0, state, P, climb, "none", fp.mass, fp.delta_T)

    def _faults_due(self, t0: float, t1: float) -> None:
        """The scenario's sensor events in (t0, t1] [s], injected or cleared."""
        for f in self.scenario.sensor_changes(t0, t1):
            self.inject_fault(f, t1) if isinstance(f, SensorFault) else self.faults.clear(f)

    def inject_fault(self, fault: SensorFault, t: float | None = None) -> None:
        """A sensor fault from ``t`` [s] (None: now) on, in place of any its channel had."""
        self.faults.inject(fault, self.t if t is None else t)

    def clear_fault(self, channel: str) -> None:
        self.faults.clear(channel)

    def _frame(self, t, state, P, climb, limit, mass, delta_T, fault: str = "") -> PlantFrame:
        """The frame at ``t`` [s]: the control's healthy reading kept for the governor, the
        monitoring channels' (faulted) one published."""
        truth = self._sensed(state)
        self._control = self.sensors.measure(truth)
        return PlantFrame(t, state, P, climb, limit, self.faults.apply(self._control, truth, t), fault=fault,
                          mass=mass, delta_T=delta_T,
                          sensor_faults=tuple(self.faults.describe()) if self.faults.active else ())

    @staticmethod
    def _sensed(s: EngineState) -> Measurements:
        return measured(s)     # the channels of the signal contract

    def set_condition(self, rates: dict[str, float] | None = None, **values: float | None) -> None:
        """Hold flight-condition quantities from now on instead of following the scenario:
        ``altitude`` [m], ``speed`` [m/s], ``mass`` [kg], ``delta_T`` [K] (None: follow the
        scenario again; a quantity not named keeps what it does). The rotor demand and the
        engine follow at the next frame. ``rates``: the quantities that move to their held value
        at a rate [their unit per s] from where they are now (e.g.
        :data:`turboshaft.control.scenario.CONDITION_RATES`), rather than in one frame; the climb
        rate is the altitude's rate on its way, zero once it is held. A value outside its range
        (:data:`turboshaft.control.scenario.LIMITS`) raises EnvelopeError and changes nothing."""
        from turboshaft.errors import EnvelopeError

        hold, now = dict(self.hold), self.flight_at(self.t)
        ramps = dict(self._ramps)
        for name, v in values.items():
            if name not in CONDITION:
                raise EnvelopeError(f"unknown flight-condition quantity {name!r} (one of {', '.join(CONDITION)})")
            ramps.pop(name, None)
            if v is None:
                hold.pop(name, None)
                continue
            try:
                hold[name] = check_value(name, float(v))
            except ValueError as exc:
                raise EnvelopeError(str(exc)) from None
            rate = (rates or {}).get(name)
            if rate and getattr(now, name) != hold[name]:
                ramps[name] = (float(getattr(now, name)), self.t, float(rate))
        self.hold, self._ramps = hold, ramps

    def flight_at(self, t: float):
        """The flight condition in force at ``t`` [s]: the scenario's, with the held quantities
        (those on their way to a held value where they are at ``t``)."""
        from dataclasses import replace

        fp = self.scenario.flight(t)
        if not self.hold:
            return fp
        values, climb = dict(self.hold), 0.0
        for name, (v0, t0, rate) in self._ramps.items():
            target = self.hold[name]
            step = math.copysign(rate * max(0.0, t - t0), target - v0)
            if abs(step) < abs(target - v0):
                values[name] = v0 + step
                if name == "altitude":
                    climb = math.copysign(rate, target - v0)
        if "altitude" in self.hold:
            fp = replace(fp, climb_rate=climb)
            if "delta_T" not in values:      # the day at the height flown, not the scenario's
                day = self.scenario.day
                values["delta_T"] = fp.delta_T - day.offset(fp.altitude) + day.offset(values["altitude"])
        return replace(fp, **values)

    @property
    def engines(self) -> tuple[Plant]:
        """The engines simulated: this one (a :class:`~turboshaft.twin.TwinPlant` has two), so
        a caller indexes one plant's engines as it does a twin's."""
        return (self,)

    @property
    def health(self) -> Health:
        """The simulated engine's condition now (a state of the plant, like its speeds): the
        transient's, the one copy."""
        return self.transient.health

    def set_health(self, **values: float) -> None:
        """Change health parameters now (a deterioration event from outside the scenario)."""
        self.transient.health = self.transient.health.replace(**values)

    def step(self) -> PlantFrame:
        """Advance one frame; returns the truth and measurements at its end."""
        self.n += 1
        t1 = self.n * self.dt  # counted in frames: no drift of the clock
        fp = self.flight_at(t1)
        H, V, climb, dT = fp.altitude, fp.speed, fp.climb_rate, fp.delta_T
        changes = self.scenario.health_changes(self.t, t1)     # events due and ramps running in this frame
        if changes:
            self.transient.health = self.transient.health.replace(**changes)
        if (H, V, dT) != self._cond_key:  # ISA and the ram rise only when the condition moves
            self._cond, self._cond_key = FlightCondition(H, V, dT), (H, V, dT)
        cond = self._cond
        self._faults_due(self.t, t1)
        s = self.frame.state
        m = self._control
        w_pt = s.Np / 100.0 * k.NP_RATED
        Q_load, P_dem = self.drive.load(H, V, climb, w_pt, weight=gross_weight(fp.mass), delta_T=dT)
        wf = self.governor.command(self.dt, m["Np"], m["Ng"], m["T44"], cond.T2, s.ps3, P_dem)
        try:
            state = self.transient.step(self.dt, wf, Q_load + self.load_offset, cond)
        except TurboshaftError as exc:
            if not self.hold_on_failure:
                self.n -= 1
                raise
            self.t = t1
            self.frame = self._frame(t1, s, P_dem, climb, self.governor.last_limit, fp.mass, dT,
                                     fault=f"engine step failed at t = {t1:.2f} s, last state held: {exc}")
            return self.frame
        self.t = t1
        # HPP: the rotor's demand during this frame (at the rotor speed it started with)
        self.frame = self._frame(t1, state, P_dem, climb, self.governor.last_limit, fp.mass, dT)
        return self.frame

    def run(self, duration: float | None = None):
        """Yield frames until the scenario's duration (or ``duration`` [s]) is reached."""
        end = self.scenario.duration if duration is None else duration
        while self.t < end - 1e-9:
            yield self.step()
