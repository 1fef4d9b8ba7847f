"""Two stages of the adaptive loop: the day and the inlet, and the onboard engine model.

- :class:`Inlet`: the ISA deviation the measured inlet temperature T2 reads
  (:func:`turboshaft.thermo.atmosphere.delta_T_from_inlet`), averaged since its last change by a
  change-detecting mean — the day's temperature is piecewise steady, T2's sensor noise is not,
  and at fixed spool speeds the onboard HPP moves 1.4 % per kelvin of T2 — and how well that
  mean knows the day.
- :class:`OnboardModel`: a second instance of
  :class:`~turboshaft.engine.engine.TurboshaftEngine`, solved each frame at the measured flight
  condition and spool speeds with the health it is given, one of two ways (:data:`ONBOARD`):
  ``steady``, both spools in balance (the paper's) but for the gas generator's measured
  acceleration (:data:`ACCEL_WINDOW`); or ``gas-path``, its fuel (and in the first seconds its
  day) matched each frame to the measured gas path, so that SMC and HPP follow a manoeuvre and a
  deterioration the estimate has not caught up with (:mod:`turboshaft.estimation.fuel`).
  Either can carry the engine's station-4.1 heat sink (:mod:`turboshaft.engine.heat_sink`, the
  metal temperature the real engine's hot section has, so that the seconds after a change of
  power are not read as deterioration; :data:`HEAT_SINK`, on for ``gas-path``).

The reasoning behind the day's filter, the fuel match and the heat sink: ``docs/design/day.md``
and ``docs/design/fuel-match.md``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from turboshaft.engine.condition import FlightCondition, condition_key
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.engine.heat_sink import time_constants
from turboshaft.errors import TurboshaftError
from turboshaft.estimation import fuel
from turboshaft.estimation.filters import make_filter
from turboshaft.estimation.fuel import ONBOARD
from turboshaft.estimation.quasi_steady import TrailingSlope
from turboshaft.signals import CHANNELS, RESIDUAL_CHANNELS, noise_sd

#: the window [s] of the least-squares slope of the measured Ng that the onboard model's gas
#: generator balance takes as its acceleration (chosen on the flight suite: docs/design/fuel-match.md)
ACCEL_WINDOW = 0.5
#: the degree of the fit over ACCEL_WINDOW whose derivative at the newest frame is taken (1: a line)
ACCEL_DEGREE = 1
#: whether the gas-path onboard model carries the heat sink's metal temperature (NASA TM-100991
#: Eqs. 48-53), driven by its own gas and referred to its health (``OnboardModel(heat_sink=True)``
#: for any kind): after a change of power the metal lags the combustor by tau2 = 3-4 s, and the gas
#: the turbines see (T44, T45) with it. Measured after a +12 % fuel step of the engine's own
#: transient (noise-free, the true health), 2-10 s after it: T45 0.13 K off with it, 0.39 K
#: without. On since a large step of the model's health puts the metal in balance with the new
#: gas (:data:`REBALANCE`): mrr, the suite over 5 seeds, accel_decel's worst window 1.24 -> 0.89 %
#: (its floor 0.76), every other flight within its seeds' spread; the paper's nine points over
#: seeds 0-9 0.772 / 1.445 -> 0.772 / 1.422 % (mean / worst; docs/design/fuel-match.md)
HEAT_SINK = True
#: the metal's sensitivity to the model's health: refreshed every SENS_FRAMES frames or when Ng moved
#: by SENS_NG [%]; its difference step [1]
SENS_FRAMES, SENS_NG, SENS_STEP = 100, 2.0, 1e-3
#: a step of the model's health [1] beyond which the metal is not referred along dT4/dD but put in
#: balance with the new health's gas: a step that large is the loop catching up with a change of
#: the engine, found after the governor's manoeuvre (the quasi-steady guard holds the health
#: through it, 5-7 s for the paper's steps): the engine's metal has soaked to its new gas by then
#: (tau2 3-4 s), while the model's, run on the old health at the new engine's speeds, followed a gas
#: of the wrong engine (table2_2, seed 0: the model's T41ss 85 K hot, its metal 23 K behind it;
#: that lag kept across the step left the metal 28 K below the engine's and D_gas 10 % off for the
#: next seconds, the engine's own lag being 8 K)
REBALANCE = 2e-3
_T2 = CHANNELS.index("T2")
_GAS = np.array([CHANNELS.index(c) for c in RESIDUAL_CHANNELS])   # what the fuel match reads


class Inlet:
    """The day read from T2: ``inlet(day_read)`` filters one frame's reading [K of ISA
    deviation]; :meth:`sd` is the standard deviation [K] of what it holds. ``spec``: the
    change-detecting mean's (:func:`~turboshaft.estimation.filters.make_filter`)."""

    def __init__(self, spec: str, frame_period: float):
        self.filter = make_filter(spec, frame_period)

    def reset(self) -> None:
        self.filter.reset()

    def state(self):
        return self.filter.state()

    def restore(self, state) -> None:
        self.filter.restore(state)

    def __call__(self, day_read: float) -> float:
        return float(self.filter(np.array([day_read]))[0])

    def sd(self, x: np.ndarray) -> float:
        """T2's sensor noise over the root of the frames since the mean's last restart: 1 K on
        the first frame, 0.03 K after 60 s."""
        return noise_sd("T2", x[_T2]) / math.sqrt(max(1, self.filter.n))


