"""The adaptive engine model: what the slave computer runs (the paper's Fig. 3).

One measurement frame at a time: the signals of the contract (H, Vx, Ng, Np, p3, p44, T44,
T45, T2) go to the health estimator (any method of :mod:`turboshaft.estimation.registry`;
MRR-LSSVR by default; a learned model reads the channels it was trained on, by name); its
estimates of D_com, D_gas, D_pow pass a filter (the loop of the paper's Fig. 5;
:func:`turboshaft.estimation.filters.make_filter`, the method's default unless given) and become
the health of the onboard engine model (a second instance of
:class:`~turboshaft.engine.engine.TurboshaftEngine`), which is solved at the measured flight
condition and spool speeds and gives SMC and HPP (the power it delivers). The onboard model
breathes the day's air: its ISA deviation is what the measured inlet temperature T2 says
(:func:`turboshaft.thermo.atmosphere.delta_T_from_inlet`), averaged since its last change
(the CUSUM mean of :data:`INLET_FILTER`: the day's temperature is piecewise steady, T2's
sensor noise is not, and at fixed spool speeds the onboard HPP moves 1.4 % per kelvin of T2).
The onboard model is solved one of two ways (``onboard``, :data:`~turboshaft.estimation.fuel.ONBOARD`):
"steady", both spools in balance at the measured speeds (the paper's) — but for the gas
generator's measured acceleration, which its turbine's power carries too (:data:`ACCEL_WINDOW`) —
or "gas-path", its fuel
(and in the first seconds its day) matched each frame to the measured gas path, so that SMC and
HPP follow a manoeuvre and a deterioration the estimate has not caught up with
(:mod:`turboshaft.estimation.fuel`). Nothing here reads the host's truth.

A malformed frame (missing or extra channel, NaN, not a number), a physically impossible one
(a reading no working sensor gives, T3 below T2, a day no one flies) or one no health explains
(:mod:`turboshaft.validation`) raises :class:`MeasurementError`, leaves everything the model
holds as before it, and :meth:`AdaptiveModel.held` gives the estimate to publish for it. A
frame outside the trained envelope (the flight condition outside the
paper's H <= 1000 m, Vx <= 50 m/s with 50 m and 2.5 m/s of margin, or a channel outside its
training range by more than 5 % of the range and four standard deviations of its sensor noise)
is still estimated but flagged (``in_envelope`` False) — the estimator is then extrapolating.

Why one file of some 420 lines: one class, the frame's steps in order (check, envelope, the
day, the onboard solve, the fuel match, the tracking step) and the state they share (the
pipeline of stages issue 34 asks for will split it).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.errors import EnvelopeError, MeasurementError, TurboshaftError
from turboshaft.estimation import fuel, registry
from turboshaft.estimation.filters import make_filter
from turboshaft.estimation.fuel import ONBOARD
from turboshaft.estimation.interface import (
    ESTIMATED,
    HealthEstimator,
    LearnedEstimator,
)
from turboshaft.estimation.quasi_steady import QuasiSteady, TrailingSlope
from turboshaft.signals import (
    CHANNELS,
    ENVELOPE,
    HEALTH_CLIP,
    RESIDUAL_CHANNELS,
    in_flight_envelope,
    noise_sd,
)
from turboshaft.validation import consistency_fault, health_fault, read_frame

_ZERO_HEALTH = dict.fromkeys(Health().as_dict(), 0.0)
#: the filter on the ISA deviation read from T2: the mean since the last change, up to 60 s (1 K
#: of sensor noise per frame becomes 0.03 K; a 2 s low-pass left 0.16 K, 0.2 % of HPP, measured)
INLET_FILTER = "cusum:8:60"
#: the same for an estimator that tracks the onboard model (:mod:`turboshaft.estimation.tracking`),
#: whose health estimate moves 0.0076 per kelvin the model's day is wrong (D_com at fixed speeds,
#: measured): up to 300 s of memory (0.015 K), and innovations clipped at 3 standard deviations,
#: so that no single reading restarts the mean (one 2.2 K reading did, at 420 s of a drift: the
#: day jumped 2.8 K and D_com 0.02 for a frame)
TRACKING_INLET_FILTER = "cusum:12:300:3"
#: the filter on the day a gain tracks (its fourth unknown: T2's reading and what T3 says of the
#: day, combined each frame): the same as the inlet's, up to 300 s of memory
TRACKING_DAY_FILTER = TRACKING_INLET_FILTER
#: the onboard model's day is kept to this many decimals of a kelvin (a new flight condition only
#: when it moves by that much): 0.1 K is 0.14 % of HPP at fixed speeds; a tracking estimator's
#: health moves 0.0076 per kelvin of it, so its model keeps 0.01 K (at 0.1 K the day snapped to the
#: suite's whole-kelvin days, a flattery, and on another day left up to 0.05 K: 3.8e-4 of D_com)
DAY_DIGITS = 1
TRACKING_DAY_DIGITS = 2
#: how far [K] the day read from T2 may lie outside the days an estimator was built for before its
#: estimates are flagged as extrapolated (the filtered reading is within 0.2 K after 2 s)
DAY_MARGIN = 2.0
#: the window [s] of the least-squares slope of the measured Ng that the onboard model's gas
#: generator balance takes as its acceleration (:meth:`AdaptiveModel._accel_of`). Chosen on the
#: flight suite (mrr, seeds 0-9, climb_hover / hot_heavy_climb / cold_light_descent, the
#: worst window's E1, mean over seeds): in balance 2.23 / 2.52 / 2.18 %; 0.5 s 1.96 / 2.01 / 1.58 %;
#: 1 s 1.97 / 2.02 / 1.90 % (the slope lags by half its window: a governor's swing of 8-10 s is
#: followed late); 0.5 s slope noise 0.04 %/s from Ng's 0.02 % is 0.05 % of HPP
ACCEL_WINDOW = 0.5
_H, _VX, _NG, _NP, _T2 = (CHANNELS.index(c) for c in ("H", "Vx", "Ng", "Np", "T2"))
_GAS = np.array([CHANNELS.index(c) for c in RESIDUAL_CHANNELS])   # what the fuel match reads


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


def _clipped(d: np.ndarray) -> dict[str, float]:
    """A health estimate (ESTIMATED order) within +-HEALTH_CLIP, by name: what is published and
    what the onboard model runs on, even where an estimator extrapolates."""
    return {n: min(max(float(v), -HEALTH_CLIP), HEALTH_CLIP) for n, v in zip(ESTIMATED, d)}


def _outside(H: float, Vx: float) -> list[str]:
    """The flight condition's part of an envelope report (empty inside the paper's envelope)."""
    if in_flight_envelope(H, Vx):
        return []
    return [f"flight condition H = {H:.6g} m, Vx = {Vx:.6g} m/s (trained H {ENVELOPE['H'][0]:g}..{ENVELOPE['H'][1]:g} m, "
            f"Vx {ENVELOPE['Vx'][0]:g}..{ENVELOPE['Vx'][1]:g} m/s)"]


def as_estimator(estimator, method: str = "mrr") -> HealthEstimator:
    """A HealthEstimator from what a caller has: None (the registry's ``method``), a model
    file path, a fitted learning model, or a HealthEstimator."""
    if estimator is None or isinstance(estimator, (str, Path)):
        return registry.create(method, estimator)
    if isinstance(estimator, HealthEstimator):
        return estimator
    return LearnedEstimator(estimator, name=method)


class AdaptiveModel:
    """Estimator + filter + onboard engine model, fed one measurement frame at a time.

    ``estimate_filter``: the filter on the estimates, a spec of
    :func:`~turboshaft.estimation.filters.make_filter` ("none", "lowpass:TAU", "cusum"; None:
    the method's default in :data:`turboshaft.estimation.registry.METHODS`); ``onboard``: how the
    onboard model is solved, one of :data:`ONBOARD` (None: the method's default); ``frame_period``
    [s]: the time between frames (the paper's 50 ms step).
    """

    def __init__(self, estimator=None, method: str = "mrr", envelope_margin: float = 0.05,
                 estimate_filter: str | float | None = None, frame_period: float = 0.05,
                 onboard: str | None = None, accel_window: float | None = ACCEL_WINDOW):
        self.estimator = as_estimator(estimator, method)
        self.method = method
        known = registry.defaults_for(method, self.estimator)
        if estimate_filter is None:
            estimate_filter = known.filter if known else "none"
        self.onboard = onboard if onboard is not None else (known.onboard if known else "steady")
        if self.onboard not in ONBOARD:
            raise ValueError(f"onboard model {self.onboard!r}: one of {', '.join(ONBOARD)}")
        self.filter_spec = str(estimate_filter)
        #: a gain that refers the health to the day (:attr:`TrackingEstimator.refers_day`): its
        #: filter carries, beside the health, the day each frame's health was referred to
        self._refers_day = bool(getattr(self.estimator, "refers_day", False))
        self.filter = make_filter(estimate_filter, frame_period, carry=1 if self._refers_day else 0)
        self.envelope_margin = envelope_margin
        self.engine = TurboshaftEngine()
        self._warm_engine = TurboshaftEngine()     # the onboard model on a day 1 K warmer (gas-path)
        self._warm_key = self._warm_cond = None
        self._fuel_sens, self._fuel_age = None, 0        # the fuel's sensitivity, and how many frames it served
        self.last: AdaptiveResult | None = None
        self._cond_key = None
        self._cond = None
        self._tracking = bool(getattr(self.estimator, "tracks_onboard", False))
        self._day_digits = TRACKING_DAY_DIGITS if self._tracking else DAY_DIGITS
        self._inlet = make_filter(TRACKING_INLET_FILTER if self._tracking else INLET_FILTER, frame_period)
        self._tracked = np.zeros(len(ESTIMATED))   # a tracking estimator's health (the model's)
        self._S = np.zeros(len(ESTIMATED))         # its health's sensitivity to the day [1/K] (the last frame's)
        # a gain that tracks the day too: the onboard model's day is its filtered estimate, started
        # from the first frame's T2 (:data:`TRACKING_DAY_FILTER`)
        self._tracks_day = bool(getattr(self.estimator, "tracks_day", False))
        self._day_filter = make_filter(TRACKING_DAY_FILTER, frame_period)
        self._day: float | None = None
        self.quasi_steady = QuasiSteady(frame_period)
        #: the measured gas generator's acceleration, from the last ``accel_window`` [s] of Ng
        #: (None or 0: the onboard model's spool is in balance)
        self._ng_rate = TrailingSlope(accel_window, frame_period) if accel_window else None
        self._accel = 0.0

    def reset(self) -> None:
        """Forget the estimator's and the filter's state, the onboard model's warm starts and the
        last result: what follows does not depend on what came before."""
        self.estimator.reset()
        self.filter.reset()
        self.engine = TurboshaftEngine()
        self._warm_engine = TurboshaftEngine()
        self._cond_key = self._cond = self._warm_key = self._warm_cond = None
        self._fuel_sens, self._fuel_age = None, 0
        self._inlet.reset()
        self._tracked = np.zeros(len(ESTIMATED))
        self._S = np.zeros(len(ESTIMATED))
        self._day_filter.reset()
        self._day = None
        self.quasi_steady.reset()
        if self._ng_rate is not None:
            self._ng_rate.reset()
        self._accel = 0.0
        self.last = None

    def estimate(self, x: np.ndarray) -> tuple[np.ndarray, float]:
        t0 = time.perf_counter()
        y = self.estimator.estimate(x)
        return y, time.perf_counter() - t0

    def update(self, frame) -> AdaptiveResult:
        """Process one frame; returns (and keeps) its result. A frame that fails a check of
        :mod:`turboshaft.validation` (its readings; against the onboard model at the measured
        speeds; the health it implies) raises MeasurementError, and everything the adaptive
        model holds is as before it: nothing is learned from it."""
        x, day_read = read_frame(frame)
        saved = self._save()
        try:
            result = self._update(x, day_read)
        except MeasurementError:
            self._restore(saved)
            raise
        self.last = result
        return result

    def held(self, reason: str) -> AdaptiveResult | None:
        """What to publish for a refused frame: the last result, held, marked as not this
        frame's estimate (``valid`` and ``in_envelope`` False, ``reason`` its message); None before
        the first good frame."""
        if self.last is None:
            return None
        return replace(self.last, valid=False, in_envelope=False, message=reason, warnings=[reason],
                       outside=[reason], compute_time=0.0, model_time=0.0)

    def _save(self) -> tuple:
        """The state a refused frame may have touched (see :meth:`update`)."""
        rate = self._ng_rate.state() if self._ng_rate is not None else None
        return self.estimator.state(), self.filter.state(), self._inlet.state(), self._day, rate

    def _restore(self, saved: tuple) -> None:
        est, filt, inlet, self._day, rate = saved
        self.estimator.restore(est)
        self.filter.restore(filt)
        self._inlet.restore(inlet)
        if rate is not None:
            self._ng_rate.restore(rate)

    def _update(self, x: np.ndarray, day_read: float) -> AdaptiveResult:
        tracking = self._tracking
        if not tracking:
            y, dt_est = self.estimate(x)
            fault = health_fault(y)
            if fault:
                raise MeasurementError(f"inconsistent measurement: {fault}; frame refused, last estimate kept")
            raw = {n: float(v) for n, v in zip(ESTIMATED, y)}
            d = _clipped(self.filter(y))
        H, Vx, Ng, Np = x[_H], x[_VX], x[_NG], x[_NP]
        inside = bool(in_flight_envelope(H, Vx) and self.estimator.in_envelope(x, margin=self.envelope_margin))
        outside = [] if inside else _outside(H, Vx) + self.estimator.outside(x, margin=self.envelope_margin)
        dT = float(self._inlet(np.array([day_read]))[0])
        day = self.estimator.day_range
        # the reading's own uncertainty too: four standard deviations of the mean of the frames since
        # the filter's last restart (1 K on the first frame, 0.03 K after 60 s)
        margin = DAY_MARGIN + 4.0 * noise_sd("T2", x[_T2]) / math.sqrt(max(1, getattr(self._inlet, "n", 1)))
        if day is not None and not (day[0] - margin <= dT <= day[1] + margin):
            inside = False
            outside.append(f"the day: ISA{dT:+.1f} K from T2 (the estimator was built for ISA{day[0]:+g}.."
                           f"{day[1]:+g} K; beyond {margin:.1f} K of it a hot or cold day reads as deterioration)")
        if tracking:
            # the onboard model is solved with the health it holds (the last frame's filtered
            # estimate); its gas path against the measured one gives this frame's estimate
            d = dict(zip(ESTIMATED, self._tracked))
        # keep the onboard model's health physical even when the estimator extrapolates
        health = Health(**d)
        t0 = time.perf_counter()
        try:
            if self._tracks_day:
                if self._day is None:
                    self._day = dT
                dT = self._day
            key = (round(H, 1), round(max(Vx, 0.0), 2), round(dT, self._day_digits))
            if key != self._cond_key:
                self._cond, self._cond_key = FlightCondition(H, max(Vx, 0.0), key[2]), key
            # two chord iterations per frame from the last frame's solution; what is left of the
            # correction (residual below 1e-4) is finished in the next frames
            self._accel = self._accel_of(Ng)
            st = self.engine.trim_at_speed(self._cond, Ng, Np, tol=1e-7, max_iter=2, accept=1e-4, health=health,
                                           gg_accel=self._accel)
            fault = consistency_fault(x, np.array([getattr(st, c) for c in RESIDUAL_CHANNELS]))
            if fault:
                raise MeasurementError(f"inconsistent measurement: {fault}; frame refused, last estimate kept")
            if tracking:
                y, S, dt_est = self._tracking_estimate(x, st, health)
            smc, hpp, offset, warnings = st.SMC, st.power, 0.0, list(st.warnings)
            if self.onboard == "gas-path":
                fm = self._match_fuel(x, st, health)
                smc, hpp, offset = fm.SMC, fm.HPP, fm.offset
                if fm.clipped:
                    warnings.append(f"the gas path asks for the fuel flow x{math.exp(offset):.2f} of the steady "
                                    f"fuel at these speeds or more (clipped there): a sensor or the health is off")
            model_time = time.perf_counter() - t0
            if tracking:
                d, raw = self._learn(x, y, S)
            result = AdaptiveResult({**_ZERO_HEALTH, **d}, st.Ng, st.Np, smc, hpp,
                                    dt_est, model_time, inside, warnings=warnings, raw=raw,
                                    outside=outside, fuel_offset=offset)
        except MeasurementError:
            raise
        except (EnvelopeError, TurboshaftError) as exc:
            prev = self.last
            if tracking:     # no model, no residual: the health held, nothing new learned
                raw, dt_est = dict(d), 0.0
            result = AdaptiveResult({**_ZERO_HEALTH, **d}, Ng, Np,
                                    prev.SMC if prev else math.nan, prev.HPP if prev else math.nan,
                                    dt_est, time.perf_counter() - t0, inside, valid=False, message=str(exc), raw=raw,
                                    outside=outside)
        return result

    def _accel_of(self, Ng: float) -> float:
        """The gas generator's acceleration [%/s] the onboard model is solved with: the slope of
        the last :data:`ACCEL_WINDOW` of measured Ng (0 until it is full, or when off). Why: after
        a step of health or power the governor swings for 10-20 s, slowly enough to pass as
        quasi-steady (|dNg/dt| 0.03-0.1 %/s), and the spool's J omega domega/dt, a few hundred
        watts, moves the gas path at given speeds by 3-14e-4 of T44 — measured on climb_hover,
        noise-free, the health held at the truth: the steady model's residuals read D_gas
        0.30e-3 wrong 10 s after the step (3 % of it), 0.016e-3 with the true acceleration in the
        balance."""
        if self._ng_rate is None:
            return 0.0
        rate = self._ng_rate(Ng)
        return rate if math.isfinite(rate) else 0.0

    def _match_fuel(self, x: np.ndarray, st, health: Health):
        """A "gas-path" onboard model's frame (:mod:`turboshaft.estimation.fuel`): the fuel, and
        while the day is read from few frames of T2 the day too, that best explain the measured
        gas path at the measured speeds. The fuel's sensitivity is used again for up to
        :data:`~turboshaft.estimation.fuel.REUSE` frames while the offset is small; a large one
        (a manoeuvre, the health behind) is matched again from a fresh, corrected step."""
        day_sd = noise_sd("T2", x[_T2]) / math.sqrt(max(1, getattr(self._inlet, "n", 1)))
        day = None
        if day_sd > fuel.DAY_SD_MIN:       # the first seconds: the same model on a day 1 K warmer
            c = self._cond
            if self._warm_key != self._cond_key:
                self._warm_cond, self._warm_key = FlightCondition(c.altitude, c.speed, c.delta_T + 1.0), self._cond_key
            day = fuel.sensitivity(st, self._warm_engine.trim_at_speed(
                self._warm_cond, st.Ng, st.Np, tol=1e-7, max_iter=2, accept=1e-4, health=health,
                gg_accel=self._accel), 1.0)
        if self._fuel_sens is None or self._fuel_age >= fuel.REUSE:
            self._fuel_sens = fuel.fuel_sensitivity(st, self.engine.along_fuel(self._cond, st, fuel.FUEL_STEP, health,
                                                                              corrected=False))
            self._fuel_age = 0
        fm = fuel.match_fuel(x[_GAS], st, self._fuel_sens, day, day_sd)
        self._fuel_age += 1
        if abs(fm.offset) > fuel.REFINE:      # a manoeuvre: the step along the fuel made fresh and exact
            self._fuel_sens = fuel.fuel_sensitivity(st, self.engine.along_fuel(self._cond, st, fuel.FUEL_STEP, health))
            self._fuel_age = 1
            fm = fuel.match_fuel(x[_GAS], st, self._fuel_sens, day, day_sd)
        return fm

    def _tracking_estimate(self, x: np.ndarray, state, health: Health) -> tuple[np.ndarray, np.ndarray, float]:
        """A tracking estimator's estimate from the onboard model's residuals at ``health``
        (its health, the day's too for a gain that tracks it, and the health's sensitivity to the
        day), and its time [s]; a MeasurementError where it lies beyond +-LIMIT."""
        t0 = time.perf_counter()
        D_model = np.array([getattr(health, n) for n in ESTIMATED])
        if self._tracks_day:
            D_model = np.append(D_model, self._cond.delta_T)
        model_values = np.array([getattr(state, c) for c in self.estimator.channels])
        y, S = self.estimator.correct_all(x, model_values, D_model)
        dt_est = time.perf_counter() - t0
        fault = health_fault(y[:3])
        if fault:
            raise MeasurementError(f"inconsistent measurement: {fault}; frame refused, last estimate kept")
        return y, S, dt_est

    def _learn(self, x: np.ndarray, y: np.ndarray, S) -> tuple[dict, dict]:
        """A tracking estimator's frame: its estimate ``y`` filtered, and kept as the health of
        the next frame's solve — in quasi-steady operation only
        (:class:`~turboshaft.estimation.quasi_steady.QuasiSteady`); through a manoeuvre the
        health is held and the model runs on with it. Returns the health (clipped to
        +-HEALTH_CLIP) and the raw estimate.

        A gain that refers the health to the day (:mod:`turboshaft.estimation.tracking`): the
        frame's health is taken on the best day known now, D + S (day_best - day_frame), and the
        filter carries day_best beside it; its mean D_mean, averaged over frames whose day_best
        was day_carried, is referred to today's, D_mean + S (day_best - day_carried)."""
        if self.quasi_steady.guard(self.filter, x[_NG], x[_NP]):
            if self._tracks_day:
                self._day = float(self._day_filter(y[3:4])[0])
            if self._refers_day:
                self._S = S
                self.filter(np.append(y[:3] + S * (self._day - y[3]), self._day))
                self._tracked = self._referred()
            else:
                self._tracked = self.filter(y[:3])
        elif self.filter.y is not None:
            self._tracked = self._referred() if self._refers_day else np.array(self.filter.y, float)    # held (or put back)
        self._tracked = np.clip(self._tracked, -HEALTH_CLIP, HEALTH_CLIP)
        return dict(zip(ESTIMATED, map(float, self._tracked))), dict(zip(ESTIMATED, map(float, y[:3])))

    def _referred(self) -> np.ndarray:
        """The filter's health referred to today's best day (see :meth:`_learn`)."""
        f = self.filter
        carried = getattr(f, "carried", None)
        day_then = np.asarray(f.y[3:4] if carried is None else carried[:, 0], float)
        return np.asarray(f.y[:3], float) + self._S * (self._day - day_then)
