"""The adaptive engine model: what the slave computer runs (the paper's Fig. 3).

One measurement frame at a time — the signals of the contract (H, Vx, Ng, Np, p3, p44, T44,
T45, T2, T3) — flows through four stages, each an object with its own state and ``reset()``:

1. the frame's checks (:class:`turboshaft.validation.FrameChecks`): a malformed frame (missing
   or extra channel, NaN, not a number), a physically impossible one (a reading no working
   sensor gives, T3 below T2, a day no one flies) or one no health explains raises
   :class:`MeasurementError`; everything the model holds is then as before the frame, and
   :meth:`AdaptiveModel.held` gives the estimate to publish for it. A frame outside where the
   estimator was built is still estimated but flagged (``in_envelope`` False);
2. the day and the inlet (:class:`turboshaft.estimation.onboard.Inlet`): the ISA deviation the
   measured T2 reads, averaged since its last change;
3. the onboard engine model (:class:`turboshaft.estimation.onboard.OnboardModel`, ``steady`` or
   ``gas-path``), solved at the measured flight condition and spool speeds with the health the
   estimation gives it, and giving SMC and HPP (the power it delivers);
4. the estimation (:mod:`turboshaft.estimation.strategy`), a strategy the estimator names:
   direct (measurements -> health -> filter: any method of
   :mod:`turboshaft.estimation.registry` but ``mrr``) or tracking (the onboard model's residuals
   -> correction -> quasi-steady guard -> filter: ``mrr``, the default).

:meth:`AdaptiveModel.update` is that line. Nothing here reads the host's truth. The stages, the
strategies and how a new method plugs in: ``docs/design/adaptive-loop.md``.
"""

from __future__ import annotations

import copy
import math
import time
from collections import deque
from dataclasses import dataclass, field, replace

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.errors import MeasurementError, TurboshaftError
from turboshaft.estimation import registry
from turboshaft.estimation.onboard import ACCEL_WINDOW, Inlet, OnboardModel
from turboshaft.estimation.strategy import Estimate
from turboshaft.sensor_validation import HISTORY as REWIND_FRAMES
from turboshaft.sensor_validation import SensorValidation
from turboshaft.signals import BY_NAME, CHANNELS, ENVELOPE, ESTIMATED, Measurements, health_outside
from turboshaft.thermo.atmosphere import delta_T_from_inlet
from turboshaft.validation import FrameChecks, check_frame

_ZERO_HEALTH = dict.fromkeys(Health().as_dict(), 0.0)
_H, _VX, _NG, _NP, _T2 = (CHANNELS.index(c) for c in ("H", "Vx", "Ng", "Np", "T2"))


@dataclass
class AdaptiveResult:
    """One frame's output of the adaptive model."""

    health: dict[str, float]          # D_com, D_gas, D_pow after the filter (the other three 0)
    Ng: float                         # onboard model gas-generator speed [%]
    Np: float                         # onboard model power-turbine speed [%]
    SMC: float                        # onboard model stall margin [1]
    HPP: float                        # onboard model delivered power [W]
    compute_time: float               # estimator time for this frame [s]
    model_time: float                 # onboard-model solve time for this frame [s]
    in_envelope: bool
    valid: bool = True                # False when the onboard model could not be solved
    message: str = ""
    warnings: list[str] = field(default_factory=list)
    raw: dict[str, float] = field(default_factory=dict)   # the estimator's D_com, D_gas, D_pow before the filter
    fuel_offset: float = 0.0          # ln(matched fuel / steady fuel) of a "gas-path" onboard model [1]
    outside: list[str] = field(default_factory=list)      # out of the trained envelope: what, its value and range
    sensors: dict = field(default_factory=dict)           # each channel's SensorStatus (sensor_validation)
    held: bool = False                                    # the estimate held: a sensor fault suspected
    sd: dict[str, float] = field(default_factory=dict)    # one standard deviation of each of D_com, D_gas, D_pow [1]; empty: not known


#: frames :meth:`AdaptiveModel.warm_up` runs: past the tracking loop's first half second (10
#: frames), when it starts reading the spools' rates
WARM_UP_FRAMES = 15