class Output(NamedTuple):
    """What the onboard model gives a frame."""

    SMC: float              # stall margin [1]
    HPP: float              # delivered power [W]
    offset: float           # ln(matched fuel / steady fuel) of a "gas-path" model [1]; 0 "steady"
    warnings: list


class OnboardModel:
    """The onboard engine: ``kind`` one of :data:`ONBOARD`; ``day_digits``: the decimals of a
    kelvin its day is kept to (a new flight condition only when the day moves by that much);
    ``frame_period`` [s]; ``accel_window`` [s] (None or 0: the gas generator in balance);
    ``heat_sink``: carry the hot section's metal temperature (None: :data:`HEAT_SINK` for a
    ``gas-path`` model; the ``steady`` one, the paper's, never by default)."""

    def __init__(self, kind: str = "steady", day_digits: int = 1, frame_period: float = 0.05,
                 accel_window: float | None = ACCEL_WINDOW, heat_sink: bool | None = None):
        if kind not in ONBOARD:
            raise ValueError(f"onboard model {kind!r}: one of {', '.join(ONBOARD)}")
        self.kind = kind
        self.day_digits = day_digits
        self.dt = float(frame_period)
        self.heat_sink = HEAT_SINK and kind == "gas-path" if heat_sink is None else bool(heat_sink)
        self._ng_rate = TrailingSlope(accel_window, frame_period, ACCEL_DEGREE) if accel_window else None
        self.reset()

    def reset(self) -> None:
        self.engine = TurboshaftEngine()
        self._warm_engine = TurboshaftEngine()     # the model on a day 1 K warmer (gas-path)
        self.condition: FlightCondition | None = None
        self._key = self._warm_key = self._warm_cond = None
        self._fuel_sens, self._fuel_age = None, 0   # the fuel's sensitivity, and how many frames it served
        self._day_sens, self._day_age = None, 0     # the day's, the same
        #: the channels the fuel match does not read this frame (set by the adaptive loop: sensors
        #: the validation left out)
        self.left_out: frozenset[str] = frozenset()
        if self._ng_rate is not None:
            self._ng_rate.reset()
        self._accel = 0.0
        #: the heat sink's metal temperature [K] for the next frame (None: the next frame is taken
        #: as in balance, the metal at its gas's temperature), and the one this frame was solved with
        #: (0: none)
        self._metal: float | None = None
        self.metal = 0.0
        self._health_then: np.ndarray | None = None   # the health the metal is referred to [1]
        self._T4_then = 0.0                             # the combustor's exit temperature then [K]
        self._sens_engine: TurboshaftEngine | None = None   # dT4/dD's, apart from the model's warm start
        self._dT4 = None                                # (dT4/dD [K], the frame and Ng it was taken at)
        self._frames = 0

    def state(self):
        """What a refused frame may have touched: the Ng slope and the heat sink's metal (the warm
        starts are caches)."""
        return (self._ng_rate.state() if self._ng_rate is not None else None), self._metal, self.metal, \
            self._health_then, self._T4_then

    def restore(self, state) -> None:
        if self._ng_rate is not None:
            self._ng_rate.restore(state[0])
        self._metal, self.metal, self._health_then, self._T4_then = state[1:]

    def solve(self, H: float, Vx: float, day: float, Ng: float, Np: float, health: Health):
        """The engine state at altitude ``H`` [m], speed ``Vx`` [m/s], ISA deviation ``day`` [K],
        spool speeds ``Ng``, ``Np`` [%] with ``health``: two chord iterations from the last
        frame's solution (what is left, a residual below 1e-4, is finished in the next frames)."""
        key = (*condition_key(H, Vx), round(day, self.day_digits))
        if key != self._key:
            self.condition, self._key = FlightCondition(H, max(Vx, 0.0), key[2]), key
        self._accel = self._accel_of(Ng)
        if self.heat_sink:
            self._frames += 1
            D = np.array([health.D_com, health.D_gas, health.D_pow])
            if self._metal is not None and np.any(D != self._health_then):
                step = D - self._health_then
                if np.max(np.abs(step)) > REBALANCE:
                    self._metal = None          # a change of the engine caught up with: in balance
                else:
                    self._metal += self._referred(step, health, Ng, Np)
        self.metal = self._metal or 0.0
        try:
            st = self.engine.trim_at_speed(self.condition, Ng, Np, tol=1e-7, max_iter=2, accept=1e-4, health=health,
                                           gg_accel=self._accel, T_metal=self.metal)
        except TurboshaftError:
            self._metal = None          # no gas to follow: the next solved frame starts in balance
            raise
        if self.heat_sink:
            self._metal = self._metal_after(st)
            self._health_then, self._T4_then = D, float(st.T4)
        return st

    def _referred(self, step: np.ndarray, health: Health, Ng: float, Np: float) -> float:
        """How far [K] the metal moves with a ``step`` of the model's health since the last frame:
        the real engine's metal follows its own gas, not the estimate; the model's is referred to
        the model's health — the model's T41ss is off the engine's by dT4/dD (D_model - D_true),
        its metal by the same, so a change of the estimate is not read as a heat soak (without
        this, the suite's level flights lost 0.05-0.2 points of E1 to the tracking loop's own
        steps). dT4/dD at fixed speeds by differences, refreshed every :data:`SENS_FRAMES` frames
        or when Ng moved by :data:`SENS_NG` [%]; a step beyond :data:`REBALANCE` (the loop catching
        up with a change of the engine, where the line is also least exact: 137 K where it said 114)
        is not referred: the metal starts again in balance with the new gas (:meth:`solve`)."""
        if self._dT4 is None or self._frames - self._dT4[1] >= SENS_FRAMES or abs(Ng - self._dT4[2]) > SENS_NG:
            try:
                self._dT4 = (self._t4_sensitivity(health, Ng, Np), self._frames, Ng)
            except TurboshaftError:
                return 0.0
        return float(self._dT4[0] @ step)

    def _t4_sensitivity(self, health: Health, Ng: float, Np: float) -> np.ndarray:
        """dT4/dD [K] of D_com, D_gas, D_pow at this frame's condition and speeds (central
        differences of :data:`SENS_STEP`)."""
        if self._sens_engine is None:               # only a model with the heat sink needs one
            self._sens_engine = TurboshaftEngine()
        eng, c = self._sens_engine, self.condition
        out = np.empty(3)
        for j, name in enumerate(("D_com", "D_gas", "D_pow")):
            T = [eng.trim_at_speed(c, Ng, Np, tol=1e-9, health=replace(health, **{name: getattr(health, name) + h})).T4
                 for h in (SENS_STEP, -SENS_STEP)]
            out[j] = (T[0] - T[1]) / (2 * SENS_STEP)
        return out

    def _metal_after(self, st) -> float:
        """The metal temperature [K] a frame after ``st`` (Eq. 48, one Euler step: the frame, 50 ms,
        is a fortieth of tau1): T_m + dt (T41 - T_m) / tau1, T41 the gas it leaves the turbine; at
        the first frame and after a step beyond :data:`REBALANCE`, T41ss (in balance)."""
        if self._metal is None:
            return float(st.T4)
        times = time_constants(self.engine.maps, st.W41, st.NGc, st.T4)
        return self._metal + self.dt * (st.T41 - self._metal) / times.tau1

    def output(self, x: np.ndarray, state, health: Health, day_sd: float) -> Output:
        """SMC and HPP of the solved ``state``: as solved (``steady``), or with the fuel matched
        to the frame's gas path (``gas-path``; ``day_sd`` [K]: how well the inlet knows the day,
        never taken below :data:`~turboshaft.estimation.fuel.DAY_SD_FLOOR`: the day may have
        moved under the inlet's mean)."""
        if self.kind != "gas-path":
            return Output(state.SMC, state.power, 0.0, list(state.warnings))
        fm = self._match_fuel(x, state, health, math.hypot(day_sd, fuel.DAY_SD_FLOOR))
        warnings = list(state.warnings)
        if fm.clipped:
            warnings.append(f"the gas path asks for the fuel flow x{math.exp(fm.offset):.2f} of the steady "
                            f"fuel at these speeds or more (clipped there): a sensor or the health is off")
        return Output(fm.SMC, fm.HPP, fm.offset, warnings)

    def _accel_of(self, Ng: float) -> float:
        """The gas generator's acceleration [%/s]: the slope of the last ``accel_window`` of
        measured Ng (0 until it is full, or when off). After a step of health or power the
        governor swings slowly enough to pass as quasi-steady, and the spool's J omega domega/dt
        moves the gas path at given speeds by 3-14e-4 of T44 (docs/design/fuel-match.md)."""
        if self._ng_rate is None:
            return 0.0
        rate = self._ng_rate(Ng)
        return rate if math.isfinite(rate) else 0.0

    def _match_fuel(self, x: np.ndarray, st, health: Health, day_sd: float):
        """The fuel and the day's error (``day_sd`` [K] its prior) that best explain the measured
        gas path at the measured speeds. The fuel's sensitivity serves up to
        :data:`~turboshaft.estimation.fuel.REUSE` frames while the offset is small; a large one
        (a manoeuvre, the health behind) is matched again from a fresh, corrected step. The day's
        serves REUSE frames always (a trim on a day 1 K warmer, to 1e-7: per kelvin, it moves with
        the operating point as slowly as the fuel's)."""
        day = None
        if day_sd > fuel.DAY_SD_MIN:       # the same model on a day 1 K warmer
            if self._day_sens is None or self._day_age >= fuel.REUSE:
                c = self.condition
                if self._warm_key != self._key:
                    self._warm_cond, self._warm_key = FlightCondition(c.altitude, c.speed, c.delta_T + 1.0), self._key
                try:
                    self._day_sens = fuel.sensitivity(st, self._warm_engine.trim_at_speed(
                        self._warm_cond, st.Ng, st.Np, tol=1e-7, health=health, gg_accel=self._accel,
                        T_metal=self.metal), 1.0)
                    self._day_age = 0
                except (TurboshaftError, ValueError):
                    # the day a kelvin warmer out of reach (an envelope's edge): the last sensitivity
                    # serves, or none (the fuel alone), and the next frame tries again — the frame's
                    # outputs are not lost for it
                    self._day_age = fuel.REUSE - 1
            day = self._day_sens
            self._day_age += 1
        if self._fuel_sens is None or self._fuel_age >= fuel.REUSE:
            self._fuel_sens = fuel.fuel_sensitivity(st, self.engine.along_fuel(self.condition, st, fuel.FUEL_STEP,
                                                                              health, corrected=False,
                                                                              T_metal=self.metal))
            self._fuel_age = 0
        fm = fuel.match_fuel(x[_GAS], st, self._fuel_sens, day, day_sd, self.left_out)
        self._fuel_age += 1
        if abs(fm.offset) > fuel.REFINE:      # a manoeuvre: the step along the fuel made fresh and exact
            self._fuel_sens = fuel.fuel_sensitivity(st, self.engine.along_fuel(self.condition, st, fuel.FUEL_STEP,
                                                                              health, T_metal=self.metal))
            self._fuel_age = 1
            fm = fuel.match_fuel(x[_GAS], st, self._fuel_sens, day, day_sd, self.left_out)
        return fm
