"""Two engines on one rotor: the UH-60A's two T700s, each with its own health, sensors and
control, sharing the rotor's load through one drive train and a load-sharing governor.

The one-engine :class:`~turboshaft.plant.Plant` is a symmetric twin: one engine carries half the
rotor's torque and half its inertia, its partner its mirror image. Here both are simulated.
Their power turbines drive the main gearbox through overrunning clutches onto one shaft, so
they turn at one speed; each engine's shaft carries half the inertia of the rotors
(``J_LOAD_PER_ENGINE``), and the shaft's balance

    (J_1 + J_2) dw/dt = Q_1 + Q_2 - Q_rotor

(J_i = J_PT + J_LOAD_PER_ENGINE each) is what each engine's transient integrates when its load
torque is the rotor's half plus half the engines' torque difference, Q_load,i = Q_rotor/2 +
(Q_i - Q_j) / 2: then
J dw_i/dt = (Q_1 + Q_2) / 2 - Q_rotor/2 for both, and the two speeds stay one. The torques are
the frame's start's while each engine's step sees its new fuel command, so the speeds would part
by a few hundredths of a percent, and two governors on two speeds wind their integrators apart
(measured: the torque mismatch grew to 19 % in a minute): the shaft is therefore also a stiff
damper between the two, C (w_i - w_j) on each, C = :data:`SHAFT_DAMPING`, which closes a speed
difference in J / 2C = 0.1 s, five times the Euler step's stability bound away. The rotor's
demand is :meth:`~turboshaft.helicopter.drivetrain.DriveTrain.load`, per engine as for one.

Each engine's governor holds the power-turbine speed (:class:`~turboshaft.control.governor.
Governor`, with its own fuel feed-forward); engines that differ (one deteriorated) would then
split the load unevenly, the weaker one giving less torque at the same fuel. The T700's
electrical control unit matches torques (NASA TM-100991, Appendix C, Figure C2 "T700 ECU
load-share speed trim", pdf p. 85; constants Table C.1, pp. 83-84): each engine's ECU takes the
two engines' power-turbine torques through sensor lags TL1, TL2 (0.010 s), the error TRQER =
the other's minus its own [ft lbf], scales it by ZK8 = 0.231 [%NP per ft lbf] through the lag
CT7 = 1.0 s and limits it to the authority CE = 13.21 %NP, then through T17 = 0.010 s: the
speed trim XQLO added to its speed reference. Only the engine of the lower torque is trimmed
(its error positive; the "one engine implementation" of the figure), up: it speeds up the pair
until it carries its share, and the governors' integrators make the match exact in steady
state. :class:`LoadSharing` is that loop. Read from the digitized figure, not its code: the
bias DBIAS (3.25 %NP, "lower limit and bias") is taken as part of the reference the governor
holds (both engines' trims at 0 when matched), and the two sub-frame lags TL and T17 are
below the 50 ms frame, so left out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.control.scenario import Scenario
from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.helicopter.drivetrain import J_LOAD_PER_ENGINE
from turboshaft.plant import Plant, PlantFrame
from turboshaft.sensors import SensorModel
from turboshaft.signals import FRAME_DT

#: the speed reference the governors hold without a trim [%]
NP_REFERENCE = 100.0
#: the shaft's coupling of the two power turbines' speeds [N m s/rad] (module note)
SHAFT_DAMPING = (k.J_PT + J_LOAD_PER_ENGINE) / (2 * 0.1)


@dataclass(frozen=True)
class LoadSharing:
    """The ECU's load-share speed trim (module note; Table C.1 of NASA TM-100991): each frame
    ``trim_i <- trim_i + (min(max(ZK8 x TRQER_i, 0), CE) - trim_i) dt / CT7`` [%NP], with
    TRQER_i = Q_other - Q_i in ft lbf."""

    gain: float = 0.231                 # ZK8: %NP of speed trim per ft lbf of torque error
    lag: float = 1.0                    # CT7 [s]
    authority: float = 13.21            # CE: the largest trim [%NP]

    def __post_init__(self):
        for name, v in (("gain", self.gain), ("lag", self.lag), ("authority", self.authority)):
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"load sharing {name} must be a number >= 0, got {v!r}")

    def trim(self, trim: float, torque: float, other: float, dt: float) -> float:
        """The next trim [%NP] from this one, this engine's and the other's torque [N m] over a
        frame of ``dt`` [s]."""
        target = min(max(self.gain * (other - torque) / u.FT_LBF, 0.0), self.authority)
        if self.lag <= dt:
            return target
        return trim + (target - trim) * dt / self.lag


@dataclass(frozen=True)
class TwinFrame:
    """One frame of both engines."""

    t: float                          # s
    engines: tuple[PlantFrame, PlantFrame]
    trims: tuple[float, float]        # each governor's speed-reference trim [%NP]

    @property
    def fault(self) -> str:
        """Why an engine's step failed this frame (its last state held), or ""."""
        return "; ".join(f"engine {i}: {f.fault}" for i, f in enumerate(self.engines, 1) if f.fault)

    @property
    def power_split(self) -> float:
        """Engine 1's share of the two engines' shaft power [1] (0.5: matched)."""
        p1, p2 = (f.state.power for f in self.engines)
        return p1 / (p1 + p2)

    @property
    def torque_mismatch(self) -> float:
        """(Q_1 - Q_2) / mean torque [1]."""
        q1, q2 = (f.state.torque for f in self.engines)
        return (q1 - q2) / (0.5 * (q1 + q2))