class AdaptiveModel:
    """The frame checks, the inlet, the onboard engine model and the estimation, fed one
    measurement frame at a time.

    ``estimator``: None (method ``method``'s), a model file path, a fitted learning model, or a
    :class:`~turboshaft.estimation.interface.HealthEstimator` (reset here; ``method``: its
    registry name, for its defaults);
    ``estimate_filter``: the filter on the estimates, a spec of
    :func:`~turboshaft.estimation.filters.make_filter` ("none", "lowpass:TAU", "cusum"; None:
    the method's default in :data:`turboshaft.estimation.registry.METHODS`); ``onboard``: how the
    onboard model is solved, one of :data:`~turboshaft.estimation.fuel.ONBOARD` (None: the
    method's default); ``frame_period`` [s]: the time between frames (the paper's 50 ms step);
    ``accel_window`` [s]: the Ng slope the onboard gas generator's balance takes (None: none);
    ``validate_sensors``: run the sensor validation stage (:mod:`turboshaft.sensor_validation`).
    """

    def __init__(self, estimator=None, method: str = "mrr", envelope_margin: float = 0.05,
                 estimate_filter: str | float | None = None, frame_period: float = 0.05,
                 onboard: str | None = None, accel_window: float | None = ACCEL_WINDOW,
                 validate_sensors: bool = True):
        self.estimator, known = registry.resolve(estimator, method)
        self.method = method
        if estimate_filter is None:
            estimate_filter = known.filter if known else "none"
        self.filter_spec = str(estimate_filter)
        self.checks = FrameChecks(self.estimator, envelope_margin)
        self.estimation = self.estimator.strategy(self.estimator, estimate_filter, frame_period, self.checks.health)
        self.inlet = Inlet(self.estimation.inlet_filter, frame_period)
        self.onboard_model = OnboardModel(onboard if onboard is not None else (known.onboard if known else "steady"),
                                          self.estimation.day_digits, frame_period, accel_window)
        self.sensors = SensorValidation(frame_period) if validate_sensors else None
        self._validation_engine = TurboshaftEngine()     # its sensitivities: apart from the onboard model's warm start
        self._stages = (self.checks, self.inlet, self.onboard_model, self.estimation) + \
            ((self.sensors,) if self.sensors else ())
        #: the stages that learn from the readings: what a sensor fault found late taught them is undone.
        #: Not the onboard model: what it carries (the measured Ng's slope, the heat sink's metal) is
        #: what the engine did since, which no fault changed — a rewind of 5 s in a descent took the
        #: slope 5 s back, the fuel match clipped, HPP 29 % off and 2.7 s of frames refused
        #: (descent_cruise, seed 10)
        self._learners = (self.inlet, self.estimation)
        self._learner_at = [self._stages.index(st) for st in self._learners]
        self.reset()

    @property
    def onboard(self) -> str:
        """How the onboard model is solved (:data:`~turboshaft.estimation.fuel.ONBOARD`)."""
        return self.onboard_model.kind

    @property
    def filter(self):
        """The filter on the estimates."""
        return self.estimation.filter

    def reset(self) -> None:
        """Forget every stage's state and the last result: what follows does not depend on what
        came before."""
        for stage in self._stages:
            stage.reset()
        self.last = None
        self._past: deque = deque(maxlen=REWIND_FRAMES)   # (frame number, the learners' states before it)

    def update(self, frame) -> AdaptiveResult:
        """Process one frame; returns (and keeps) its result. A frame that fails a check of
        :mod:`turboshaft.validation` (its readings; against the onboard model at the measured
        speeds; the health it implies) raises MeasurementError, and every stage is as before it:
        nothing is learned from it."""
        x = Measurements.from_mapping(frame).as_array()
        saved = [stage.state() for stage in self._stages]
        try:
            if self.sensors is not None:
                x = self.sensors.accommodate(x)
                if self.sensors.left_out:
                    holes = [i for i, c in enumerate(CHANNELS) if c in self.sensors.left_out and x[i] != x[i]]
                    if holes:
                        x = self._fill_from_model(x, holes)
                self._past.append((self.sensors.frame, [saved[i] for i in self._learner_at]))
            result = self._frame(x, check_frame(x))
        except MeasurementError:
            for stage, state in zip(self._stages, saved):
                stage.restore(state)
            if self._past and self.sensors is not None:
                self._past.pop()
            raise
        self.last = result
        return result

    def warm_up(self, frame=None, frames: int = WARM_UP_FRAMES) -> float:
        """Run ``frames`` copies of ``frame`` (None: a new engine's true readings in level flight
        at the middle of :data:`~turboshaft.signals.ENVELOPE`, a standard day) through a copy of
        this model, so that every compiled kernel the estimation calls is loaded (or compiled)
        before the first real frame; this model is left as it was. Returns the time it took [s].
        A node does this before it subscribes: a first frame that loads the kernels took 0.1 s
        here, one that compiles them half a minute."""
        t0 = time.perf_counter()
        if frame is None:
            from turboshaft.plant import coupled_trim  # the host's trim: only for this frame

            state, _ = coupled_trim(*(sum(ENVELOPE[c]) / 2 for c in ("H", "Vx")))
            frame = Measurements.of_state(state)
        twin = copy.deepcopy(self)
        for _ in range(frames):
            twin.update(frame)
        return time.perf_counter() - t0

    def held(self, reason: str) -> AdaptiveResult | None:
        """What to publish for a refused frame: the last result, held, marked as not this
        frame's estimate (``valid`` and ``in_envelope`` False, ``reason`` its message); None before
        the first good frame."""
        if self.last is None:
            return None
        return replace(self.last, valid=False, in_envelope=False, message=reason, warnings=[reason],
                       outside=[reason], compute_time=0.0, model_time=0.0)

    def _frame(self, x, day_read: float) -> AdaptiveResult:
        """One frame through the stages (the module's list); the onboard model's failure to
        solve (out of its envelope, no convergence) gives a result marked not valid."""
        H, Vx, Ng, Np = x[_H], x[_VX], x[_NG], x[_NP]
        if self.sensors is not None:     # what the validation left out, no estimator nor fuel match reads
            self.onboard_model.left_out = self.estimator.left_out = self.sensors.left_out
        hold = self.sensors is not None and self.sensors.hold and self.last is not None
        kept = self.estimation.state() if hold else None
        health = self.estimation.before(x)
        if hold:          # a sensor fault suspected: nothing learned, the model runs on the health held
            self.estimation.restore(kept)
            health = Health(**self._held_estimate().health)
        day = self.inlet(day_read)
        day_sd = self.inlet.sd(x)        # the inlet's, for this frame (it learns no more in it)
        inside, outside = self.checks.envelope(x, day, day_sd)
        t0 = time.perf_counter()
        try:
            state = self.onboard_model.solve(H, Vx, self.estimation.day(day, day_read, day_sd), Ng, Np, health)
            self.checks.consistent(x, state)
            cond = self.onboard_model.condition
            self.estimation.correct(x, state, health, cond.delta_T)
            rewound = False
            if self.sensors is not None:     # after every check: a refused frame never reaches it
                self.sensors.observe(x, state, self._validation_engine, cond, health, cond.delta_T,
                                     self.onboard_model.metal)
                rewound = self._rewind()
                if rewound:              # this frame's step was taken from what the fault taught
                    est = self.estimation.unsolved()
            out = self.onboard_model.output(x, state, health, day_sd)
            model_time = time.perf_counter() - t0
            if not rewound:
                self.estimation.in_doubt = self.sensors is not None and self.sensors.faulty
                est = self.estimation.after(x) if not hold else self._held_estimate()
        except MeasurementError:
            raise
        except TurboshaftError as exc:
            est, prev = self.estimation.unsolved(), self.last
            return AdaptiveResult({**_ZERO_HEALTH, **est.health}, Ng, Np, prev.SMC if prev else math.nan,
                                  prev.HPP if prev else math.nan, est.time, time.perf_counter() - t0, inside,
                                  valid=False, message=str(exc), raw=est.raw, outside=outside, sd=est.sd or {})
        sensors = self.sensors.report() if self.sensors is not None else {}
        beyond = health_outside(est.health)
        if beyond:                       # a health the estimator never saw: estimated, flagged
            inside, outside = False, outside + beyond
        warnings = out.warnings + [st.message for st in sensors.values() if st.level]
        return AdaptiveResult({**_ZERO_HEALTH, **est.health}, state.Ng, state.Np, out.SMC, out.HPP, est.time,
                              model_time, inside, warnings=warnings, raw=est.raw, outside=outside,
                              fuel_offset=out.offset, sensors=sensors, held=hold, sd=est.sd or {})

    def _rewind(self) -> bool:
        """A sensor fault isolated now began at an earlier frame: the stages that learn (the inlet's
        day, the estimation) go back to their state before it (what they learned since was the
        fault), and learn again from the other channels."""
        n0, self.sensors.rewind = self.sensors.rewind, None
        if n0 is None:
            return False
        for n, states in self._past:
            if n == n0:
                for stage, state in zip(self._learners, states):
                    stage.restore(state)
                return True
        return False

    def _fill_from_model(self, x, holes: list[int]):
        """A channel left out with nothing yet to read in its place (dead from the first frame:
        no onboard model has run, no reading came) reads the onboard model's value at the frame's
        flight condition, speeds and day (its T2) and the health held, from a trim of the
        validation's engine (the metered fuel too: a recorder without it leaves it out from the first
        frame); from the next frame on, the stage has the model's own. Without the
        flight condition, a speed or T2 there is no such model, and the frame is refused as before
        (a slave that started with a dead T45 refused every frame of fig7's first 8 s)."""
        H, Vx, Ng, Np, T2 = (x[i] for i in (_H, _VX, _NG, _NP, _T2))
        if not all(math.isfinite(v) for v in (H, Vx, Ng, Np, T2)):
            return x
        health = Health(**self.last.health) if self.last is not None else Health()
        try:
            cond = FlightCondition(H, max(Vx, 0.0), delta_T_from_inlet(H, max(Vx, 0.0), T2))
            state = self._validation_engine.trim_at_speed(cond, Ng, Np, health=health)
        except TurboshaftError:
            return x                      # refused by the checks, naming the channel
        x = x.copy()
        for i in holes:
            x[i] = getattr(state, BY_NAME[CHANNELS[i]].state_attr)
        return x

    def _held_estimate(self) -> Estimate:
        """The estimate held while a sensor fault is suspected: the health before it (the sensor
        validation's reference), else the last result's."""
        ref = self.sensors.reference
        h = dict(zip(ESTIMATED, map(float, ref))) if ref is not None else {n: self.last.health[n] for n in ESTIMATED}
        return Estimate(h, dict(self.last.raw), 0.0, self.last.sd or None)
