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
from turboshaft.engine.compressor import corrected_speed_pct
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.engine.matching import TRANSIENT_STEP
from turboshaft.engine.pass_kernels import B_PGT, B_PPT, F_PC, NS
from turboshaft.engine.passes import GasPath
from turboshaft.engine.solver import scalar_result
from turboshaft.engine.stations import EngineState
from turboshaft.engine.transient_kernels import I_CACHED, I_EVAL, I_FAILED, METHODS, memory, rates_kernel, step_kernel
from turboshaft.errors import ConvergenceError
from turboshaft.jit import OK, envelope_error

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
        self.state = trimmed
        # the solves' warm starts and the last solved point (transient_kernels.memory), and the
        # flight condition and health that point was solved at
        self._mem = memory([trimmed.ps3 / trimmed.p2, trimmed.p44 / trimmed.p41])
        self._solved_at: tuple | None = None
        # the step kernel's buffers: the spools' speeds and the metal (in, out), the state at the end
        self._y, self._s, self._wf_buf = np.empty(3), np.empty(NS), np.empty(0)

    @property
    def n_eval(self) -> int:
        """Gas-path passes so far (for benchmarks)."""
        return int(self._mem[7][I_EVAL])

    @property
    def _x(self) -> np.ndarray:
        """The last flow solution (Ps3/P2, P44/P41)."""
        return self._mem[0].copy()

    def _kernel_args(self, cond: FlightCondition) -> tuple:
        """The arguments every rates evaluation takes ahead of its point; a point solved at
        another flight condition or health is not reused."""
        at = self._solved_at
        if at is None or not ((at[0] is cond or at[0] == cond) and (at[1] is self.health or at[1] == self.health)):
            self._mem[7][I_CACHED] = 0
            self._solved_at = (cond, self.health)
        eng = self.engine
        return (eng.maps.packed, eng.gas.code, self.health.values, cond.T2, cond.p2, cond.p0, self.J_load,
                self.tct41, float(self.tol))

    def _failed(self, status: int, where: str) -> Exception:
        """The error of a failed rates evaluation (:func:`~.transient_kernels.rates_kernel`'s status)."""
        mem = self._mem
        if status != -1:
            return envelope_error(status, where)
        which = int(mem[7][I_FAILED]) - 1
        o = mem[8]
        res = scalar_result(int(o[0]), o[1], o[2], o[3], int(o[4]), int(o[5]), where)
        return ConvergenceError(f"gas path did not converge {where}: {_FLOW_NAMES[which]}: {res.message}")

    def rates(self, w_gg: float, w_pt: float, wf: float, load_torque: float, cond: FlightCondition,
              slot: int | None = None, Tm: float | None = None) -> SpoolRates:
        """Spool accelerations at speeds ``w_gg``, ``w_pt`` [rad/s], fuel flow ``wf`` [kg/s] and load
        torque ``load_torque`` [N m] on the power-turbine shaft, and the heat sink's metal
        temperature rate at metal temperature ``Tm`` [K] (None: no heat sink, T41 = T41ss).

        ``slot`` names the place of this evaluation within a step (start, predictor, end): the
        start guess extrapolates linearly from that slot's last two solutions, which in a
        smooth transient leaves one chord iteration to do. A step's end state is the next
        step's start: the same point is not solved twice (the load torque does not enter the gas
        path, only dNp). Compiled: :func:`~.transient_kernels.rates_kernel`."""
        out = np.empty(4)
        status = rates_kernel(*self._kernel_args(cond), Tm is not None, float(w_gg), float(w_pt), float(wf),
                              float(load_torque), 0.0 if Tm is None else float(Tm), -1 if slot is None else int(slot),
                              self._mem, self.engine.solver.warm, out)
        if status != OK:
            raise self._failed(status, f"at t={self.time:.3f} s (Wf {wf:.5f} kg/s)")
        x, f, b, fx = self._mem[0], self._mem[4], self._mem[5], self._mem[6]
        gp = GasPath(fx.copy(), None, float(b[B_PGT]), float(b[B_PPT]), float(f[F_PC]))
        return SpoolRates(float(out[0]), float(out[1]), gp, x.copy(), float(out[2]), float(out[3]))

    def step(self, dt: float, wf, load_torque: float = 0.0, cond: FlightCondition | None = None) -> EngineState:
        """Advance by ``dt`` [s] with fuel flow ``wf`` — a number [kg/s] held over the step, or a
        function of the transient's time [s] giving kg/s (e.g. a :class:`FuelSchedule`), read at
        each sub-step's start and end so that a ramp within the step is followed — and load
        torque ``load_torque`` [N m]; returns the engine state at the end of the step.
        Compiled: :func:`~.transient_kernels.step_kernel`."""
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"time step must be a positive number of seconds, got {dt!r}")
        if not math.isfinite(load_torque):
            raise ValueError(f"load torque must be finite, got {load_torque!r}")
        cond = cond or self.cond
        self.cond = cond
        n = max(1, math.ceil(dt / self.max_substep - 1e-9))
        h = dt / n
        if callable(wf):
            times = [self.time]
            for _ in range(n):
                times.append(times[-1] + h)
            t_end = times[-1]
            fuel = np.array([self._fuel(wf(t), t) for t in times], dtype=float)
            wf_end = float(fuel[-1])
        else:
            t_end = self.time
            for _ in range(n):      # the sub-steps' clock, added up as a schedule's times are
                t_end += h
            fuel = self._fuel_buffer(n)
            wf_end = self._fuel(wf, self.time)
            fuel.fill(wf_end)
        y, s = self._y, self._s
        y[0], y[1], y[2] = self.w_gg, self.w_pt, self.T_metal if self.heat_sink else 0.0
        status = step_kernel(*self._kernel_args(cond), self.heat_sink, self.hold_np, self.method == "heun", y, n, h,
                             fuel, float(load_torque), self._mem, self.engine.solver.warm, s)
        if status != OK:
            raise self._failed(status, f"in the step from t={self.time:.3f} s")
        self.time = t_end
        self.w_gg, self.w_pt, T_metal = y.tolist()
        self.T_metal = T_metal if self.heat_sink else None
        self.Wf = wf_end
        x = self._mem[0]
        self.state = self.engine._state(cond, corrected_speed_pct(self.w_gg, cond.T2), float(x[0]), float(x[1]),
                                        100.0 * self.w_pt / k.NP_RATED, s, self.health)
        return self.state

    @staticmethod
    def _fuel(v, t: float) -> float:
        """A fuel flow [kg/s] checked: a positive finite number (ValueError otherwise, at time ``t`` [s])."""
        if not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
            raise ValueError(f"fuel flow must be a positive number of kg/s, got {v!r} at t = {t:.3f} s")
        return float(v)

    def _fuel_buffer(self, n: int) -> np.ndarray:
        """The step kernel's fuel array for ``n`` sub-steps, kept between steps."""
        if len(self._wf_buf) != n + 1:
            self._wf_buf = np.empty(n + 1)
        return self._wf_buf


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
