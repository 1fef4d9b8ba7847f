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

The reasoning behind the day's filter and the fuel match: ``docs/design/day.md`` and
``docs/design/fuel-match.md``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.estimation import fuel
from turboshaft.estimation.filters import make_filter
from turboshaft.estimation.fuel import ONBOARD
from turboshaft.estimation.quasi_steady import TrailingSlope
from turboshaft.signals import CHANNELS, RESIDUAL_CHANNELS, noise_sd

#: the window [s] of the least-squares slope of the measured Ng that the onboard model's gas
#: generator balance takes as its acceleration (chosen on the flight suite: docs/design/fuel-match.md)
ACCEL_WINDOW = 0.5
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
    ``frame_period`` [s]; ``accel_window`` [s] (None or 0: the gas generator in balance)."""

    def __init__(self, kind: str = "steady", day_digits: int = 1, frame_period: float = 0.05,
                 accel_window: float | None = ACCEL_WINDOW):
        if kind not in ONBOARD:
            raise ValueError(f"onboard model {kind!r}: one of {', '.join(ONBOARD)}")
        self.kind = kind
        self.day_digits = day_digits
        self._ng_rate = TrailingSlope(accel_window, frame_period) if accel_window else None
        self.reset()

    def reset(self) -> None:
        self.engine = TurboshaftEngine()
        self._warm_engine = TurboshaftEngine()     # the model on a day 1 K warmer (gas-path)
        self.condition: FlightCondition | None = None
        self._key = self._warm_key = self._warm_cond = None
        self._fuel_sens, self._fuel_age = None, 0   # the fuel's sensitivity, and how many frames it served
        #: the channels the fuel match does not read this frame (set by the adaptive loop: sensors
        #: the validation left out)
        self.left_out: frozenset[str] = frozenset()
        if self._ng_rate is not None:
            self._ng_rate.reset()
        self._accel = 0.0

    def state(self):
        """What a refused frame may have touched: the Ng slope (the warm starts are caches)."""
        return self._ng_rate.state() if self._ng_rate is not None else None

    def restore(self, state) -> None:
        if self._ng_rate is not None:
            self._ng_rate.restore(state)

    def solve(self, H: float, Vx: float, day: float, Ng: float, Np: float, health: Health):
        """The engine state at altitude ``H`` [m], speed ``Vx`` [m/s], ISA deviation ``day`` [K],
        spool speeds ``Ng``, ``Np`` [%] with ``health``: two chord iterations from the last
        frame's solution (what is left, a residual below 1e-4, is finished in the next frames)."""
        key = (round(H, 1), round(max(Vx, 0.0), 2), round(day, self.day_digits))
        if key != self._key:
            self.condition, self._key = FlightCondition(H, max(Vx, 0.0), key[2]), key
        self._accel = self._accel_of(Ng)
        return self.engine.trim_at_speed(self.condition, Ng, Np, tol=1e-7, max_iter=2, accept=1e-4, health=health,
                                         gg_accel=self._accel)

    def output(self, x: np.ndarray, state, health: Health, day_sd: float) -> Output:
        """SMC and HPP of the solved ``state``: as solved (``steady``), or with the fuel matched
        to the frame's gas path (``gas-path``; ``day_sd`` [K]: how well the inlet knows the day)."""
        if self.kind != "gas-path":
            return Output(state.SMC, state.power, 0.0, list(state.warnings))
        fm = self._match_fuel(x, state, health, day_sd)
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
        """The fuel, and while the day is read from few frames of T2 the day too, that best
        explain the measured gas path at the measured speeds. The fuel's sensitivity serves up to
        :data:`~turboshaft.estimation.fuel.REUSE` frames while the offset is small; a large one
        (a manoeuvre, the health behind) is matched again from a fresh, corrected step."""
        day = None
        if day_sd > fuel.DAY_SD_MIN:       # the first seconds: the same model on a day 1 K warmer
            c = self.condition
            if self._warm_key != self._key:
                self._warm_cond, self._warm_key = FlightCondition(c.altitude, c.speed, c.delta_T + 1.0), self._key
            day = fuel.sensitivity(st, self._warm_engine.trim_at_speed(
                self._warm_cond, st.Ng, st.Np, tol=1e-7, max_iter=2, accept=1e-4, health=health,
                gg_accel=self._accel), 1.0)
        if self._fuel_sens is None or self._fuel_age >= fuel.REUSE:
            self._fuel_sens = fuel.fuel_sensitivity(st, self.engine.along_fuel(self.condition, st, fuel.FUEL_STEP,
                                                                              health, corrected=False))
            self._fuel_age = 0
        fm = fuel.match_fuel(x[_GAS], st, self._fuel_sens, day, day_sd, self.left_out)
        self._fuel_age += 1
        if abs(fm.offset) > fuel.REFINE:      # a manoeuvre: the step along the fuel made fresh and exact
            self._fuel_sens = fuel.fuel_sensitivity(st, self.engine.along_fuel(self.condition, st, fuel.FUEL_STEP,
                                                                              health))
            self._fuel_age = 1
            fm = fuel.match_fuel(x[_GAS], st, self._fuel_sens, day, day_sd, self.left_out)
        return fm
