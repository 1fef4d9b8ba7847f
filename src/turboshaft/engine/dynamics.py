"""Engine transients: gas-generator and power-turbine rotor dynamics (NASA TM-100991
Eqs. 45-47) and the station-4.1 heat sink (Eqs. 48-53) around a quasi-steady gas path.

The states are the two spool speeds and the heat sink's metal temperature T_m. At each
evaluation the gas path is solved for the pressures that satisfy the two flow-continuity
residuals at the current speeds, metal temperature and fuel flow (the paper's once-pass-through
solution; the report's real-time frame drops the volume dynamics the same way, pdf p.26),
warm-started from the previous frame with the previous Jacobian as a chord. Then

    J_GG dw_g/dt = (P_GT - P_C) / w_g,              (Eq. 45)
    (J_PT + J_load) dw_p/dt = Q_PT - Q_load,        (Eqs. 41, 46, 47)
    dT_m/dt = (T41 - T_m) / tau1                    (Eq. 48, see :mod:`.heat_sink`)

with Q_PT including the report's damping term and T41 the gas temperature the heat sink
leaves the turbine. ``J_load`` is the rotor inertia reflected to the power-turbine shaft
(from the helicopter's drive train). Integration is Heun's method (second order;
``method="euler"`` for the first-order, one-solve-per-step variant), with sub-steps of at
most ``max_substep``; the flow residuals are solved to ``tol`` (1e-7).

``hold_np`` holds Np as the report's open-loop fuel-step validation does (p. 25); the fuel flow
may be a schedule read within each step (:class:`FuelSchedule`, :func:`run_fuel_schedule`).
``heat_sink=False`` leaves the heat sink out (T41 = T41ss at every instant), as the report's
2-DOF linear models do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine import heat_sink as hs
from turboshaft.engine.compressor import corrected_speed_pct
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.engine.integrate import METHODS
from turboshaft.engine.matching import TRANSIENT_STEP
from turboshaft.engine.pass_kernels import NB, NF
from turboshaft.engine.passes import GasPath
from turboshaft.engine.solver import scalar_result
from turboshaft.engine.solves import flow_balances
from turboshaft.engine.stations import EngineState
from turboshaft.errors import ConvergenceError

_FLOW_NAMES = TRANSIENT_STEP.names


@dataclass
class SpoolRates:
    dNg: float        # gas-generator spool acceleration [rad/s^2]
    dNp: float        # power-turbine spool acceleration [rad/s^2]
    path: GasPath     # the gas path solved at this point
    x: np.ndarray     # solved (Ps3/P2, P44/P41)
    dTm: float        # heat-sink metal temperature rate [K/s] (0 without the heat sink)
    T41: float        # gas-generator turbine inlet temperature [K]


class EngineTransient:
    """Advance an engine in time from a trimmed state.

    ``engine`` supplies maps and gas properties; ``health`` is the simulated engine's condition
    (default: the engine's own), a state of the transient like its speeds: assigning
    ``transient.health`` takes effect at the next step (a deterioration event); ``J_load``
    [kg m^2] is the load inertia reflected to the power-turbine shaft; ``hold_np`` holds the power-turbine speed where it is by suppressing
    its integration, as the report's open-loop validation does (TM-100991 p. 25): the load
    torque is then irrelevant and the shaft torque is the measure of power. ``heat_sink``
    adds the station-4.1 heat sink (on by default; ``tct41`` is its Eq. 51 constant). The
    transient starts at rest: the metal at the trim's T41.
    """

    def __init__(self, engine: TurboshaftEngine, trimmed: EngineState, cond: FlightCondition,
                 J_load: float = 0.0, max_substep: float = 0.05, tol: float = 1e-7,
                 method: str = "heun", hold_np: bool = False, heat_sink: bool = True,
                 tct41: float = k.TCT41, health: Health | None = None):
        if J_load < 0 or not math.isfinite(J_load):
            raise ValueError(f"J_load must be a finite non-negative inertia in kg m^2, got {J_load!r}")
        if method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}")
        self.method = method
        self.hold_np = bool(hold_np)
        self.engine = engine
        self.health = engine.health_of(health)
        self.cond = cond
        self.J_load = float(J_load)
        self.max_substep = float(max_substep)
        self.tol = tol
        self.w_gg = trimmed.Ng / 100.0 * k.NG_RATED     # rad/s (the state's Ng is in %)
        self.w_pt = trimmed.Np / 100.0 * k.NP_RATED     # rad/s
        self.Wf = trimmed.Wf
        self.heat_sink = bool(heat_sink)
        self.tct41 = float(tct41)
        self.T_metal = trimmed.T41 if self.heat_sink else None   # heat-sink metal temperature [K]
        self.time = 0.0
        self._x = np.array([trimmed.ps3 / trimmed.p2, trimmed.p44 / trimmed.p41])
        self._slopes: list[float | None] = [None, None]
        self.state = trimmed
        self.n_eval = 0  # gas-path passes so far (for benchmarks)
        self._history: dict[int, tuple] = {}
        self._solved: tuple | None = None   # (inputs, front, back, residuals) of the last gas-path solve

    def rates(self, w_gg: float, w_pt: float, wf: float, load_torque: float, cond: FlightCondition,
              slot: int | None = None, Tm: float | None = None) -> SpoolRates:
        """Spool accelerations at speeds ``w_gg``, ``w_pt`` [rad/s], fuel flow ``wf`` [kg/s] and load
        torque ``load_torque`` [N m] on the power-turbine shaft, and the heat sink's metal
        temperature rate at metal temperature ``Tm`` [K] (None: no heat sink, T41 = T41ss).

        ``slot`` names the place of this evaluation within a step (start, predictor, end): the
        start guess extrapolates linearly from that slot's last two solutions, which in a
        smooth transient leaves one chord iteration to do."""
        eng = self.engine
        ngc = corrected_speed_pct(w_gg, cond.T2)
        np_pct = 100.0 * w_pt / k.NP_RATED
        maps, tct41 = eng.maps, self.tct41
        # A step's end state is the next step's start: the same point is not solved twice
        # (the load torque does not enter the gas path, only dNp).
        key = (w_gg, w_pt, wf, Tm, cond, self.health)
        if self._solved is not None and self._solved[0] == key:
            front, back, fx = self._solved[1:]
        else:
            front, back, fx = self._solve_gas_path(cond, ngc, np_pct, wf, Tm, slot)
            self._solved = (key, front, back, fx)
        if slot is not None:
            self._history[slot] = (self._history.get(slot, (self._x,))[-1], self._x)
        a_x, b_x = self._x
        gp = GasPath(fx, None, back.gg_power, back.pt_power, front.compressor_power)
        self._last = (cond, ngc, a_x, b_x, wf, np_pct, front, back)
        dNg = (gp.gg_power - gp.compressor_power) / w_gg / k.J_GG
        dNp = (gp.pt_power / w_pt - load_torque) / (k.J_PT + self.J_load)
        dTm = 0.0 if Tm is None else hs.metal_rate(
            front.T41, Tm, hs.time_constants(maps, front.combustor.W4, ngc, front.combustor.T4, tct41))
        return SpoolRates(dNg, dNp, gp, self._x, dTm, front.T41)

    def _solve_gas_path(self, cond, ngc, np_pct, wf, Tm, slot):
        """The two flow residuals solved for (Ps3/P2, P44/P41) at the given speeds, fuel flow and
        metal temperature (compiled: :func:`~.solves.flow_balances`); returns (front, back,
        residuals) and leaves the solution in ``_x``."""
        eng = self.engine
        x0 = self._x
        hist = self._history.get(slot) if slot is not None else None
        if hist is not None and len(hist) == 2:
            x0 = 2.0 * hist[1] - hist[0]
        f, b = np.empty(NF), np.empty(NB)
        a, c = flow_balances(eng.maps.packed, eng.gas.code, self.health.values, cond.T2, cond.p2, cond.p0,
                             float(ngc), float(np_pct), float(wf), 0.0 if Tm is None else float(Tm), self.tct41,
                             float(x0[0]), float(x0[1]), float(self._slopes[0] or 0.0), float(self._slopes[1] or 0.0),
                             self.tol, eng.solver.T_guess, f, b)
        where = f"the gas path at t={self.time:.3f} s (NGc {ngc:.2f} %, Wf {wf:.5f} kg/s)"
        results = []
        for name, out in zip(_FLOW_NAMES, (a, c)):
            res = scalar_result(*out, where)
            if not res.success:
                raise ConvergenceError(f"gas path did not converge at t={self.time:.3f} s (NGc {ngc:.2f} %, "
                                       f"Wf {wf:.5f} kg/s): {name}: {res.message}")
            results.append(res)
        a, c = results
        front = eng.front_from(f, self.health)
        back = eng.back_from(b)
        self.n_eval += a.n_eval + c.n_eval
        self._slopes = [a.slope, c.slope]
        self._x = np.array([a.x, c.x])
        return front, back, np.array([a.fx, c.fx])

    def step(self, dt: float, wf, load_torque: float = 0.0, cond: FlightCondition | None = None) -> EngineState:
        """Advance by ``dt`` [s] with fuel flow ``wf`` — a number [kg/s] held over the step, or a
        function of the transient's time [s] giving kg/s (e.g. a :class:`FuelSchedule`), read at
        each sub-step's start and end so that a ramp within the step is followed — and load
        torque ``load_torque`` [N m]; returns the engine state at the end of the step."""
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"time step must be a positive number of seconds, got {dt!r}")
        fuel = wf if callable(wf) else (lambda _t, v=wf: v)

        def fuel_at(t: float) -> float:
            v = fuel(t)
            if not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
                raise ValueError(f"fuel flow must be a positive number of kg/s, got {v!r} at t = {t:.3f} s")
            return float(v)

        if not math.isfinite(load_torque):
            raise ValueError(f"load torque must be finite, got {load_torque!r}")
        cond = cond or self.cond
        self.cond = cond
        n = max(1, math.ceil(dt / self.max_substep - 1e-9))
        h = dt / n
        integrate = METHODS[self.method]

        def f(t: float, y: np.ndarray, stage: int) -> np.ndarray:
            # the state vector: spool speeds [rad/s] (and the heat sink's metal temperature [K])
            r = self.rates(y[0], y[1], fuel_at(t), load_torque, cond, slot=stage, Tm=y[2] if self.heat_sink else None)
            dnp = 0.0 if self.hold_np else r.dNp       # Np held: its integration suppressed
            return np.array([r.dNg, dnp, r.dTm] if self.heat_sink else [r.dNg, dnp])

        y = np.array([self.w_gg, self.w_pt, self.T_metal] if self.heat_sink else [self.w_gg, self.w_pt])
        for _ in range(n):
            y = integrate(f, self.time, y, h)
            self.time += h
        self.w_gg, self.w_pt = float(y[0]), float(y[1])
        self.T_metal = float(y[2]) if self.heat_sink else None
        self.Wf = fuel_at(self.time)
        # the state reported at the end of the step: one more solve at the new state
        self.rates(self.w_gg, self.w_pt, self.Wf, load_torque, cond, slot=2, Tm=self.T_metal)
        self.state = self.engine.state_from(*self._last)
        return self.state


class FuelSchedule:
    """Fuel flow against time, linear between the points and held beyond the ends.

    ``times`` [s] increasing, ``wf`` [kg/s] positive. :meth:`from_csv` reads a file with a
    header ``time_s`` and one of ``wf_kg_per_s`` or ``wf_lb_per_hr`` (converted once, here)."""

    def __init__(self, times, wf):
        t = np.asarray(times, dtype=float)
        w = np.asarray(wf, dtype=float)
        if t.ndim != 1 or t.shape != w.shape or len(t) < 1:
            raise ValueError(f"a fuel schedule needs as many times as fuel flows (got {t.shape} and {w.shape})")
        if not (np.all(np.isfinite(t)) and np.all(np.diff(t) > 0)):
            raise ValueError("the schedule's times must be finite and strictly increasing")
        if not (np.all(np.isfinite(w)) and np.all(w > 0)):
            raise ValueError("the schedule's fuel flows must be positive numbers of kg/s")
        self.times, self.wf = t, w

    def __call__(self, t: float) -> float:
        return float(np.interp(t, self.times, self.wf))

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    @classmethod
    def from_csv(cls, path) -> FuelSchedule:
        import csv

        from turboshaft.engine import units as u

        try:
            with open(path, newline="") as f:
                rows = list(csv.DictReader(f))
        except OSError as exc:
            raise ValueError(f"cannot read fuel schedule {path}: {exc.strerror or exc}") from None
        if not rows:
            raise ValueError(f"fuel schedule {path} has no rows")
        cols = set(rows[0])
        scale = {"wf_kg_per_s": 1.0, "wf_lb_per_hr": u.LB_PER_HR}
        wcol = next((c for c in scale if c in cols), None)
        if "time_s" not in cols or wcol is None:
            raise ValueError(f"fuel schedule {path}: columns must be time_s and wf_kg_per_s or wf_lb_per_hr, "
                             f"got {sorted(cols)}")
        try:
            t = [float(r["time_s"]) for r in rows]
            w = [float(r[wcol]) * scale[wcol] for r in rows]
        except (TypeError, ValueError) as exc:
            raise ValueError(f"fuel schedule {path}: not a number ({exc})") from None
        return cls(t, w)


def run_fuel_schedule(engine: TurboshaftEngine, cond: FlightCondition, schedule, duration: float | None = None,
                      dt: float = 0.05, hold_np: bool = True, method: str = "heun",
                      heat_sink: bool = True) -> list[EngineState]:
    """The report's open-loop test: trim at the schedule's first fuel flow with Np at 100 %,
    then follow the schedule for ``duration`` [s] (default: to its last point) in steps of
    ``dt`` [s], Np held (``hold_np``), with or without the heat sink. Returns the states at
    t = 0, dt, 2 dt, ..."""
    start = engine.trim(cond, wf=schedule(0.0), np_pct=100.0)
    tr = EngineTransient(engine, start, cond, method=method, hold_np=hold_np, heat_sink=heat_sink)
    duration = schedule.duration if duration is None else duration
    n = max(1, round(duration / dt))
    return [start] + [tr.step(dt, schedule) for _ in range(n)]