class TwinPlant:
    """Both engines of the helicopter on its rotor, stepped in frames of ``dt`` [s].

    ``scenario``: the flight and the events; an event with ``engine = 1`` or ``2`` happens to
    that engine alone (:meth:`~turboshaft.control.scenario.Scenario.for_engine`). ``sensors``:
    each engine's sensor model (default: the contract's noise, seeds 0 and 1: two engines' sensors
    are not one another's copy). ``load_sharing``: the torque-matching loop, or None (each
    governor on its own). Other keywords go to each engine's :class:`~turboshaft.plant.Plant`.
    """

    def __init__(self, scenario: Scenario, sensors: tuple[SensorModel, SensorModel] | None = None,
                 load_sharing: LoadSharing | None = LoadSharing(), dt: float = FRAME_DT, **plant_options):
        sensors = sensors or (SensorModel(seed=0), SensorModel(seed=1))
        if len(sensors) != 2:
            raise ValueError(f"a twin takes two sensor models, got {len(sensors)}")
        self.scenario = scenario
        self.dt = dt
        self.engines = tuple(Plant(scenario, s, dt=dt, engine=i, **plant_options)
                             for i, s in zip((1, 2), sensors))
        self.load_sharing = load_sharing
        self.trims = [0.0, 0.0]
        self.frame = TwinFrame(0.0, tuple(e.frame for e in self.engines), (0.0, 0.0))

    @property
    def t(self) -> float:
        return self.engines[0].t

    @property
    def n(self) -> int:
        """Frames stepped."""
        return self.engines[0].n

    @property
    def hold(self) -> dict[str, float]:
        """The flight-condition quantities held instead of the scenario's (the helicopter's: both
        engines fly them)."""
        return self.engines[0].hold

    def set_condition(self, rates: dict[str, float] | None = None, **values: float | None) -> None:
        """:meth:`turboshaft.plant.Plant.set_condition` for the helicopter: both engines (one
        check: a refused value changes neither)."""
        self.engines[0].set_condition(rates=rates, **values)
        self.engines[1].set_condition(rates=rates, **values)

    def step(self) -> TwinFrame:
        """Advance both engines one frame: the shaft's coupling and the load-sharing trim from the
        frame's start, then each engine's step."""
        q = [e.frame.state.torque for e in self.engines]
        w = [e.transient.w_pt for e in self.engines]
        self.engines[0].load_offset = 0.5 * (q[0] - q[1]) + SHAFT_DAMPING * (w[0] - w[1])
        self.engines[1].load_offset = 0.5 * (q[1] - q[0]) + SHAFT_DAMPING * (w[1] - w[0])
        ls = self.load_sharing
        if ls is not None:
            for i, e in enumerate(self.engines):
                self.trims[i] = ls.trim(self.trims[i], q[i], q[1 - i], self.dt)
                e.governor.np_ref = NP_REFERENCE + self.trims[i]
        frames = tuple(e.step() for e in self.engines)
        self.frame = TwinFrame(frames[0].t, frames, (self.trims[0], self.trims[1]))
        return self.frame

    def run(self, duration: float | None = None):
        """Yield frames until the scenario's duration (or ``duration`` [s]) is reached."""
        end = self.scenario.duration if duration is None else duration
        while self.t < end - 1e-9:
            yield self.step()
